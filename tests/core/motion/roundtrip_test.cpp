// SPDX-License-Identifier: MIT
/// @file
/// @brief Scripted posture → forward model → the devices' quantisation → body model → angles and
///        positions, over a sweep of postures within the joint ranges. Prints the error
///        distributions (run the test binary to see them).
#include <gtest/gtest.h>

#include "tests/core/motion/test_support.hpp"

namespace director::motion::testing {
namespace {

struct Sweep {
  Errors arm{"arm angles (deg)"}, neck{"neck angles (deg)"}, eye{"eye angles (deg)"};
  Errors gloveSteps{"glove angles (raw steps)"}, positions{"positions (cm)"},
      axes{"N/A vectors (deg)"};
  Errors palmAxes{"palm N/A (wrist raw steps)"};
  Errors torso{"torso euler (deg)"};
};

Sweep runSweep(FlockFormat format, int count, std::uint64_t seed) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = unusualSubject(rig, 182.0, seed);
  const ForwardModel fm(rig, subject);
  EXPECT_TRUE(fm.valid()) << fm.status().toString();
  BodyModel model(rig, subject, {FilterMode::Latest, FilterMode::Latest, FilterMode::Latest});
  Rng rng(seed);
  Sweep s;
  for (int i = 0; i < count; ++i) {
    const Posture p = randomPosture(rng, rig.standingCm);
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    feed(model, fm, p, t, format);
    const BodyFrame& got = model.update(t);
    const BodyFrame want = expectedFrame(fm, p);
    EXPECT_EQ(got.stale, 0u) << i;
    for (std::size_t d = 0; d < kDofCount; ++d) {
      const auto dof = static_cast<Dof>(d);
      const double e = wrapDeg(got.angleDeg[d] - want.angleDeg[d]);
      const Part part = partOf(dof);
      const bool gloveDof = part == Part::LeftHand || part == Part::RightHand ||
                            dof == Dof::LeftWristPitch || dof == Dof::LeftWristYaw ||
                            dof == Dof::RightWristPitch || dof == Dof::RightWristYaw;
      if (gloveDof) {
        const Side side = d < kSideStride ? Side::Left : Side::Right;
        const auto sensors = gloveSensors(subject.glove(side).sensors);
        const Dof left = static_cast<Dof>(d < kSideStride ? d : d - kSideStride);
        for (std::size_t k = 0; k < sensors.size(); ++k) {
          if (sensors[k].kind == GloveSensorKind::Joint && sensors[k].dof == left) {
            s.gloveSteps.add(e / std::abs(subject.glove(side).sensor[k].gainDegPerCount));
          }
        }
      } else if (part == Part::Eye) {
        s.eye.add(e);
      } else if (part == Part::Head) {
        s.neck.add(e);
      } else {
        s.arm.add(e);
      }
    }
    for (std::size_t k = 0; k < kPointCount; ++k)
      s.positions.add((got.positionCm[k] - want.positionCm[k]).norm());
    for (std::size_t k = 0; k < kSegmentCount; ++k) {
      const double n =
          radToDeg(std::acos(std::clamp(got.axes[k].normal.dot(want.axes[k].normal), -1.0, 1.0)));
      const double a = radToDeg(
          std::acos(std::clamp(got.axes[k].approach.dot(want.axes[k].approach), -1.0, 1.0)));
      const auto segment = static_cast<Segment>(k);
      if (segment == Segment::LeftPalm || segment == Segment::RightPalm) {
        // The palm turns with the wrist's pitch and yaw, which are glove
        // sensors: its axes are as good as those two raw steps together.
        const Side side = segment == Segment::LeftPalm ? Side::Left : Side::Right;
        const GloveCalibration& g = subject.glove(side);
        const double step =
            std::abs(g.sensor[16].gainDegPerCount) + std::abs(g.sensor[17].gainDegPerCount);
        s.palmAxes.add(n / step);
        s.palmAxes.add(a / step);
      } else {
        s.axes.add(n);
        s.axes.add(a);
      }
    }
    for (int k = 0; k < 3; ++k) s.torso.add(wrapDeg(got.torsoEulerDeg[k] - want.torsoEulerDeg[k]));
  }
  return s;
}

void checkAndPrint(const Sweep& s, const char* title) {
  std::printf("%s\n", title);
  s.arm.print("");
  s.neck.print("");
  s.eye.print("");
  s.torso.print("");
  s.gloveSteps.print("");
  s.positions.print("");
  s.axes.print("");
  s.palmAxes.print("");
  EXPECT_LE(s.palmAxes.max(), 0.5 + 1e-9);
  EXPECT_LT(s.arm.max(), 0.5);
  EXPECT_LT(s.neck.max(), 0.5);
  EXPECT_LT(s.eye.max(), 0.5);
  EXPECT_LT(s.torso.max(), 0.5);
  EXPECT_LE(s.gloveSteps.max(), 0.5 + 1e-9);  // C1 inverts the rounding: within half a raw step
  EXPECT_LT(s.positions.max(), 0.2);
  EXPECT_LT(s.axes.max(), 0.5);
  // And typically far less.
  EXPECT_LT(s.arm.quantile(0.5), 0.05);
  EXPECT_LT(s.positions.quantile(0.5), 0.05);
}

TEST(RoundTrip, PositionAnglesRecordsOverASweepOfPostures) {
  checkAndPrint(runSweep(FlockFormat::PositionAngles, 3000, 11),
                "POSITION/ANGLES, 72\" full scale, 3000 postures:");
}

TEST(RoundTrip, PositionMatrixRecordsOverASweepOfPostures) {
  checkAndPrint(runSweep(FlockFormat::PositionMatrix, 3000, 12),
                "POSITION/MATRIX, 72\" full scale, 3000 postures:");
}

TEST(RoundTrip, ExactWithoutQuantisation) {
  // The forward model is the exact inverse: unquantised readings recover
  // the posture to rounding error.
  const Rig rig = defaultRig();
  const SubjectCalibration subject = unusualSubject(rig, 165.0, 5);
  const ForwardModel fm(rig, subject);
  BodyModel model(rig, subject, {FilterMode::Latest, FilterMode::Latest, FilterMode::Latest});
  Rng rng(5);
  for (int i = 0; i < 300; ++i) {
    const Posture p = randomPosture(rng, rig.standingCm);
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    const DeviceReadings r = fm.evaluate(p, t);
    for (const auto& [unit, bird] : r.birds) model.addBird(unit, bird);
    model.addEye(*r.eye);
    const BodyFrame& got = model.update(t);
    const BodyFrame want = expectedFrame(fm, p);
    for (std::size_t d = 0; d < kDofCount; ++d) {
      const Part part = partOf(static_cast<Dof>(d));
      if (part == Part::LeftHand || part == Part::RightHand) continue;  // gloves round to bytes
      if (d == index(Dof::LeftWristPitch) || d == index(Dof::LeftWristYaw) ||
          d == index(Dof::RightWristPitch) || d == index(Dof::RightWristYaw)) {
        continue;
      }
      EXPECT_NEAR(wrapDeg(got.angleDeg[d] - want.angleDeg[d]), 0.0, 1e-7)
          << dofName(static_cast<Dof>(d));
    }
    EXPECT_NEAR((got.position(Point::LeftElbow) - want.position(Point::LeftElbow)).norm(), 0.0,
                1e-9);
    EXPECT_NEAR((got.position(Point::EyeCenter) - want.position(Point::EyeCenter)).norm(), 0.0,
                1e-9);
  }
}

TEST(RoundTrip, TwentyTwoSensorGloves) {
  Rig rig = defaultRig();
  rig.gloves = {{Side::Left, 22}, {Side::Right, 22}};
  const SubjectCalibration subject = unusualSubject(rig, 175.0, 8);
  const ForwardModel fm(rig, subject);
  BodyModel model(rig, subject, {FilterMode::Latest, FilterMode::Latest, FilterMode::Latest});
  Rng rng(8);
  for (int i = 0; i < 200; ++i) {
    const Posture p = randomPosture(rng, rig.standingCm);
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    feed(model, fm, p, t, FlockFormat::PositionAngles);
    const BodyFrame& got = model.update(t);
    ASSERT_EQ(got.stale, 0u);
    for (Side side : {Side::Left, Side::Right}) {
      const GloveCalibration& cal = subject.glove(side);
      const auto sensors = gloveSensors(22);
      for (std::size_t k = 0; k < sensors.size(); ++k) {
        if (sensors[k].kind != GloveSensorKind::Joint) continue;
        const Dof d = onSide(sensors[k].dof, side);
        EXPECT_LE(std::abs(got.angle(d) - p.angle(d)),
                  0.5 * std::abs(cal.sensor[k].gainDegPerCount) + 1e-9);
      }
    }
  }
}

// --- Singularities (docs/body-model.md § Singularities) -----------------

struct SingleArm {
  Rig rig = defaultRig();
  SubjectCalibration subject = unusualSubject(rig, 175.0, 21);
  ForwardModel fm{rig, subject};
  BodyModel model{rig, subject, {FilterMode::Latest, FilterMode::Latest, FilterMode::Latest}};
  int tick = 0;
  const BodyFrame& show(const Posture& p) {
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * ++tick);
    feed(model, fm, p, t, FlockFormat::PositionAngles);
    return model.update(t);
  }
};

TEST(Singularities, AStraightArmKeepsTheShoulderTwistAndTheForearmExact) {
  SingleArm arm;
  Posture p;
  p.torsoPositionCm = arm.rig.standingCm;
  p.angle(Dof::RightShoulderElevation) = 60;
  p.angle(Dof::RightShoulderAbduction) = 40;
  p.angle(Dof::RightShoulderTwist) = 25;
  p.angle(Dof::RightElbowFlex) = 30;
  p.angle(Dof::RightElbowTwist) = 10;
  EXPECT_NEAR(arm.show(p).angle(Dof::RightShoulderTwist), 25, 0.3);
  // Straighten the arm and turn it: the shoulder's share cannot be seen.
  p.angle(Dof::RightElbowFlex) = 3;
  p.angle(Dof::RightShoulderTwist) = 45;
  p.angle(Dof::RightElbowTwist) = 20;
  const BodyFrame& f = arm.show(p);
  const BodyFrame want = expectedFrame(arm.fm, p);
  EXPECT_NEAR(f.angle(Dof::RightShoulderTwist), 25, 0.3);  // held
  EXPECT_NEAR(wrapDeg(f.angle(Dof::RightShoulderTwist) + f.angle(Dof::RightElbowTwist) - 65.0), 0.0,
              0.5);
  EXPECT_NEAR(f.angle(Dof::RightElbowFlex), 3, 0.5);
  const auto fa = index(Segment::RightForearm);
  EXPECT_GT(f.axes[fa].normal.dot(want.axes[fa].normal),
            std::cos(degToRad(0.5)));  // the forearm is where it is
  EXPECT_LT((f.position(Point::RightWrist) - want.position(Point::RightWrist)).norm(), 0.2);
  EXPECT_LT((f.position(Point::RightPalm) - want.position(Point::RightPalm)).norm(), 0.2);
  // Bending it again shows the true split at once.
  p.angle(Dof::RightElbowFlex) = 40;
  EXPECT_NEAR(arm.show(p).angle(Dof::RightShoulderTwist), 45, 0.3);
}

TEST(Singularities, AHangingArmHoldsItsAbductionAndItsTwistStaysContinuous) {
  SingleArm arm;
  Posture p;
  p.torsoPositionCm = arm.rig.standingCm;
  p.angle(Dof::LeftShoulderElevation) = 20;
  p.angle(Dof::LeftShoulderAbduction) = 70;
  p.angle(Dof::LeftShoulderTwist) = 15;
  p.angle(Dof::LeftElbowFlex) = 60;
  EXPECT_NEAR(arm.show(p).angle(Dof::LeftShoulderAbduction), 70, 0.5);
  // Swing the arm through hanging straight down (the thesis's twist jump).
  double previousTwist = 15;
  for (double e = 20; e >= -20; e -= 0.5) {
    p.angle(Dof::LeftShoulderElevation) = e;
    const BodyFrame& f = arm.show(p);
    EXPECT_NEAR(f.angle(Dof::LeftShoulderTwist), previousTwist, 0.5) << e;
    previousTwist = f.angle(Dof::LeftShoulderTwist);
    if (std::abs(e) < kAbductionUndefinedBelowDeg - 0.2) {
      // Undefined here: the last defined value is held (70 before, 250 after).
      const double a = f.angle(Dof::LeftShoulderAbduction);
      EXPECT_TRUE(std::abs(a - 70) < 0.5 || std::abs(a - 250) < 0.5) << e << " " << a;
    }
  }
  // Swung back: the canonical abduction is on the other side.
  EXPECT_NEAR(arm.show(p).angle(Dof::LeftShoulderAbduction), 250, 0.5);
  EXPECT_NEAR(arm.show(p).angle(Dof::LeftShoulderElevation), 20, 0.3);
}

TEST(Robustness, ArbitraryReadingsGiveFiniteValues) {
  // Birds anywhere at any angle (elbow on the shoulder, arm folded flat,
  // anything), random glove bytes, eye offsets far off the grid: the model
  // keeps producing finite numbers and never trips the sanitizers.
  const Rig rig = defaultRig();
  BodyModel model(rig, SubjectCalibration::nominal(rig));
  Rng rng(99);
  for (int i = 0; i < 3000; ++i) {
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    for (const BirdBinding& b : rig.birds) {
      BirdSample s;
      s.position = Vec3(uniform(rng, -72, 72), uniform(rng, -72, 72), uniform(rng, -72, 72));
      if (i % 7 == 0) s.position = Vec3::Zero();
      s.R_X_S = fromZyxDeg(uniform(rng, -180, 180), uniform(rng, -90, 90), uniform(rng, -180, 180));
      s.measuredAt = t;
      model.addBird(b.unit, s);
    }
    GloveSample g;
    for (auto& r : g.raw) r = static_cast<std::uint8_t>(rng.uniformInt(1, 255));
    g.measuredAt = t;
    model.addGlove(Side::Left, g);
    model.addEye(EyeSample{uniform(rng, 0, 400), uniform(rng, 0, 400), uniform(rng, 0, 400),
                           uniform(rng, 0, 400), rng.chance(0.9), t});
    const BodyFrame& f = model.update(t);
    for (double a : f.angleDeg) ASSERT_TRUE(std::isfinite(a)) << i;
    for (const Vec3& p : f.positionCm) ASSERT_TRUE(p.allFinite()) << i;
  }
  EXPECT_GT(model.counters().eyeOffScale, 0u);
}
TEST(OnSample, UpdatingOnlyWhatASampleFeedsGivesTheFullUpdatesValues) {
  // One device at a time, as samples arrive: updateFed re-solves only the
  // parts that sample feeds, and every value equals a full update's.
  const Rig rig = defaultRig();
  const SubjectCalibration subject = unusualSubject(rig, 172.0, 9);
  const ForwardModel fm(rig, subject);
  const BodyModelConfig latest{FilterMode::Latest, FilterMode::Latest, FilterMode::Latest};
  BodyModel onSample(rig, subject, latest);
  BodyModel full(rig, subject, latest);
  Rng rng(9);
  for (int i = 0; i < 200; ++i) {
    const Posture p = randomPosture(rng, rig.standingCm);
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    const DeviceReadings r = fm.evaluate(p, t);
    const int which = i % 4;  // the birds, a glove, the other glove, the eye
    if (which == 0) {
      for (const auto& [unit, bird] : r.birds) {
        onSample.addBird(unit, bird);
        full.addBird(unit, bird);
      }
    } else if (which < 3) {
      const Side side = which == 1 ? Side::Left : Side::Right;
      onSample.addGlove(side, *r.gloves[index(side)]);
      full.addGlove(side, *r.gloves[index(side)]);
    } else {
      onSample.addEye(*r.eye);
      full.addEye(*r.eye);
    }
    EXPECT_NE(onSample.fed(), 0u);
    const BodyFrame& got = onSample.updateFed(t);
    EXPECT_EQ(onSample.fed(), 0u);
    const BodyFrame& want = full.update(t);
    if (i < 4) continue;  // until every device has delivered once
    for (std::size_t d = 0; d < kDofCount; ++d)
      ASSERT_EQ(got.angleDeg[d], want.angleDeg[d]) << dofName(static_cast<Dof>(d)) << " at " << i;
    for (std::size_t k = 0; k < kPointCount; ++k)
      ASSERT_EQ(got.positionCm[k], want.positionCm[k]) << k << " at " << i;
    for (std::size_t k = 0; k < kSourceCount; ++k)
      ASSERT_EQ(got.newestSampleAt[k], want.newestSampleAt[k]) << k;
  }
}

// --- Update cycle: staleness, latency, filters -----------------------------

TEST(UpdateCycle, PartsGoStaleWhenTheirDevicesFallSilent) {
  SingleArm arm;
  Posture p;
  p.torsoPositionCm = arm.rig.standingCm;
  const BodyFrame& all = arm.show(p);
  EXPECT_EQ(all.stale, 0u);
  // Only the birds report in the next cycle: the hands (and the arms, whose
  // wrist angles come from the gloves) and the eye go stale.
  const Instant t = kTimeZero + std::chrono::seconds(1);
  for (const auto& [unit, bird] : arm.fm.evaluate(p, t).birds) arm.model.addBird(unit, bird);
  const BodyFrame& birdsOnly = arm.model.update(t);
  EXPECT_EQ(birdsOnly.stale, kMaskLA | kMaskLH | kMaskRA | kMaskRH | kMaskEYE);
  // Nothing at all: everything is stale, and the data's age shows it.
  const BodyFrame& none = arm.model.update(t + std::chrono::milliseconds(20));
  EXPECT_EQ(none.stale, kMaskAll);
  EXPECT_EQ(none.oldestSampleAt[index(Part::Torso)], t);
  EXPECT_EQ(none.sequence, 3u);
  // A bird the rig does not bind is counted, not used.
  arm.model.addBird(9, BirdSample{});
  EXPECT_EQ(arm.model.counters().unknownBirdUnits, 1u);
}

TEST(UpdateCycle, TheOldestSampleOfEachPartIsReported) {
  SingleArm arm;
  arm.model = BodyModel(arm.rig, arm.subject);  // averaging filters
  Posture p;
  p.torsoPositionCm = arm.rig.standingCm;
  const ForwardModel& fm = arm.fm;
  // Birds at 100 Hz, gloves at 85 Hz, eye at 60 Hz for one 30 ms update.
  const Instant t0 = kTimeZero + std::chrono::seconds(2);
  for (int k = 0; k < 3; ++k) {
    for (const auto& [unit, bird] : fm.evaluate(p, t0 + std::chrono::milliseconds(10 * k)).birds) {
      arm.model.addBird(unit, bird);
    }
  }
  for (int k = 0; k < 3; ++k) {
    const Instant t = t0 + std::chrono::microseconds(11765 * k);
    for (Side side : {Side::Left, Side::Right}) arm.model.addGlove(side, *fm.glove(side, p, t));
  }
  arm.model.addEye(*fm.eye(p, t0 + std::chrono::microseconds(5000)));
  arm.model.addEye(*fm.eye(p, t0 + std::chrono::microseconds(21667)));
  const BodyFrame& f = arm.model.update(t0 + std::chrono::milliseconds(30));
  EXPECT_EQ(f.stale, 0u);
  EXPECT_EQ(f.oldestSampleAt[index(Part::Torso)], t0);
  EXPECT_EQ(f.oldestSampleAt[index(Part::Eye)],
            t0);  // the eye part also needs the head and torso birds
  EXPECT_EQ(f.oldestSampleAt[index(Part::LeftHand)], t0);
}

TEST(UpdateCycle, MedianFilteringKeepsBirdSpikesOutOfTheAngles) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const ForwardModel fm(rig, subject);
  Posture p;
  p.torsoPositionCm = rig.standingCm;
  p.angle(Dof::RightShoulderElevation) = 80;
  p.angle(Dof::RightShoulderAbduction) = 45;
  p.angle(Dof::RightElbowFlex) = 60;
  const double wantFlex = 60;
  double worstAverage = 0, worstMedian = 0;
  BodyModel average(rig, subject, {FilterMode::Average, FilterMode::Average, FilterMode::Average});
  BodyModel median(rig, subject,
                   {FilterMode::Median3ThenAverage, FilterMode::Average, FilterMode::Average});
  for (int cycle = 0; cycle < 200; ++cycle) {
    for (int k = 0; k < 3; ++k) {
      const int n = 3 * cycle + k;
      const Instant t = kTimeZero + std::chrono::milliseconds(10 * n);
      for (auto [unit, bird] : fm.evaluate(p, t).birds) {
        // Every 17th sample of the right cuff bird spikes by 23 cm.
        if (unit == 3 && n % 17 == 5) bird.position += Vec3(20, -10, 5) / kCmPerInch;
        average.addBird(unit, bird);
        median.addBird(unit, bird);
      }
    }
    const Instant t = kTimeZero + std::chrono::milliseconds(30 * cycle + 25);
    worstAverage =
        std::max(worstAverage, std::abs(average.update(t).angle(Dof::RightElbowFlex) - wantFlex));
    worstMedian =
        std::max(worstMedian, std::abs(median.update(t).angle(Dof::RightElbowFlex) - wantFlex));
  }
  EXPECT_GT(worstAverage, 5.0);  // a spike in the average bends the elbow visibly
  EXPECT_LT(worstMedian, 1e-6);  // an isolated spike never gets past the median
}

}  // namespace
}  // namespace director::motion::testing
