// SPDX-License-Identifier: MIT
/// @file
/// @brief The forward model's device readings, and the scripted subject's noise.
#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"
#include "tests/core/motion/test_support.hpp"

namespace director::motion::testing {
namespace {

TEST(ForwardModel, BirdsReportInTheTransmitterFrameInInches) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const ForwardModel fm(rig, subject);
  Posture p;
  p.torsoPositionCm = rig.standingCm;
  const auto torso = fm.bird(1, p, kTimeZero);  // unit 1: the neck base
  ASSERT_TRUE(torso);
  // The subject stands 60 cm toward the screen from the cube, which is
  // the transmitter's −X (flock spec §5.5); the bird sits 8 cm behind the
  // spine and 3 cm below the base of the neck, so up is −Z.
  const BodyDimensions& d = subject.body;
  EXPECT_NEAR(torso->positionInch().x(), -(60.0 - 8.0) / 2.54, 1e-9);
  EXPECT_NEAR(torso->positionInch().y(), 0.0, 1e-9);
  EXPECT_NEAR(torso->positionInch().z(), -(d.neckBaseHeightCm - 3.0) / 2.54, 1e-9);
  EXPECT_EQ(torso->unit, LengthUnit::Inch);
  // With the identity mount and an upright torso, the sensor's axes are the
  // world's: x toward the screen is −X of the transmitter.
  EXPECT_NEAR((torso->R_X_S * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 0.0, 1e-12);
  const Vec3 angles = torso->flockAnglesDeg();
  EXPECT_NEAR(std::abs(angles[0]), 180.0, 1e-9);  // azimuth 180
  EXPECT_NEAR(angles[1], 0.0, 1e-9);
  EXPECT_NEAR(std::abs(angles[2]), 180.0, 1e-9);  // roll 180
  EXPECT_FALSE(fm.bird(7, p, kTimeZero));
}

TEST(ForwardModel, TheTransmitterCanBePlacedElsewhere) {
  Rig rig = defaultRig();
  rig.transmitter.positionCm = Vec3(100, 20, -30);
  rig.transmitter.rotationDeg = Vec3(90, 0, 0);  // turned a quarter left
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const ForwardModel fm(rig, subject);
  Posture p;
  p.torsoPositionCm = rig.standingCm;
  const BirdSample s = *fm.bird(1, p, kTimeZero);
  const Vec3 world = rig.transmitter.T_W_X() * s.positionCm();
  const Vec3 want =
      fm.pose(p).segment(Segment::Torso) * (neckBaseInTorso(subject.body) + Vec3(-8, 0, -3));
  EXPECT_NEAR((world - want).norm(), 0.0, 1e-9);
}

TEST(ForwardModel, GloveBytesInvertTheCalibrationAndClamp) {
  const Rig rig = defaultRig();
  SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const ForwardModel fm(rig, subject);
  Posture p;
  p.angle(Dof::RightForeMcp) = 45.0;
  const GloveSample g = *fm.glove(Side::Right, p, kTimeZero);
  EXPECT_EQ(g.count, 18);
  const SensorCalibration& c = subject.glove(Side::Right).sensor[4];  // fore.mcp
  EXPECT_EQ(g.raw[4], std::lround(45.0 / c.gainDegPerCount + c.offset));
  EXPECT_NEAR(angleFromRaw(g.raw[4], c), 45.0, std::abs(c.gainDegPerCount) / 2 + 1e-9);
  p.angle(Dof::RightForeMcp) = 10000;  // far beyond the sensor's range
  EXPECT_EQ(fm.glove(Side::Right, p, kTimeZero)->raw[4], c.gainDegPerCount > 0 ? 254 : 1);
  Rig oneGlove = rig;
  oneGlove.gloves = {{Side::Left, 18}};
  EXPECT_FALSE(ForwardModel(oneGlove, subject).glove(Side::Right, p, kTimeZero));
}

TEST(ForwardModel, TheEyeReportsPupilAndCornealReflection) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const ForwardModel fm(rig, subject);
  Posture p;
  p.angle(Dof::EyeAzimuth) = 20;
  p.angle(Dof::EyeElevation) = 15;  // row 0, column 2: point 2
  const EyeSample e = *fm.eye(p, kTimeZero);
  EXPECT_TRUE(e.tracking);
  EXPECT_DOUBLE_EQ(e.crH, 250.0);
  EXPECT_NEAR((e.pupilMinusCr() - subject.eye.rawPx[2]).norm(), 0.0, 1e-9);
  const EyeSample closed = *fm.eye(p, kTimeZero, false);
  EXPECT_FALSE(closed.tracking);
  EXPECT_EQ(closed.pupilH, 0.0);
}

TEST(ScriptedSubject, NoiseIsAPureFunctionOfSeedDeviceAndInstant) {
  const Rig rig = defaultRig();
  MotionScript script;
  ASSERT_TRUE(MotionScript::parse("noise: {seed: 5, bird: {position_sigma_cm: 0.5, "
                                  "angle_sigma_deg: 0.5}, glove: {sigma_raw: 2},"
                                  " eye: {sigma_px: 0.5}}\n",
                                  &script)
                  .isOk());
  const ScriptedSubject a = ScriptedSubject::nominal(rig, script);
  const ScriptedSubject b = ScriptedSubject::nominal(rig, script);
  const Instant t = kTimeZero + std::chrono::milliseconds(1234);
  // Asked in another order and more than once: the same readings.
  const BirdSample a2 = *a.bird(2, t);
  (void)b.bird(3, t);
  (void)b.bird(2, t + std::chrono::milliseconds(10));
  const BirdSample b2 = *b.bird(2, t);
  EXPECT_EQ(a2.position, b2.position);
  EXPECT_EQ(a2.R_X_S, b2.R_X_S);
  EXPECT_EQ(a.glove(Side::Left, t)->raw, b.glove(Side::Left, t)->raw);
  // Different birds and instants get different noise.
  ScriptedSubject clean = ScriptedSubject::nominal(rig, script);
  clean.setNoise(false);
  const Vec3 noise2 = a2.position - clean.bird(2, t)->position;
  const Vec3 noise3 = a.bird(3, t)->position - clean.bird(3, t)->position;
  const Instant later = t + std::chrono::milliseconds(10);
  const Vec3 noise2later = a.bird(2, later)->position - clean.bird(2, later)->position;
  EXPECT_NE(noise2, noise3);
  EXPECT_NE(noise2, noise2later);
  EXPECT_GT(noise2.norm(), 0.0);
  // Another seed, other noise.
  MotionScript other = script;
  other.noise.seed = 6;
  EXPECT_NE(ScriptedSubject::nominal(rig, other).bird(2, t)->position, a2.position);
}

TEST(ScriptedSubject, NoiseHasTheScriptedSizeAndSpikesTheScriptedRate) {
  const Rig rig = defaultRig();
  MotionScript script;
  ASSERT_TRUE(
      MotionScript::parse("noise: {seed: 3, bird: {position_sigma_cm: 0.3, spike_probability: 0.01,"
                          " spike_cm: 15}, eye: {blink_rate_hz: 0.5, blink_seconds: 0.2}}\n",
                          &script)
          .isOk());
  const ScriptedSubject noisy = ScriptedSubject::nominal(rig, script);
  ScriptedSubject clean = ScriptedSubject::nominal(rig, script);
  clean.setNoise(false);
  double sumSq = 0;
  int n = 0, spikes = 0, closed = 0;
  std::optional<Instant> someBlink;
  for (int k = 0; k < 20000; ++k) {
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * k);
    const Vec3 d = (noisy.bird(1, t)->positionCm() - clean.bird(1, t)->positionCm());
    if (d.norm() > 5) {
      ++spikes;
    } else {
      sumSq += d.squaredNorm();
      n += 3;
    }
    if (!noisy.eyeOpen(t)) {
      ++closed;
      if (!someBlink) someBlink = t;
    }
  }
  EXPECT_NEAR(std::sqrt(sumSq / n), 0.3, 0.01);
  EXPECT_NEAR(spikes, 200, 45);
  // 200 s at 0.5 blinks/s of 0.2 s: about 10 % of the time closed.
  EXPECT_NEAR(closed / 20000.0, 0.1 * std::exp(-0.1), 0.03);
  ASSERT_TRUE(someBlink);
  EXPECT_FALSE(noisy.eye(*someBlink)->tracking);  // a blink is a loss-of-track sample
}

TEST(ScriptedSubject, TheIdleDefaultRunsThroughTheBodyModel) {
  // The emulators' default: the idle performed by the nominal subject,
  // measured by a body model calibrated for that subject, stays near the
  // idle's posture (its noise is mild).
  const Rig rig = defaultRig();
  const ScriptedSubject subject = ScriptedSubject::nominal(rig, idleMotion());
  BodyModel model(rig, subject.model().subject());
  Errors arm{"idle arm angles"};
  for (int k = 0; k < 300; ++k) {
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * k);
    for (const BirdBinding& b : rig.birds) model.addBird(b.unit, *subject.bird(b.unit, t));
    for (Side side : {Side::Left, Side::Right}) model.addGlove(side, *subject.glove(side, t));
    model.addEye(*subject.eye(t));
    if (k % 3 != 2) continue;
    const BodyFrame& f = model.update(t);
    const Posture want = canonicalPosture(subject.postureAt(t));
    for (Dof d : {Dof::LeftShoulderElevation, Dof::LeftElbowFlex, Dof::RightShoulderElevation,
                  Dof::RightElbowFlex, Dof::NeckElevation}) {
      arm.add(f.angle(d) - want.angle(d));
    }
  }
  arm.print("deg");
  EXPECT_LT(arm.quantile(0.95), 1.0);
}

}  // namespace
}  // namespace director::motion::testing
