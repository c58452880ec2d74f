// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/time.hpp: The one time type of Director.
#include "core/time.hpp"

#include <gtest/gtest.h>

namespace director {
namespace {

TEST(Time, NthTickIsExactForRationalPeriods) {
  // 1000 characters of 10 bits at 9600 baud: 10000 / 9600 s.
  EXPECT_EQ(nthTick(kTimeZero, 10'000, 1'000'000'000, 9600), kTimeZero + 1'041'666'666ns);
  EXPECT_EQ(nthTick(kTimeZero + 5ns, 3, 10, 1), kTimeZero + 35ns);
}

TEST(Time, SecondsConversions) {
  EXPECT_DOUBLE_EQ(toSeconds(1500ms), 1.5);
  EXPECT_EQ(fromSeconds(0.0015), 1'500'000ns);
  EXPECT_EQ(fromSeconds(-1e-9), -1ns);
}

TEST(Time, Formatting) {
  EXPECT_EQ(formatInstant(kTimeZero + 12'345'678'901ns), "12.345678901");
  EXPECT_EQ(formatInstant(kTimeZero - 1ns), "-0.000000001");
  EXPECT_EQ(formatDuration(1500us), "1.500 ms");
  EXPECT_EQ(formatDuration(3200ms), "3.200 s");
  EXPECT_EQ(formatDuration(250ns), "250 ns");
}

}  // namespace
}  // namespace director
