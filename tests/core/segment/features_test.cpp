// SPDX-License-Identifier: MIT
/// @file
/// @brief Chapter 5.4's featural analysis on scripted gestures of known period and amplitude: the
///        recovered values within 5 %; and 5.1's vertical activity.
#include <gtest/gtest.h>

#include <cmath>

#include "core/segment/features.hpp"
#include "core/segment/segmenter.hpp"
#include "core/segment/synthetic.hpp"
#include "core/segment/vertical.hpp"

namespace director::segment {
namespace {

struct Case {
  JointPair pair;
  double frequencyHz;
  double amplitudeDeg;
};

TEST(Features, PeriodAndAmplitudeOfEveryScriptedGestureWithinFivePercent) {
  // Each pair at rates and sizes a director uses, recovered from the kept
  // segment exactly as the controller reads it (both sides' mean series).
  const Case cases[] = {{JointPair::Shoulder, 1.0, 25.0}, {JointPair::Shoulder, 0.6, 35.0},
                        {JointPair::Elbow, 1.5, 20.0},    {JointPair::Wrist, 2.5, 20.0},
                        {JointPair::Wrist, 1.5, 20.0},    {JointPair::Finger, 2.0, 25.0},
                        {JointPair::Finger, 3.0, 15.0}};
  for (const auto& c : cases) {
    SyntheticStream s;
    s.length = std::chrono::seconds(12);
    s.seed = 7;
    s.gestures = {{c.pair, at(2.0), std::chrono::seconds(6), c.frequencyHz, c.amplitudeDeg}};
    const auto kept = segmentRecording(synthesise(s));
    ASSERT_EQ(kept.size(), 1u) << jointPairName(c.pair) << " " << c.frequencyHz;
    const auto& g = kept[0];
    ASSERT_EQ(g.pair, c.pair);
    const auto l = g.uniform(g.seriesDeg(c.pair, Side::Left));
    const auto r = g.uniform(g.seriesDeg(c.pair, Side::Right));
    std::vector<double> both(l.samples.size());
    for (std::size_t i = 0; i < both.size(); ++i) both[i] = (l.samples[i] + r.samples[i]) / 2.0;
    const auto f = periodicFeatures(both, l.rateHz);
    ASSERT_TRUE(f.periodic) << jointPairName(c.pair) << " " << c.frequencyHz;
    EXPECT_NEAR(f.frequencyHz, c.frequencyHz, 0.05 * c.frequencyHz) << jointPairName(c.pair);
    EXPECT_NEAR(f.periodSeconds, 1.0 / c.frequencyHz, 0.05 / c.frequencyHz);
    EXPECT_NEAR(f.amplitude, c.amplitudeDeg, 0.05 * c.amplitudeDeg) << jointPairName(c.pair);
    EXPECT_GE(f.cycles, 4u);
  }
}

TEST(Features, ExactOnAPureSinusoidAndNotPeriodicOnNoiseOrARamp) {
  std::vector<double> sine, ramp;
  for (int i = 0; i < 500; ++i) {
    sine.push_back(10.0 + 7.0 * std::sin(2.0 * 3.141592653589793 * 1.7 * i / 100.0));
    ramp.push_back(0.1 * i);
  }
  const auto f = periodicFeatures(sine, 100.0);
  ASSERT_TRUE(f.periodic);
  EXPECT_NEAR(f.frequencyHz, 1.7, 0.017);  // 1 %
  EXPECT_NEAR(f.amplitude, 7.0, 0.05);
  EXPECT_NEAR(f.mean, 10.0, 0.3);  // 8.5 cycles: half a cycle off the mean
  EXPECT_FALSE(periodicFeatures(ramp, 100.0).periodic);
  std::vector<double> noise;
  std::uint64_t x = 12345;
  for (int i = 0; i < 500; ++i) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    noise.push_back(static_cast<double>(x >> 40) / static_cast<double>(1ULL << 24));
  }
  EXPECT_FALSE(periodicFeatures(noise, 100.0).periodic);
  EXPECT_FALSE(periodicFeatures(std::vector<double>(3, 1.0), 100.0).periodic);
}

TEST(Vertical, AWholeBodyBobIsKeptWithItsHeightAndRateAndFlapsOfTheFingersAreNot) {
  SyntheticStream s;
  s.length = std::chrono::seconds(14);
  s.bounces = {{at(2.0), std::chrono::seconds(5), 1.2, 6.0}};
  s.gestures = {{JointPair::Finger, at(9.0), std::chrono::seconds(4), 2.0, 25.0}};
  VerticalSegmenter v;
  std::vector<VerticalSegment> kept;
  v.setListener({.kept = [&](const VerticalSegment& g) { kept.push_back(g); }, .discarded = {}});
  for (const auto& f : synthesise(s)) v.push(f);
  v.flush(at(14.0));
  ASSERT_EQ(kept.size(), 1u);  // finger flaps move no point up and down
  const auto& g = kept[0];
  EXPECT_NEAR(toSeconds(g.start), 2.2, 0.3);
  EXPECT_GT(toSeconds(g.length()), 4.5);
  double rate = 0.0;
  const auto z = g.uniformHeight(g.point, rate);
  const auto f = periodicFeatures(z, rate);
  ASSERT_TRUE(f.periodic);
  EXPECT_NEAR(f.frequencyHz, 1.2, 0.06);
  EXPECT_NEAR(f.amplitude, 6.0, 0.3);
}

}  // namespace
}  // namespace director::segment
