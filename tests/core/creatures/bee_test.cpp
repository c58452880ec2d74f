// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee's motor programs (Table 4.2, 3.3.2) as trajectories over animation cycles:
///        frequency, range, bounce height and forward speed scale with the normalised parameters
///        as docs/bee-protocol.md says; repeat counts end the motion; `control` reproduces
///        recorded joint data on the wings, in step with a bounce (3.3.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/creatures/bee.hpp"

namespace director::creatures {
namespace {

constexpr double kDt = 1.0 / 60.0;

struct Trace {
  std::vector<BeePose> poses;
  std::vector<Eigen::Vector3d> root;
  std::vector<std::size_t> programs;
};

Trace run(Bee& bee, int cycles) {
  Trace t;
  for (int i = 0; i < cycles; ++i) {
    bee.cycle(bee.cycles(), kDt);
    t.poses.push_back(bee.pose());
    t.root.push_back(bee.state().rootCm);
    t.programs.push_back(bee.programs().size());
  }
  return t;
}

// Upward zero crossings of the left wing: completed flap cycles.
int flapCycles(const Trace& t, std::size_t from = 0, std::size_t to = SIZE_MAX) {
  int n = 0;
  to = std::min(to, t.poses.size());
  for (std::size_t i = from + 1; i < to; ++i) {
    if (t.poses[i - 1].wingDeg[0] < 0.0 && t.poses[i].wingDeg[0] >= 0.0) ++n;
  }
  return n;
}

double maxAbsWing(const Trace& t, int w = 0) {
  double m = 0.0;
  for (const auto& p : t.poses) m = std::max(m, std::abs(p.wingDeg[w]));
  return m;
}

void exec(Bee& bee, std::string_view line) {
  const Status s = bee.execute(line);
  ASSERT_TRUE(s) << line << ": " << s.toString();
}

TEST(BeeFly, AverageFlightIsHalfRangeMedianRateHalfHeight) {
  // 3.3.2: 0.5 for all parameters — "the wings will be driven through half
  // of their range, their flapping rate will be the median, and the bee
  // will bounce half of the maximum height".
  Bee bee;
  exec(bee, "fly 30 0.5 0.5 0.5 0.5");
  const auto t = run(bee, 600);  // 10 s
  const BeeConfig& c = bee.config();
  EXPECT_NEAR(maxAbsWing(t), 0.5 * c.wingMaxDeg, 0.01 * c.wingMaxDeg);
  EXPECT_NEAR(maxAbsWing(t, 1), 0.5 * c.wingMaxDeg, 0.01 * c.wingMaxDeg);
  // Median rate 2.25 Hz: 22 full cycles in the first 10 s (one starts at 0).
  EXPECT_EQ(flapCycles(t), 22);
  double top = 0.0;
  for (const auto& r : t.root) top = std::max(top, r.z() - c.altitudeCm);
  EXPECT_NEAR(top, 0.5 * c.maxBounceCm, 0.2);
  // Around the circle at half speed: 45°/s.
  EXPECT_NEAR(t.poses[59].circleDeg, 45.0, 1e-9);
  EXPECT_NEAR(t.root[0].norm(), std::hypot(c.circleRadiusCm, c.altitudeCm), 1e-6);
  EXPECT_NEAR(std::hypot(t.root[300].x(), t.root[300].y()), c.circleRadiusCm, 1e-6);
}

TEST(BeeFly, FrequencyRangeHeightAndSpeedScaleWithTheParameters) {
  for (const double u : {0.0, 0.25, 0.5, 1.0}) {
    Bee bee;
    const BeeConfig& c = bee.config();
    const std::string v = formatNumber(u);
    exec(bee, "fly 1000 " + v + " " + v + " " + v + " " + v);
    const auto t = run(bee, 1200);  // 20 s
    const double f = c.minFlapHz + u * (c.maxFlapHz - c.minFlapHz);
    // Whole cycles completed in 20 s, counting the one that starts at 0.
    if (u > 0.0) {
      EXPECT_EQ(flapCycles(t), static_cast<int>(std::ceil(20.0 * f - 1e-9)) - 1) << u;
    }
    EXPECT_NEAR(maxAbsWing(t), u * c.wingMaxDeg, 0.02 * c.wingMaxDeg + 1e-9) << u;
    double top = 0.0;
    for (const auto& r : t.root) top = std::max(top, r.z() - c.altitudeCm);
    EXPECT_NEAR(top, u * c.maxBounceCm, 0.02 * c.maxBounceCm + 1e-9) << u;
    EXPECT_NEAR(t.poses[59].circleDeg, u * c.maxForwardDegPerS, 1e-9) << u;
  }
}

TEST(BeeFly, TheRepeatCountEndsTheMotion) {
  Bee bee;
  exec(bee, "fly 3 0.5 0.5 0.5 0.5");
  // 3 cycles at 2.25 Hz = 1.333 s = 80 animation cycles.
  ASSERT_EQ(bee.programs().size(), 1u);
  EXPECT_NEAR(bee.programs()[0].durationSeconds, 3.0 / 2.25, 1e-12);
  const auto t = run(bee, 200);
  EXPECT_EQ(t.programs[79], 1u);
  EXPECT_EQ(t.programs[80], 0u);
  EXPECT_EQ(flapCycles(t), 3);  // each cycle ends on an upward crossing (the last onto rest)
  // At rest after the end: wings level, no bounce, no forward motion.
  for (std::size_t i = 80; i < t.poses.size(); ++i) {
    EXPECT_EQ(t.poses[i].wingDeg[0], 0.0);
    EXPECT_EQ(t.poses[i].bounceCm, 0.0);
    EXPECT_EQ(t.poses[i].circleDeg, t.poses[80].circleDeg);
  }
  EXPECT_NEAR(t.poses[80].circleDeg, 45.0 * 80 / 60.0, 1e-9);
}

TEST(BeeBounce, BouncesAtItsSpeedAndHeightAndFlapsOnlyIfAsked) {
  Bee bee;
  exec(bee, "bounce 4 1 1");  // 2 Hz, full height, default forward, wings still
  const auto t = run(bee, 180);
  const BeeConfig& c = bee.config();
  EXPECT_EQ(t.programs[119], 1u);  // 4 bounces at 2 Hz: 2 s
  EXPECT_EQ(t.programs[120], 0u);
  double top = 0.0;
  for (const auto& p : t.poses) top = std::max(top, p.bounceCm);
  EXPECT_NEAR(top, c.maxBounceCm, 1e-9);  // 2 Hz peaks land on a cycle
  EXPECT_EQ(maxAbsWing(t), 0.0);
  Bee flapping;
  exec(flapping, "bounce 30 0.5 0.5 0.5 0.5");
  EXPECT_NEAR(maxAbsWing(run(flapping, 240)), 0.5 * c.wingMaxDeg, 0.5);
}

TEST(BeeFlap, EachWingHasItsOwnRangeAndRate) {
  Bee bee;
  exec(bee, "flap 4 1 0 0.5 1");  // left ±60 at 0.5 Hz, right ±30 at 4 Hz
  const auto t = run(bee, 600);
  EXPECT_NEAR(maxAbsWing(t, 0), 60.0, 0.1);
  EXPECT_NEAR(maxAbsWing(t, 1), 30.0, 0.6);  // 15 samples per 4 Hz cycle
  // Right wing: 4 cycles in 1 s, then rests while the left goes on.
  for (std::size_t i = 61; i < 480; ++i) EXPECT_EQ(t.poses[i].wingDeg[1], 0.0) << i;
  EXPECT_EQ(t.programs[479], 1u);  // left: 4 cycles at 0.5 Hz = 8 s = 480 cycles
  EXPECT_EQ(t.programs[480], 0u);
}

TEST(BeeHoldPuffTurnShake, DoWhatTheTableSays) {
  Bee bee;
  const BeeConfig& c = bee.config();
  exec(bee, "hold 2 head 1 0.5");
  auto t = run(bee, 130);
  EXPECT_EQ(t.poses[0].headPitchDeg, c.headPitchDeg);
  EXPECT_EQ(t.poses[0].headYawDeg, 0.0);
  EXPECT_EQ(t.programs[119], 1u);
  EXPECT_EQ(t.poses[120].headPitchDeg, 0.0);  // two one-second holds, then rest

  exec(bee, "puff 1 1 0.5");
  t = run(bee, 61);
  EXPECT_NEAR(t.poses[30].puff.x(), c.maxPuff, 1e-9);  // peak mid-cycle
  EXPECT_NEAR(t.poses[30].puff.y(), c.maxPuff / 2.0, 1e-9);
  EXPECT_EQ(bee.state().segment("body")->scale.z(), 1.0);  // back to size after one cycle

  exec(bee, "turn 2 yaw 90");  // two quarter turns over 2 s
  t = run(bee, 121);
  EXPECT_NEAR(t.poses[60].attitudeDeg.z(), 90.0, 1e-9);
  EXPECT_NEAR(bee.state().angle("body", "yaw"), 180.0, 1e-9);  // committed at the end

  exec(bee, "shake 10 1 0");  // 8 Hz, side to side
  t = run(bee, 60);
  double roll = 0.0;
  for (const auto& p : t.poses) roll = std::max(roll, std::abs(p.attitudeDeg.x()));
  EXPECT_NEAR(roll, c.shakeRollDeg, 0.5);
  exec(bee, "stop");
  EXPECT_TRUE(bee.programs().empty());
  run(bee, 1);
  EXPECT_EQ(bee.state().angle("body", "yaw"), 0.0);  // stop levels the bee
  EXPECT_FALSE(bee.quitRequested());
  exec(bee, "quit");
  EXPECT_TRUE(bee.quitRequested());
}

std::vector<double> wave(std::size_t n, double centre, double amplitude, double cyclesPerSample) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) {
    v.push_back(centre + amplitude * std::sin(2.0 * std::numbers::pi * cyclesPerSample *
                                              static_cast<double>(i)));
  }
  return v;
}

TEST(BeeControl, ReproducesTheRecordedJointDataOnTheWings) {
  // §4.2.2: each cycle the data is read for the new angle values, which are
  // normalised by the joint's range and mapped onto the wings. Data at the
  // animation rate: one sample per cycle, exactly.
  Bee bee;
  const auto left = wave(90, 10.0, 30.0, 1.0 / 30.0);
  const auto right = wave(90, -20.0, 15.0, 1.0 / 45.0);
  bee.loadData("left.wrist.pitch", 60.0, left);
  bee.loadData("right.wrist.pitch", 60.0, right);
  exec(bee, "control 2 wings wrist");
  const auto t = run(bee, 200);
  const JointRange wrist = bee.config().ranges.range(body::Dof::LeftWristPitch);
  const auto wing = [&](double deg) { return -60.0 + 120.0 * wrist.normalise(deg); };
  for (std::size_t k = 0; k < 180; ++k) {
    EXPECT_NEAR(t.poses[k].wingDeg[0], wing(left[k % 90]), 1e-6) << k;
    EXPECT_NEAR(t.poses[k].wingDeg[1], wing(right[k % 90]), 1e-6) << k;
  }
  EXPECT_EQ(t.programs[179], 1u);  // two passes through 1.5 s of data
  EXPECT_EQ(t.programs[180], 0u);
  EXPECT_EQ(t.poses[180].wingDeg[0], 0.0);
}

TEST(BeeControl, ResamplesDataRecordedAtOtherRates) {
  Bee bee;
  const auto data = wave(300, 45.0, 40.0, 1.0 / 100.0);  // 1 Hz at 100 Hz, 3 s
  bee.loadData("left.elbow.flex", 100.0, data);
  exec(bee, "control 1 left-wing left.elbow.flex");
  const auto t = run(bee, 181);
  const JointRange elbow = bee.config().ranges.range(body::Dof::LeftElbowFlex);
  for (std::size_t k = 0; k < 180; ++k) {
    const double truth = 45.0 + 40.0 * std::sin(2.0 * std::numbers::pi * k * kDt);
    EXPECT_NEAR(t.poses[k].wingDeg[0], -60.0 + 120.0 * elbow.normalise(truth), 0.05) << k;
    EXPECT_EQ(t.poses[k].wingDeg[1], 0.0);
  }
  EXPECT_EQ(t.programs[180], 0u);
}

TEST(BeeControl, RunsInStepWithABounceAndYieldsToANewFly) {
  Bee bee;
  const auto data = wave(60, 10.0, 30.0, 1.0 / 20.0);
  bee.loadData("left.finger.flex", 60.0, data);
  bee.loadData("right.finger.flex", 60.0, data);
  exec(bee, "bounce 30 0.5 0.5 0.5 0.5");
  exec(bee, "control 5 wings finger");
  const auto programs = bee.programs();
  ASSERT_EQ(programs.size(), 2u);
  EXPECT_EQ(programs[0].startCycle, programs[1].startCycle);  // same cycle: synchronous
  const auto t = run(bee, 120);
  const JointRange finger{0.0, 90.0};
  for (std::size_t k = 0; k < 120; ++k) {
    // Wings from the data (control outranks bounce's fallback flap) ...
    EXPECT_NEAR(t.poses[k].wingDeg[0], -60.0 + 120.0 * finger.normalise(data[k % 60]), 1e-6);
    // ... while the bounce program moves the body up and down.
    const double f = 0.25 + 0.5 * 1.75;
    EXPECT_NEAR(t.poses[k].bounceCm, 15.0 * (1 - std::cos(2 * std::numbers::pi * f * k * kDt)) / 2,
                1e-9);
  }
  EXPECT_EQ(bee.state().activity, (std::vector<std::string>{"bounce#1", "control#2"}));
  // A later fly owns wings, bounce and speed: both are replaced.
  exec(bee, "fly 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ(bee.state().activity, (std::vector<std::string>{"fly#3"}));
}

TEST(BeeControl, WithoutDataIsAnErrorThatSaysWhatIsMissing) {
  Bee bee;
  const Status s = bee.execute("control 3 wings wrist");
  EXPECT_EQ(s.code(), Errc::InvalidArgument);
  EXPECT_NE(s.reason().find("left.wrist.pitch or right.wrist.pitch"), std::string::npos);
  EXPECT_TRUE(bee.programs().empty());
  EXPECT_EQ(bee.execute("fly 30 2 0.5 0.5").code(), Errc::InvalidArgument);
  EXPECT_EQ(bee.execute("frames on").code(), Errc::Unsupported);
  // data lines load what control reads.
  exec(bee, "data left.wrist.pitch 60 0 10 20");
  exec(bee, "control 1 wings wrist");  // one side is enough: both wings follow it
  const auto t = run(bee, 3);
  EXPECT_EQ(t.poses[1].wingDeg[0], t.poses[1].wingDeg[1]);
}

TEST(BeeControl, LoadSegmentMakesEveryChannelAvailable) {
  segment::Segment seg;
  for (int i = 0; i < 50; ++i) {
    seg.sampleAt.push_back(kTimeZero + std::chrono::milliseconds(10 * i));
    std::array<double, body::kDofCount> a{};
    a[body::index(body::Dof::RightWristPitch)] = i;
    for (int f = 0; f < 8; ++f)
      a[body::index(body::Dof::LeftForeMcp) + static_cast<std::size_t>(f)] = 2.0 * i;
    seg.angleDeg.push_back(a);
  }
  Bee bee;
  bee.loadSegment(seg);
  EXPECT_TRUE(bee.hasData("right.wrist.pitch"));
  EXPECT_TRUE(bee.hasData("left.finger.flex"));
  EXPECT_TRUE(bee.hasData("neck.twist"));
  exec(bee, "control 1 head left.finger.flex");
  const auto t = run(bee, 2);
  // 30 of 0–90 normalised → 1/3 → head pitch −30 + 60/3 = −10 at t = 1/60 s
  // (sample 1.667 at 100 Hz → finger flex 3.33).
  EXPECT_NEAR(t.poses[1].headPitchDeg, -30.0 + 60.0 * (2.0 * 100.0 / 60.0) / 90.0, 1e-6);
}

}  // namespace
}  // namespace director::creatures

namespace director::creatures {
namespace {

TEST(BeeControl, NewDataDoesNotChangeARunningControl) {
  Bee bee;
  bee.loadData("left.elbow.flex", 60.0, std::vector<double>(60, 0.0));
  ASSERT_TRUE(bee.execute("control 1 left-wing left.elbow.flex"));
  bee.cycle(0, 1.0 / 60.0);
  EXPECT_EQ(bee.pose().wingDeg[0], -60.0);  // 0 of 0–138
  bee.loadData("left.elbow.flex", 60.0, std::vector<double>(10, 138.0));
  bee.cycle(1, 1.0 / 60.0);
  EXPECT_EQ(bee.pose().wingDeg[0], -60.0);  // still its own data
  ASSERT_TRUE(bee.execute("control 1 left-wing left.elbow.flex"));
  bee.cycle(2, 1.0 / 60.0);
  EXPECT_EQ(bee.pose().wingDeg[0], 60.0);  // the new control reads the new data
}

}  // namespace
}  // namespace director::creatures
