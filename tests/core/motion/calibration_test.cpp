// SPDX-License-Identifier: MIT
/// @file
/// @brief The calibration procedures end to end: the scripted subject performs the poses (the
///        built-in calibrate-* motions), the devices report them through their quantisation at
///        their own rates, the calibrators measure them, and the result is compared with the
///        subject's truth.
#include <gtest/gtest.h>

#include "core/body/calibration_procedures.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"
#include "tests/core/motion/test_support.hpp"

namespace director::motion::testing {
namespace {

MotionScript builtin(const std::string& name, const std::string& extra = "") {
  MotionScript m;
  const Status s = MotionScript::parse(*builtinScriptText(name) + extra, &m);
  EXPECT_TRUE(s.isOk()) << s.toString();
  return m;
}

// Calls f(t) at `hz` from 0 for `seconds`.
template <typename F>
void every(double hz, double seconds, F f) {
  for (std::int64_t n = 0;; ++n) {
    const Instant t = nthTick(kTimeZero, n, 1'000'000'000, static_cast<std::int64_t>(hz));
    if (toSeconds(t) >= seconds) break;
    f(t);
  }
}

// A subject whose birds are mounted at other angles than the rig says (but
// at the rig's offsets, which the body calibration takes as known).
SubjectCalibration rotatedMounts(const Rig& rig, double stature, std::uint64_t seed) {
  const SubjectCalibration unusual = unusualSubject(rig, stature, seed);
  SubjectCalibration s = SubjectCalibration::nominal(rig, stature);
  for (std::size_t i = 0; i < kSiteCount; ++i) s.mounts[i].R_Seg_S = unusual.mounts[i].R_Seg_S;
  s.gloves = unusual.gloves;
  s.eye = unusual.eye;
  return s;
}

double rotationErrorDeg(const Mat3& a, const Mat3& b) {
  return radToDeg(Eigen::AngleAxisd(a.transpose() * b).angle());
}

// --- Gloves ------------------------------------------------------------

void checkGloveCalibration(int sensors, const std::string& noise, double offsetTolerance,
                           double gainTolerance) {
  Rig rig = defaultRig();
  rig.gloves = {{Side::Left, sensors}, {Side::Right, sensors}};
  const SubjectCalibration truth = unusualSubject(rig, 175.0, 31);
  const MotionScript script = builtin("calibrate-gloves", noise);
  const ScriptedSubject subject(rig, truth, script);
  GloveCalibrator left(Side::Left, sensors, kTimeZero), right(Side::Right, sensors, kTimeZero);
  every(85.0, *script.duration(), [&](Instant t) {
    left.add(*subject.glove(Side::Left, t));
    right.add(*subject.glove(Side::Right, t));
  });
  for (auto* c : {&left, &right}) {
    for (std::size_t k = 0; k < 10; ++k) EXPECT_GT(c->samplesIn(k), 60u) << k;
  }
  for (Side side : {Side::Left, Side::Right}) {
    GloveCalibration got;
    const Status s = (side == Side::Left ? left : right).finish(nominalGlove(side, sensors), &got);
    ASSERT_TRUE(s.isOk()) << s.toString();
    const auto table = gloveSensors(sensors);
    double worstOffset = 0, worstGain = 0;
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].kind == GloveSensorKind::Unmodelled) continue;
      const SensorCalibration& want = truth.glove(side).sensor[i];
      worstOffset = std::max(worstOffset, std::abs(got.sensor[i].offset - want.offset));
      worstGain =
          std::max(worstGain, std::abs(got.sensor[i].gainDegPerCount / want.gainDegPerCount - 1.0));
    }
    std::printf("  %d-sensor %s glove: worst offset error %.3f counts, worst gain error %.3f %%\n",
                sensors, side == Side::Left ? "left" : "right", worstOffset, 100 * worstGain);
    EXPECT_LT(worstOffset, offsetTolerance);
    EXPECT_LT(worstGain, gainTolerance);
  }
}

TEST(GloveCalibration, RecoversEachSensorsOffsetAndGain) {
  checkGloveCalibration(18, "", 0.6, 0.01);
}

TEST(GloveCalibration, NoiseDithersTheBytesAndHelps) {
  checkGloveCalibration(18, "noise: {seed: 4, glove: {sigma_raw: 0.6}}\n", 0.35, 0.006);
}

TEST(GloveCalibration, TwentyTwoSensorsIncludingTheDips) {
  checkGloveCalibration(22, "", 0.6, 0.01);
}

TEST(GloveCalibration, AGloveThatDoesNotMoveIsRefused) {
  const Rig rig = defaultRig();
  const ScriptedSubject subject =
      ScriptedSubject::nominal(rig, builtin("idle"));  // never makes the poses
  GloveCalibrator left(Side::Left, 18, kTimeZero);
  every(85.0, 20.0, [&](Instant t) { left.add(*subject.glove(Side::Left, t)); });
  GloveCalibration got;
  const Status s = left.finish(nominalGlove(Side::Left, 18), &got);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("moved only"), std::string::npos) << s.reason();
  GloveCalibrator silent(Side::Left, 18, kTimeZero);
  EXPECT_NE(silent.finish(nominalGlove(Side::Left, 18), &got)
                .reason()
                .find("no samples during pose 'flat'"),
            std::string::npos);
}

// --- Body --------------------------------------------------------------

struct BodyRun {
  Rig rig = defaultRig();
  SubjectCalibration truth;
  SubjectCalibration got;
  Status status;
  double span = 0;
};

BodyRun runBodyCalibration(double stature, const std::string& extra, bool quantise) {
  BodyRun run;
  run.truth = rotatedMounts(run.rig, stature, 41);
  const MotionScript script = builtin("calibrate-body", extra);
  const ScriptedSubject subject(run.rig, run.truth, script);
  BodyCalibrator calibrator(run.rig, kTimeZero);
  every(100.0, *script.duration(), [&](Instant t) {
    for (const BirdBinding& b : run.rig.birds) {
      BirdSample s = *subject.bird(b.unit, t);
      if (quantise)
        s = throughFlock(s, FlockFormat::PositionAngles, run.rig.transmitter.fullScaleInch);
      calibrator.addBird(b.unit, s);
    }
  });
  // The base: what the rig says, for an average subject.
  run.status = calibrator.finish(SubjectCalibration::nominal(run.rig, 175.0), &run.got);
  run.span = calibrator.measuredSpanCm();
  return run;
}

TEST(BodyCalibration, RecoversStatureSegmentLengthsAndBirdAlignment) {
  const BodyRun run = runBodyCalibration(168.0, "", true);
  ASSERT_TRUE(run.status.isOk()) << run.status.toString();
  std::printf("  span %.3f cm (true %.3f), stature %.3f cm (true 168)\n", run.span,
              run.truth.body.wristSpanCm(), run.got.body.statureCm);
  EXPECT_NEAR(run.got.body.statureCm, 168.0, 0.1);
  EXPECT_NEAR(run.got.body.upperArmCm, run.truth.body.upperArmCm, 0.02);
  EXPECT_NEAR(run.got.body.forearmCm, run.truth.body.forearmCm, 0.02);
  EXPECT_NEAR(run.got.body.shoulderHalfWidthCm, run.truth.body.shoulderHalfWidthCm, 0.02);
  EXPECT_NEAR(run.got.body.headCm, run.truth.body.headCm, 0.02);
  for (std::size_t i = 0; i < kSiteCount; ++i) {
    EXPECT_LT(rotationErrorDeg(run.got.mounts[i].R_Seg_S, run.truth.mounts[i].R_Seg_S), 0.05)
        << siteName(static_cast<Site>(i));
  }
}

TEST(BodyCalibration, TheCalibratedModelMeasuresTheSubject) {
  BodyRun run = runBodyCalibration(
      190.0, "noise: {seed: 9, bird: {position_sigma_cm: 0.05, angle_sigma_deg: 0.05}}\n", true);
  ASSERT_TRUE(run.status.isOk()) << run.status.toString();
  run.got.gloves = run.truth.gloves;
  run.got.eye = run.truth.eye;
  // Saved and loaded as a subject's file would be.
  SubjectCalibration loaded;
  ASSERT_TRUE(parseCalibration(formatCalibration(run.got), SubjectCalibration{}, &loaded).isOk());
  const ForwardModel fm(run.rig, run.truth);
  BodyModel model(run.rig, loaded, {FilterMode::Latest, FilterMode::Latest, FilterMode::Latest});
  Rng rng(77);
  Errors arm{"arm angles after calibration"};
  for (int i = 0; i < 500; ++i) {
    const Posture p = randomPosture(rng, run.rig.standingCm);
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * i);
    feed(model, fm, p, t, FlockFormat::PositionAngles);
    const BodyFrame& got = model.update(t);
    const BodyFrame want = expectedFrame(fm, p);
    for (Dof d : {Dof::LeftShoulderElevation, Dof::LeftShoulderAbduction, Dof::LeftShoulderTwist,
                  Dof::LeftElbowFlex, Dof::LeftElbowTwist, Dof::RightShoulderElevation,
                  Dof::RightShoulderAbduction, Dof::RightShoulderTwist, Dof::RightElbowFlex,
                  Dof::RightElbowTwist, Dof::NeckElevation, Dof::NeckAbduction, Dof::NeckTwist}) {
      arm.add(wrapDeg(got.angle(d) - want.angle(d)));
    }
  }
  arm.print("deg");
  EXPECT_LT(arm.max(), 0.5);
}

TEST(BodyCalibration, ANoShowTPoseIsRefused) {
  const Rig rig = defaultRig();
  const ScriptedSubject subject = ScriptedSubject::nominal(rig, builtin("idle"));  // arms stay down
  BodyCalibrator calibrator(rig, kTimeZero);
  every(100.0, 6.0, [&](Instant t) {
    for (const BirdBinding& b : rig.birds) calibrator.addBird(b.unit, *subject.bird(b.unit, t));
  });
  SubjectCalibration got;
  const Status s = calibrator.finish(SubjectCalibration::nominal(rig), &got);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("T-pose"), std::string::npos) << s.reason();
  BodyCalibrator silent(rig, kTimeZero);
  EXPECT_NE(
      silent.finish(SubjectCalibration::nominal(rig), &got).reason().find("no samples from bird 1"),
      std::string::npos);
}

// --- Eye ---------------------------------------------------------------

TEST(EyeCalibration, RecoversTheNinePointTable) {
  const Rig rig = defaultRig();
  const SubjectCalibration truth = unusualSubject(rig, 175.0, 51);
  const MotionScript script =
      builtin("calibrate-eye", "noise: {seed: 2, eye: {sigma_px: 0.2, blink_rate_hz: 0.3}}\n");
  const ScriptedSubject subject(rig, truth, script);
  EyeCalibrator calibrator(kTimeZero);
  every(60.0, *script.duration(),
        [&](Instant t) { calibrator.add(throughIscan(*subject.eye(t))); });
  EyeCalibration got;
  const Status s = calibrator.finish(&got);
  ASSERT_TRUE(s.isOk()) << s.toString();
  double worst = 0;
  for (std::size_t j = 0; j < 9; ++j)
    worst = std::max(worst, (got.rawPx[j] - truth.eye.rawPx[j]).norm());
  std::printf("  worst table error %.3f px\n", worst);
  EXPECT_LT(worst, 0.25);
  // And the eye angles it then gives.
  EyeMap map;
  ASSERT_TRUE(EyeMap::build(got, &map).isOk());
  const ForwardModel fm(rig, truth);
  Posture p;
  p.angle(Dof::EyeAzimuth) = 12.5;
  p.angle(Dof::EyeElevation) = -7.0;
  const EyeAngles a = map.lookup(fm.eyeOffset(p));
  EXPECT_NEAR(a.azimuthDeg, 12.5, 0.3);
  EXPECT_NEAR(a.elevationDeg, -7.0, 0.3);
}

TEST(EyeCalibration, BlinkingThroughAFixationIsRefused) {
  const Rig rig = defaultRig();
  const MotionScript script =
      builtin("calibrate-eye", "blinks: [[3.0, 1.0]]\n");  // all of point 2's hold (3.1 to 3.9 s)
  const ScriptedSubject subject = ScriptedSubject::nominal(rig, script);
  EyeCalibrator calibrator(kTimeZero);
  every(60.0, *script.duration(), [&](Instant t) { calibrator.add(*subject.eye(t)); });
  EyeCalibration got;
  const Status s = calibrator.finish(&got);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("point 2 has"), std::string::npos) << s.reason();
}

TEST(CalibrationPlans, StepsAndWindows) {
  const CalibrationPlan plan = bodyCalibrationPlan();
  ASSERT_EQ(plan.steps.size(), 2u);
  EXPECT_EQ(plan.total(), std::chrono::seconds(5));
  EXPECT_FALSE(plan.holdingAt(std::chrono::milliseconds(999)).has_value());  // settling
  EXPECT_EQ(plan.holdingAt(std::chrono::milliseconds(1000)), 0u);
  EXPECT_EQ(plan.holdingAt(std::chrono::milliseconds(4500)), 1u);
  EXPECT_FALSE(plan.holdingAt(std::chrono::seconds(5)).has_value());
  EXPECT_EQ(plan.stepAngles(1)[index(Dof::RightShoulderAbduction)], 90.0);
  EXPECT_EQ(gloveCalibrationPlan().steps.size(), 10u);
  // Every glove sensor's joint takes at least three values over the ten poses.
  const CalibrationPlan gloves = gloveCalibrationPlan();
  for (const GloveSensor& s : gloveSensors(22)) {
    if (s.kind == GloveSensorKind::Unmodelled) continue;
    std::vector<double> seen;
    for (std::size_t k = 0; k < 10; ++k)
      seen.push_back(sensorAngleDeg(s, Side::Left, gloves.stepAngles(k)));
    std::sort(seen.begin(), seen.end());
    EXPECT_GE(std::unique(seen.begin(), seen.end()) - seen.begin(), 3) << s.name;
  }
}

}  // namespace
}  // namespace director::motion::testing
