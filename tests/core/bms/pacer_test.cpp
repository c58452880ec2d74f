// SPDX-License-Identifier: MIT
/// @file
/// @brief The stream scheduling rule (protocol § 7.1) on model instants.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/bms/pacer.hpp"
#include "core/bms/wire.hpp"
#include "core/random.hpp"

namespace director::bms {
namespace {

constexpr Instant ms(double v) {
  return Instant{fromSeconds(v * 1e-3)};
}

/// Model updates at `modelHz` for `seconds`, each moved by up to ±jitter;
/// returns the indices of the updates a client at `clientHz` receives.
std::vector<int> admitted(double clientHz, double modelHz, double seconds, double jitterMs = 0,
                          double declaredModelHz = -1) {
  StreamPacer pacer;
  pacer.start(toMilliHz(clientHz), declaredModelHz < 0 ? modelHz : declaredModelHz);
  Rng rng(1);
  std::vector<int> sent;
  const int n = static_cast<int>(seconds * modelHz);
  for (int i = 0; i < n; ++i) {
    const double j = jitterMs > 0 ? (rng.uniform01() * 2 - 1) * jitterMs : 0.0;
    if (pacer.admit(ms(i * 1000.0 / modelHz + j))) sent.push_back(i);
  }
  return sent;
}

TEST(Pacer, TheFirstUpdateIsSentAtOnce) {
  StreamPacer pacer;
  pacer.start(50'000, 100);
  EXPECT_FALSE(pacer.due());
  EXPECT_TRUE(pacer.admit(ms(123.4)));
  EXPECT_EQ(*pacer.due(), ms(143.4));
  EXPECT_EQ(pacer.tolerance(), fromSeconds(0.005));  // slower than the model: F / 2
  pacer.start(100'000, 100);
  EXPECT_EQ(pacer.tolerance(), fromSeconds(0.010));  // as fast as the model: P
}

TEST(Pacer, HalfTheModelRateGetsEveryOtherUpdate) {
  const auto sent = admitted(50, 100, 10);
  ASSERT_EQ(sent.size(), 500U);
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(sent[i], static_cast<int>(2 * i));
}

TEST(Pacer, HalfTheModelRateStaysInPhaseUnderJitter) {
  // Updates up to 2 ms early or late (less than F/4): still every other one.
  const auto sent = admitted(50, 100, 10, 2.0);
  ASSERT_EQ(sent.size(), 500U);
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(sent[i], static_cast<int>(2 * i));
}

TEST(Pacer, TheModelRateGetsEveryUpdateEvenWithJitter) {
  EXPECT_EQ(admitted(100, 100, 10).size(), 1000U);
  EXPECT_EQ(admitted(100, 100, 10, 4.0).size(), 1000U);
}

TEST(Pacer, AFasterClientGetsEveryUpdate) {
  EXPECT_EQ(admitted(200, 100, 5).size(), 500U);
  EXPECT_EQ(admitted(1000, 85, 5, 3.0).size(), 425U);
}

// A model updating on sample: the thesis rig's four streams (100, 85, 85,
// 60 Hz) merged, each at its own phase and with 0.5 ms of jitter, F = 330.
std::vector<Instant> mergedStreams(std::uint64_t seed, double seconds) {
  Rng rng(seed);
  std::vector<Instant> out;
  for (const double hz : {100.0, 85.0, 85.0, 60.0}) {
    const double phase = rng.uniform01() * 1000.0 / hz;
    for (int k = 0; k < static_cast<int>(seconds * hz); ++k)
      out.push_back(ms(phase + k * 1000.0 / hz + (rng.uniform01() - 0.5)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Pacer, AFastClientGetsEveryIrregularUpdateAndASlowOneItsRate) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const std::vector<Instant> updates = mergedStreams(seed, 10.0);
    auto count = [&](double clientHz) {
      StreamPacer pacer;
      pacer.start(toMilliHz(clientHz), 330.0);
      std::size_t n = 0;
      for (Instant t : updates) n += pacer.admit(t) ? 1 : 0;
      return n;
    };
    EXPECT_EQ(count(1000), updates.size()) << seed;  // closer than 1 ms at times: still all
    EXPECT_NEAR(static_cast<double>(count(100)), 1000.0, 1.0) << seed;
    EXPECT_NEAR(static_cast<double>(count(30)), 300.0, 1.0) << seed;
  }
}

TEST(Pacer, OddRatesAreExactInTheLongRun) {
  // 30 Hz of a 100 Hz model: exactly 30 a second, spacings of 30 or 40 ms.
  const auto sent = admitted(30, 100, 100);
  EXPECT_NEAR(static_cast<double>(sent.size()), 3000.0, 1.0);
  for (std::size_t i = 1; i < sent.size(); ++i) {
    const int gap = sent[i] - sent[i - 1];
    EXPECT_TRUE(gap == 3 || gap == 4) << "gap " << gap << " at " << i;
  }
  EXPECT_NEAR(static_cast<double>(admitted(85, 100, 100).size()), 8500.0, 1.0);
  EXPECT_NEAR(static_cast<double>(admitted(33.3, 100, 100, 3.0).size()), 3330.0, 2.0);
  EXPECT_NEAR(static_cast<double>(admitted(60, 85, 100).size()), 6000.0, 1.0);
}

TEST(Pacer, NoBurstAfterTheModelPauses) {
  StreamPacer pacer;
  pacer.start(toMilliHz(50), 100);
  int sent = 0;
  for (int i = 0; i < 100; ++i) sent += pacer.admit(ms(i * 10.0));  // 1 s
  EXPECT_EQ(sent, 50);
  // A 2 s pause, then updates resume: the first is sent at once, then the
  // schedule continues at 50 Hz from there; no catch-up burst.
  std::vector<int> after;
  for (int i = 300; i < 400; ++i) {
    if (pacer.admit(ms(i * 10.0))) after.push_back(i);
  }
  ASSERT_EQ(after.size(), 50U);
  EXPECT_EQ(after.front(), 300);
  for (std::size_t i = 1; i < after.size(); ++i) EXPECT_EQ(after[i] - after[i - 1], 2);
}

TEST(Pacer, RestartingTheScheduleSendsTheNextUpdate) {
  StreamPacer pacer;
  pacer.start(1'000, 100);  // 1 Hz
  EXPECT_TRUE(pacer.admit(ms(0)));
  EXPECT_FALSE(pacer.admit(ms(10)));
  pacer.start(100'000, 100);  // CONFIGURE to 100 Hz
  EXPECT_TRUE(pacer.admit(ms(20)));
  EXPECT_TRUE(pacer.admit(ms(30)));
}

TEST(Pacer, UnknownModelRateUsesAQuarterPeriodTolerance) {
  StreamPacer pacer;
  pacer.start(50'000, 0);
  EXPECT_EQ(pacer.tolerance(), fromSeconds(0.005));
  // Still every other update of an (undeclared) 100 Hz model.
  const auto sent = admitted(50, 100, 1, 0.0, 0.0);
  ASSERT_EQ(sent.size(), 50U);
  EXPECT_EQ(sent[1], 2);
}

}  // namespace
}  // namespace director::bms
