// SPDX-License-Identifier: MIT
/// @file
/// @brief Line settings (core/link/link.hpp): character times and rates, parsing and printing.
#include <gtest/gtest.h>

#include "core/link/link.hpp"

namespace director::link {
namespace {

TEST(LineSettings, CharacterTimesAndRates) {
  const LineSettings s = serial8N1(9600);
  EXPECT_EQ(s.bitsPerCharacter(), 10);
  EXPECT_EQ(s.characterTime(), 1'041'666ns);
  EXPECT_EQ(s.charactersEnd(kTimeZero, 1000), kTimeZero + 1'041'666'666ns);
  EXPECT_DOUBLE_EQ(s.charactersPerSecond(), 960.0);
  const LineSettings sevenE2{19200, 7, Parity::Even, 2};
  EXPECT_EQ(sevenE2.bitsPerCharacter(), 11);
}

TEST(LineSettings, ParseAndPrint) {
  EXPECT_EQ(LineSettings::parse("115200 8N1"), serial8N1(115200));
  EXPECT_EQ(LineSettings::parse("38400"), serial8N1(38400));
  const auto s = LineSettings::parse("9600 7O2");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->toString(), "9600 7O2");
  EXPECT_FALSE(LineSettings::parse("fast"));
  EXPECT_FALSE(LineSettings::parse("9600 9N1"));
  EXPECT_FALSE(LineSettings::parse("9600 8X1"));
  EXPECT_FALSE(LineSettings::parse("0"));
  EXPECT_TRUE(isStandardBaud(115200));
  EXPECT_FALSE(isStandardBaud(115201));
}

}  // namespace
}  // namespace director::link
