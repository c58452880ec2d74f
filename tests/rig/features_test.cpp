// SPDX-License-Identifier: MIT
/// @file
/// @brief The feature level (core/bms/features.hpp): eye fixations and head nods detected from
///        the body stream of the emulated thesis rig performing saccades and the built-in
///        head-nod, as a BMS client receives it; and from hand-made streams, the edges: a blink
///        ends a fixation, a slow dip is no nod, a short look is no fixation.
#include "core/bms/features.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/bms/values.hpp"
#include "core/scheduler.hpp"
#include "rig/sim_rig.hpp"

namespace director::bms {
namespace {

using namespace std::chrono_literals;
using body::Dof;

// Looks at four targets (the eye jumps between them), then nods three times.
const char* kLookAndNod = R"(name: look-and-nod
keyframes:
  - {channel: eye.azimuth, interpolation: step, points: [[0, 0], [0.6, 10], [1.2, -6], [1.8, 4]]}
  - {channel: eye.elevation, interpolation: step, points: [[0, 0], [0.6, 5], [1.2, -3], [1.8, 0]]}
holds:
  - {start: 2.5, stop: 4.5, ramp_in: 0.3, ramp_out: 0.3, pose: {neck.elevation: -8}}
periodic:
  - {channel: neck.elevation, frequency_hz: 1.5, amplitude: 12, phase_deg: 90, start: 2.5, stop: 4.5, ramp_in: 0.3, ramp_out: 0.3}
)";

TEST(Features, FixationsAndNodsOfTheEmulatedRig) {
  VirtualScheduler sched;
  const rig::RigFile rigFile = rig::thesisRig();
  motion::MotionScript m;
  ASSERT_TRUE(motion::MotionScript::parse(kLookAndNod, &m));
  motion::ScriptedSubject subject = motion::ScriptedSubject::nominal(rigFile.body, m);
  subject.setNoise(false);
  rig::SimRig sim(sched, rigFile, subject, subject.model().subject(), 2);
  ASSERT_TRUE(sim.start());
  ASSERT_TRUE(sim.runUntilStreaming(20s));
  const Instant t0 = sched.now() + 100ms;
  subject.setStart(t0);
  FeatureDetector detector;
  std::vector<Feature> found;
  ClientSession::Handlers handlers;
  handlers.sample = [&](const BodySample& s) {
    for (const Feature& f : detector.add(s)) found.push_back(f);
  };
  Status status;
  auto connection =
      sim.connect({body::kMaskEYE | body::kMaskHED, toMilliHz(60.0), Mode::Stream}, handlers, status);
  ASSERT_TRUE(status) << status.reason();
  sim.runUntil(t0 + 5s);
  for (const Feature& f : detector.finish()) found.push_back(f);

  std::vector<Feature> fixations, nods;
  for (const Feature& f : found) (f.kind == Feature::Kind::Fixation ? fixations : nods).push_back(f);
  for (const Feature& f : found) std::printf("  %s\n", describe(f, t0).c_str());
  // The four looks (the last one lasts to the end: the head's nods move
  // the eye with it only through the head, the eye angles stay put).
  ASSERT_EQ(fixations.size(), 4u);
  const double want[4][2] = {{0, 0}, {10, 5}, {-6, -3}, {4, 0}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(fixations[i].azimuthDeg, want[i][0], 0.3) << i;
    EXPECT_NEAR(fixations[i].elevationDeg, want[i][1], 0.3) << i;
  }
  EXPECT_NEAR(toSeconds(fixations[1].start - t0), 0.6, 0.05);
  EXPECT_NEAR(toSeconds(fixations[1].end - t0), 1.2, 0.05);
  // "Nods three times" (the built-in head-nod's dips, here from 2.5 s).
  ASSERT_EQ(nods.size(), 3u);
  for (const Feature& n : nods) {
    EXPECT_GT(toSeconds(n.start - t0), 2.4);
    EXPECT_LT(toSeconds(n.end - t0), 4.8);
    EXPECT_GT(n.amplitudeDeg, 10.0);
  }
}

// A hand-made stream at 100 Hz: `eye(t)` (NaN for none) and `head(t)`.
template <typename Eye, typename Head>
std::vector<Feature> detect(double seconds, Eye eye, Head head) {
  FeatureDetector d;
  Differentiator diff;
  std::vector<Feature> out;
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i * 0.01;
    body::BodyFrame f = nanFrame();
    const auto [az, el] = eye(t);
    f.angle(Dof::EyeAzimuth) = az;
    f.angle(Dof::EyeElevation) = el;
    f.angle(Dof::NeckElevation) = head(t);
    DataRecord r;
    r.frameSequence = static_cast<std::uint32_t>(i + 1);
    r.mask = body::kMaskEYE | body::kMaskHED;
    r.modelUpdatedAt = Instant{fromSeconds(t)};
    quantizeFrame(f, r.mask, r.values);
    for (const Feature& x : d.add(diff.make(r, r.modelUpdatedAt))) out.push_back(x);
  }
  for (const Feature& x : d.finish()) out.push_back(x);
  return out;
}

TEST(Features, ABlinkEndsAFixationAndAShortLookIsNone) {
  const double nan = std::nan("");
  const auto found = detect(
      1.0,
      [&](double t) {
        if (t >= 0.4 && t < 0.5) return std::pair{nan, nan};   // a blink
        if (t >= 0.5 && t < 0.55) return std::pair{20.0, 0.0};  // 50 ms: too short
        return std::pair{t < 0.4 ? 0.0 : 5.0, 0.0};
      },
      [](double) { return 0.0; });
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].kind, Feature::Kind::Fixation);
  EXPECT_NEAR(toSeconds(found[0].end.time_since_epoch()), 0.39, 1e-6);
  EXPECT_NEAR(found[1].azimuthDeg, 5.0, 1e-6);
  EXPECT_NEAR(toSeconds(found[1].start.time_since_epoch()), 0.55, 1e-6);
}

TEST(Features, ASlowDipIsNoNodAQuickOneIs) {
  const auto head = [](double t) {
    constexpr double kPi = 3.14159265358979;
    if (t < 3.0) return -15.0 * std::sin(kPi * t / 3.0);  // a 3 s dip: a posture change
    if (t >= 3.5 && t < 4.0) return -10.0 * std::sin(kPi * (t - 3.5) / 0.5);  // a 0.5 s nod
    return 0.0;
  };
  const auto found = detect(4.5, [](double) { return std::pair{std::nan(""), std::nan("")}; }, head);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, Feature::Kind::Nod);
  EXPECT_GT(toSeconds(found[0].start.time_since_epoch()), 3.4);
  EXPECT_NEAR(found[0].amplitudeDeg, 10.0, 0.2);
}

}  // namespace
}  // namespace director::bms
