// SPDX-License-Identifier: MIT
/// @file
/// @brief The segmenter on synthetic joint streams with known gestures (thesis 3.4.2, 4.2.1): the
///        thesis's gestures cross the 20-unit threshold and idle does not; boundaries land where
///        the filter model predicts; the right pair wins; short bursts are discarded; online
///        equals offline.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "core/random.hpp"
#include "core/scheduler.hpp"
#include "core/segment/segmenter.hpp"
#include "core/segment/synthetic.hpp"

namespace director::segment {
namespace {

using namespace std::chrono_literals;

Instant at(double seconds) {
  return kTimeZero + fromSeconds(seconds);
}

// The thesis's gestures as we synthesise them (docs/segmenter.md).
SyntheticGesture armFlaps(double t0, double seconds = 4.0) {
  return {JointPair::Shoulder, at(t0), fromSeconds(seconds), 1.0, 25.0};
}
SyntheticGesture wristFlaps(double t0, double seconds = 4.0) {
  return {JointPair::Wrist, at(t0), fromSeconds(seconds), 2.5, 20.0};
}
SyntheticGesture fingerFlaps(double t0, double seconds = 4.0) {
  return {JointPair::Finger, at(t0), fromSeconds(seconds), 2.0, 25.0};
}
SyntheticGesture elbowSwing(double t0, double seconds = 4.0) {
  return {JointPair::Elbow, at(t0), fromSeconds(seconds), 1.0, 25.0};
}

std::vector<body::BodyFrame> stream(std::vector<SyntheticGesture> gestures, double seconds = 12.0,
                                    std::uint64_t seed = 7) {
  SyntheticStream s;
  s.length = fromSeconds(seconds);
  s.seed = seed;
  s.gestures = std::move(gestures);
  return synthesise(s);
}

double maxFiltered(std::span<const body::BodyFrame> frames, const SegmenterConfig& config = {}) {
  Segmenter segmenter(config);
  double peak = 0.0;
  for (const auto& f : frames) {
    const auto& e = segmenter.push(f);
    peak = std::max(peak, *std::max_element(e.filtered.begin(), e.filtered.end()));
  }
  return peak;
}

TEST(Segmenter, ThesisGesturesCrossTwentyUnitsAndIdleDoesNot) {
  const SegmenterConfig config;
  const double threshold = config.thresholdValue();
  EXPECT_EQ(threshold, 20.0);
  for (const auto& g : {armFlaps(1.0), wristFlaps(1.0), fingerFlaps(1.0), elbowSwing(1.0)}) {
    const double mean = steadyEnergy(g, config.inertia[static_cast<std::size_t>(g.pair)]);
    EXPECT_GT(mean, 2.0 * threshold) << jointPairName(g.pair);
    EXPECT_GT(maxFiltered(stream({g})), 1.5 * threshold) << jointPairName(g.pair);
  }
  // Idle: jitter (σ 0.3° on every angle at 100 Hz) and breathing, for a
  // minute: two orders of magnitude below the threshold.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto idle = stream({}, 60.0, seed);
    EXPECT_LT(maxFiltered(idle), threshold / 20.0);
    EXPECT_TRUE(segmentRecording(idle).empty());
  }
  // Even a jittery sensor (σ 1.5°) stays below.
  SyntheticStream noisy;
  noisy.length = 30s;
  noisy.noiseDeg = 1.5;
  EXPECT_LT(maxFiltered(synthesise(noisy)), threshold / 2.0);
}

// Boundaries: the filtered energy of a gesture of steady mean Ē rises as
// Ē·s(t) (the cascade's step response) from t0 + span/2 and decays as
// Ē·(1 − s(t)) from t1 + span/2, so the segment opens and closes where
// those cross the threshold. The tolerance (0.1 s) covers the ripple of
// the squared flap that the filter lets through (a few % of Ē) and the
// 10 ms sampling.
struct Expected {
  double start;
  double end;
};
Expected predict(const SyntheticGesture& g, const SegmenterConfig& config) {
  const LowPass filter(config.cutoffHz);
  const double mean = steadyEnergy(g, config.inertia[static_cast<std::size_t>(g.pair)]);
  const double t = config.thresholdValue();
  const double half = toSeconds(config.velocitySpan) / 2.0;
  const double t0 = toSeconds(g.start - kTimeZero);
  const double t1 = t0 + toSeconds(g.length);
  return {t0 + half + filter.crossingAfterStep(t, mean),
          t1 + half + filter.crossingAfterStep(mean - t, mean)};
}

TEST(Segmenter, EachGestureGivesOneSegmentOfTheRightPairWithPredictedBoundaries) {
  const SegmenterConfig config;
  for (const auto& g : {armFlaps(2.0), wristFlaps(2.0), fingerFlaps(2.0), elbowSwing(2.0)}) {
    const auto segments = segmentRecording(stream({g}));
    ASSERT_EQ(segments.size(), 1u) << jointPairName(g.pair);
    const Segment& s = segments[0];
    EXPECT_EQ(s.pair, g.pair);
    const Expected e = predict(g, config);
    EXPECT_NEAR(toSeconds(s.start - kTimeZero), e.start, 0.1) << jointPairName(g.pair);
    EXPECT_NEAR(toSeconds(s.end - kTimeZero), e.end, 0.1) << jointPairName(g.pair);
    // And so, in terms of the gesture itself: the segment opens within a
    // second of the gesture's start and closes within 1.5 s of its end.
    EXPECT_GE(s.start, g.start);
    EXPECT_LE(s.start, g.start + 1s);
    EXPECT_GE(s.end, g.start + g.length);
    EXPECT_LE(s.end, g.start + g.length + 1500ms);
    EXPECT_GT(s.peakEnergy, config.thresholdValue());
    EXPECT_EQ(s.model, AttentionModel::KineticEnergy);
  }
}

TEST(Segmenter, SegmentHoldsTheRawFramesOfItsInterval) {
  const auto frames = stream({wristFlaps(2.0)});
  const auto segments = segmentRecording(frames);
  ASSERT_EQ(segments.size(), 1u);
  const Segment& s = segments[0];
  std::vector<const body::BodyFrame*> inside;
  for (const auto& f : frames) {
    if (f.updatedAt >= s.start && f.updatedAt < s.end) inside.push_back(&f);
  }
  ASSERT_EQ(s.size(), inside.size());
  for (std::size_t i = 0; i < inside.size(); ++i) {
    EXPECT_EQ(s.sampleAt[i], inside[i]->updatedAt);
    EXPECT_EQ(s.angleDeg[i], inside[i]->angleDeg);
  }
  const auto wrist = s.seriesDeg(JointPair::Wrist, Side::Right);
  EXPECT_EQ(wrist.front(), inside.front()->angle(body::Dof::RightWristPitch));
  // The flap's swing is in the data: 2A = 40° peak to peak (plus jitter).
  const auto [lo, hi] = std::minmax_element(wrist.begin(), wrist.end());
  EXPECT_NEAR(*hi - *lo, 40.0, 2.5);
}

TEST(Segmenter, ShortBurstsAreDiscardedLongOnesKept) {
  std::vector<Segment> discarded;
  // 1.5 s of arm flaps, then 5 s of finger flaps.
  const auto kept =
      segmentRecording(stream({armFlaps(1.0, 1.5), fingerFlaps(6.0, 5.0)}, 14.0), {}, &discarded);
  ASSERT_EQ(discarded.size(), 1u);
  EXPECT_EQ(discarded[0].pair, JointPair::Shoulder);
  EXPECT_LE(discarded[0].length(), 3s);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].pair, JointPair::Finger);
  EXPECT_GT(kept[0].length(), 3s);
  EXPECT_EQ(kept[0].id, 2u);  // ids count every segment opened
}

TEST(Segmenter, ListenerSeesOpenAndCloseAsTheyHappen) {
  const auto frames = stream({elbowSwing(2.0)});
  Segmenter segmenter;
  std::vector<std::string> log;
  segmenter.setListener({
      .opened =
          [&](JointPair p, Instant t) {
            log.push_back("open " + std::string(jointPairName(p)));
            EXPECT_EQ(segmenter.openSince(), std::optional<Instant>(t));
          },
      .kept =
          [&](const Segment& s) { log.push_back("kept " + std::string(jointPairName(s.pair))); },
      .discarded = [&](const Segment&) { log.push_back("discarded"); },
  });
  for (const auto& f : frames) segmenter.push(f);
  EXPECT_EQ(log, (std::vector<std::string>{"open elbow", "kept elbow"}));
  EXPECT_FALSE(segmenter.openPair());
}

TEST(Segmenter, OnlineSampleBySampleEqualsOffline) {
  const auto frames = stream(
      {armFlaps(1.0), fingerFlaps(7.0, 2.0), wristFlaps(11.0, 5.0), elbowSwing(19.0)}, 26.0, 11);
  std::vector<Segment> offlineDiscarded;
  const auto offline = segmentRecording(frames, {}, &offlineDiscarded);
  ASSERT_EQ(offline.size(), 3u);
  ASSERT_EQ(offlineDiscarded.size(), 1u);

  // Online: each frame delivered by the executor at its own instant.
  VirtualScheduler scheduler;
  Segmenter online;
  std::vector<Segment> kept, discarded;
  online.setListener({.opened = {},
                      .kept = [&](const Segment& s) { kept.push_back(s); },
                      .discarded = [&](const Segment& s) { discarded.push_back(s); }});
  for (const auto& f : frames) {
    scheduler.scheduleAt(f.updatedAt, [&online, &f] { online.push(f); });
  }
  scheduler.runUntilIdle();
  online.flush(frames.back().updatedAt);
  ASSERT_EQ(kept.size(), offline.size());
  ASSERT_EQ(discarded.size(), offlineDiscarded.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(kept[i].id, offline[i].id);
    EXPECT_EQ(kept[i].pair, offline[i].pair);
    EXPECT_EQ(kept[i].start, offline[i].start);
    EXPECT_EQ(kept[i].end, offline[i].end);
    EXPECT_EQ(kept[i].peakEnergy, offline[i].peakEnergy);
    EXPECT_EQ(kept[i].energyIntegral, offline[i].energyIntegral);
    EXPECT_EQ(kept[i].angleDeg, offline[i].angleDeg);
  }
  EXPECT_EQ(kept[0].pair, JointPair::Shoulder);
  EXPECT_EQ(kept[1].pair, JointPair::Wrist);
  EXPECT_EQ(kept[2].pair, JointPair::Elbow);
}

TEST(Segmenter, MomentumFavoursTheMassivePartsKineticEnergyTheFastOnes) {
  // §3.4.2: with momentum "the more massive parts were always selected";
  // kinetic energy favours faster parts. Fast finger flaps over a gentle
  // arm swing: energy picks the fingers, momentum the shoulders.
  const auto frames = stream(
      {{JointPair::Finger, at(1.0), 5s, 2.5, 30.0}, {JointPair::Shoulder, at(1.0), 5s, 1.0, 12.0}},
      9.0);
  const auto energy = segmentRecording(frames);
  ASSERT_EQ(energy.size(), 1u);
  EXPECT_EQ(energy[0].pair, JointPair::Finger);
  const auto momentum = segmentRecording(frames, {.model = AttentionModel::Momentum});
  ASSERT_EQ(momentum.size(), 1u);
  EXPECT_EQ(momentum[0].pair, JointPair::Shoulder);
  EXPECT_EQ(momentum[0].model, AttentionModel::Momentum);
  EXPECT_EQ(momentum[0].threshold, 6.0);
}

TEST(Segmenter, PowerAndPositionModelsSegmentTheirGesturesAndIgnoreIdle) {
  const auto idle = stream({}, 30.0, 5);
  for (const auto model :
       {AttentionModel::Power, AttentionModel::PositionKineticEnergy, AttentionModel::Momentum}) {
    const SegmenterConfig config{.model = model};
    EXPECT_LT(maxFiltered(idle, config), config.thresholdValue() / 5.0)
        << attentionModelName(model);
  }
  for (const auto model : {AttentionModel::Power, AttentionModel::Momentum}) {
    const auto wrist = segmentRecording(stream({wristFlaps(2.0)}), {.model = model});
    ASSERT_EQ(wrist.size(), 1u) << attentionModelName(model);
    EXPECT_EQ(wrist[0].pair, JointPair::Wrist) << attentionModelName(model);
  }
  // The landmark model reads absolute point speeds: an elbow swing moves
  // the wrist point (the forearm's landmark) and is seen; in an arm flap
  // the wrist point travels farthest, so the forearm's landmark (elbow
  // pair) outweighs the upper arm's despite its smaller mass; a wrist flap
  // moves the palm point a few cm and stays below the threshold — why the
  // thesis read joint angles where landmarks say little.
  const SegmenterConfig position{.model = AttentionModel::PositionKineticEnergy};
  const auto swing = segmentRecording(stream({elbowSwing(2.0)}), position);
  ASSERT_EQ(swing.size(), 1u);
  EXPECT_EQ(swing[0].pair, JointPair::Elbow);
  const auto flaps = segmentRecording(stream({armFlaps(2.0)}), position);
  ASSERT_EQ(flaps.size(), 1u);
  EXPECT_EQ(flaps[0].pair, JointPair::Elbow);
  EXPECT_TRUE(segmentRecording(stream({wristFlaps(2.0)}), position).empty());
}

TEST(Segmenter, StalePartsContributeNothingAndDoNotJumpWhenTheyReturn) {
  auto frames = stream({}, 10.0);
  // The left glove and arm go silent for a second; when they come back the
  // arm is 40° higher (it moved while unobserved).
  for (auto& f : frames) {
    const double t = toSeconds(f.updatedAt - kTimeZero);
    if (t >= 4.0 && t < 5.0) f.stale = body::kMaskLA | body::kMaskLH;
    if (t >= 5.0) f.angle(body::Dof::LeftShoulderElevation) += 40.0;
  }
  EXPECT_LT(maxFiltered(frames), 1.0);
  // Without the stale marks the same jump is a burst of energy (discarded
  // as short, but seen).
  for (auto& f : frames) f.stale = 0;
  EXPECT_GT(maxFiltered(frames), 1.0);
}

TEST(Segmenter, LongGesturesAreCutAtMaxSegmentToBoundMemory) {
  const auto frames = stream({armFlaps(1.0, 25.0)}, 28.0);
  const auto segments = segmentRecording(frames, {.maxSegment = 10s});
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_TRUE(segments[0].truncated);
  EXPECT_EQ(segments[0].length(), 10s);
  EXPECT_TRUE(segments[1].truncated);
  EXPECT_EQ(segments[1].start, segments[0].end);
  EXPECT_FALSE(segments[2].truncated);
  for (const auto& s : segments) EXPECT_LE(s.size(), 1000u);
}

TEST(Segmenter, FramesThatGoBackInTimeAreIgnoredAndCounted) {
  auto frames = stream({}, 2.0);
  Segmenter segmenter;
  for (const auto& f : frames) segmenter.push(f);
  segmenter.push(frames[10]);
  segmenter.push(frames.back());
  EXPECT_EQ(segmenter.framesIgnored(), 2u);
  EXPECT_EQ(segmenter.framesSeen(), frames.size() + 2);
}

TEST(Segmenter, RunsAtOtherAndIrregularRates) {
  // 60 Hz and a jittered clock find the same gesture within the tolerance.
  SyntheticStream s;
  s.rateHz = 60.0;
  s.length = 12s;
  s.gestures = {wristFlaps(2.0)};
  auto frames = synthesise(s);
  const auto sixty = segmentRecording(frames);
  ASSERT_EQ(sixty.size(), 1u);
  Rng rng(3);
  for (std::size_t i = 1; i + 1 < frames.size(); ++i) {
    frames[i].updatedAt += std::chrono::microseconds(rng.uniformInt(-5000, 5000));
  }
  const auto jittered = segmentRecording(frames);
  ASSERT_EQ(jittered.size(), 1u);
  const Expected e = predict(wristFlaps(2.0), {});
  EXPECT_NEAR(toSeconds(sixty[0].start - kTimeZero), e.start, 0.1);
  EXPECT_NEAR(toSeconds(jittered[0].start - kTimeZero), e.start, 0.1);
  EXPECT_NEAR(toSeconds(jittered[0].end - kTimeZero), e.end, 0.1);
}

TEST(LowPass, CutoffIsMinusThreeDecibelsAndDelayIsTwoTau) {
  const LowPass filter(1.0 / 3.0);
  EXPECT_NEAR(filter.tauSeconds(), 0.3073, 1e-3);
  // Drive a sine at the cut-off and measure the settled amplitude.
  LowPass f(1.0 / 3.0);
  double peak = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double y = f.step(std::sin(2.0 * std::numbers::pi * (1.0 / 3.0) * k * 0.01), 10ms);
    if (k > 3000) peak = std::max(peak, y);
  }
  EXPECT_NEAR(peak, std::sqrt(0.5), 0.01);
  EXPECT_NEAR(filter.stepResponse(1.678 * filter.tauSeconds()), 0.5, 1e-3);
  EXPECT_NEAR(filter.crossingAfterStep(0.5, 1.0), 1.678 * filter.tauSeconds(), 1e-3);
}

TEST(JointPairs, NamesAndChannelsRoundTrip) {
  for (std::size_t p = 0; p < kJointPairCount; ++p) {
    const auto pair = static_cast<JointPair>(p);
    EXPECT_EQ(parseJointPair(jointPairName(pair)), pair);
    for (const Side side : {Side::Left, Side::Right}) {
      const auto back = parsePairChannel(pairChannelName(pair, side));
      ASSERT_TRUE(back);
      EXPECT_EQ(back->first, pair);
      EXPECT_EQ(back->second, side);
    }
  }
  EXPECT_EQ(pairChannelName(JointPair::Wrist, Side::Left), "left.wrist.pitch");
  EXPECT_EQ(pairChannelName(JointPair::Finger, Side::Right), "right.finger.flex");
  EXPECT_EQ(parseJointPair("fingers"), JointPair::Finger);
  EXPECT_FALSE(parseJointPair("knee"));
  body::BodyFrame f;
  for (int i = 0; i < 8; ++i) f.angleDeg[body::index(body::Dof::RightForeMcp) + i] = 10.0 * i;
  EXPECT_DOUBLE_EQ(fingerFlexDeg(f, Side::Right), 35.0);
}

}  // namespace
}  // namespace director::segment
