// SPDX-License-Identifier: MIT
/// @file
/// @brief The text helpers of core/text.hpp: words, numbers and durations of the line-based
///        formats.
#include "core/text.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace director::text {
namespace {

TEST(Text, WordsSplitOnSpacesTabsAndCarriageReturns) {
  EXPECT_EQ(words("  fly 30\t0.5  0.5\r"),
            (std::vector<std::string_view>{"fly", "30", "0.5", "0.5"}));
  EXPECT_TRUE(words(" \t\r").empty());
  EXPECT_EQ(trim(" \t a b \r"), "a b");
}

TEST(Text, NumbersFillTheWholeWordAndAreFinite) {
  EXPECT_EQ(parseNumber("0.5"), 0.5);
  EXPECT_EQ(parseNumber("-3"), -3.0);
  EXPECT_EQ(parseNumber("1e-3"), 1e-3);
  EXPECT_FALSE(parseNumber("0.5x"));
  EXPECT_FALSE(parseNumber(""));
  EXPECT_FALSE(parseNumber("inf"));
  EXPECT_FALSE(parseNumber("nan"));
  EXPECT_EQ(parseInteger<int>("-12"), -12);
  EXPECT_FALSE(parseInteger<std::uint32_t>("-1"));
  EXPECT_FALSE(parseInteger<std::uint8_t>("256"));
  EXPECT_FALSE(parseInteger<int>("1.5"));
}

TEST(Text, DurationsTakeUnitsAndAreNotNegative) {
  EXPECT_EQ(parseDuration("250us"), fromSeconds(250e-6));
  EXPECT_EQ(parseDuration("200ms"), fromSeconds(0.2));
  EXPECT_EQ(parseDuration("1.5s"), fromSeconds(1.5));
  EXPECT_EQ(parseDuration("2"), fromSeconds(2.0));
  EXPECT_FALSE(parseDuration("-1s"));
  EXPECT_FALSE(parseDuration("ms"));
  EXPECT_FALSE(parseDuration("3min"));
}

}  // namespace
}  // namespace director::text
