// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/random.hpp: A small seedable random generator whose sequence is the same
///        on every platform and standard library (std.
#include "core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace director {
namespace {

TEST(Rng, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(42), b(42), c(43);
  bool allSame = true, anyDifferent = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.nextU64();
    allSame &= x == b.nextU64();
    anyDifferent |= x != c.nextU64();
  }
  EXPECT_TRUE(allSame);
  EXPECT_TRUE(anyDifferent);
}

TEST(Rng, KnownFirstValueKeepsRunsReproducibleAcrossBuilds) {
  // The reference xoshiro256** output for splitmix64(1) seeding (checked
  // against a Python transcription of the published algorithm). If this
  // changes, every seeded scenario changes.
  Rng r(1);
  EXPECT_EQ(r.nextU64(), 0xB3F2AF6D0FC710C5ULL);
}

TEST(Rng, DistributionsHaveTheRightShape) {
  Rng r(7);
  double sum = 0, sumSq = 0;
  int inRange = 0;
  constexpr int kN = 200'000;
  for (int i = 0; i < kN; ++i) {
    const double z = r.normal();
    sum += z;
    sumSq += z * z;
    const auto k = r.uniformInt(-3, 3);
    inRange += (k >= -3 && k <= 3);
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sumSq / kN), 1.0, 0.01);
  EXPECT_EQ(inRange, kN);
}

}  // namespace
}  // namespace director
