// SPDX-License-Identifier: MIT
/// @file
/// @brief The three calibration procedures of thesis 3.2.2 e end to end from emulated poses: the
///        scripted subject performs each plan (the built-in calibrate-* motions), the emulators
///        send it over SimWires at the thesis rates, the real drivers decode it, the device layer
///        adapts it to the body model's inputs, and the calibrators measure those; the result is
///        compared with the subject's truth. (tests/core/motion/calibration_test.cpp does the same
///        without emulators, wires and drivers.)
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "core/body/calibration_procedures.hpp"
#include "core/motion/gestures.hpp"
#include "core/scheduler.hpp"
#include "rig/sim_rig.hpp"
#include "tests/core/motion/test_support.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using body::Side;

/// The procedure begins here: the drivers' initialisation (the Flock's
/// software reset path takes about 2.2 s) is over well before.
constexpr Instant kProcedureStart = kTimeZero + 6s;

motion::MotionScript builtin(const std::string& name) {
  motion::MotionScript m;
  const Status s = motion::MotionScript::parse(*motion::builtinScriptText(name), &m);
  EXPECT_TRUE(s.isOk()) << s.toString();
  return m;
}

/// A subject whose birds sit at other angles than the rig says (at the
/// rig's offsets, which the body calibration takes as known), whose glove
/// sensors each have their own offset and gain, and whose eye its own table.
body::SubjectCalibration unusualTruth(const body::Rig& rig, double statureCm) {
  const body::SubjectCalibration unusual = motion::testing::unusualSubject(rig, statureCm, 41);
  body::SubjectCalibration s = body::SubjectCalibration::nominal(rig, statureCm);
  for (std::size_t i = 0; i < body::kSiteCount; ++i)
    s.mounts[i].R_Seg_S = unusual.mounts[i].R_Seg_S;
  s.gloves = unusual.gloves;
  s.eye = unusual.eye;
  return s;
}

/// One procedure on the emulated thesis rig: the layer's inputs go to
/// `consume` from the start of the procedure to its end.
struct ProcedureRun {
  ProcedureRun(const std::string& motion, double statureCm)
      : rigFile(thesisRig()),
        truth(unusualTruth(rigFile.body, statureCm)),
        script(builtin(motion)),
        subject(rigFile.body, truth, script, kProcedureStart),
        // The layer's model starts uncalibrated: an average subject.
        sim(sched, rigFile, subject, body::SubjectCalibration::nominal(rigFile.body), 5) {}

  template <typename Consume>
  void run(Consume consume) {
    sim.layer().onBodyInput([&](const BodyInput& in) {
      if (sched.now() >= kProcedureStart) consume(in);
    });
    ASSERT_TRUE(sim.start().isOk());
    ASSERT_TRUE(sim.runUntilStreaming(5s));
    ASSERT_LT(sched.now(), kProcedureStart) << "the drivers took too long to start";
    sched.runUntil(kProcedureStart + fromSeconds(*script.duration()));
    for (const DeviceStatus& d : sim.layer().status()) {
      EXPECT_EQ(d.counters.reinitialisations, 0u) << d.name;
      EXPECT_EQ(d.counters.recordsLost, 0u) << d.name;
    }
  }

  VirtualScheduler sched;
  RigFile rigFile;
  body::SubjectCalibration truth;
  motion::MotionScript script;
  motion::ScriptedSubject subject;
  SimRig sim;
};

TEST(CalibrationThroughTheRig, GlovesRecoverEachSensorsOffsetAndGain) {
  ProcedureRun p("calibrate-gloves", 175.0);
  const int sensors = p.rigFile.body.gloves.front().sensors;
  body::GloveCalibrator left(Side::Left, sensors, kProcedureStart);
  body::GloveCalibrator right(Side::Right, sensors, kProcedureStart);
  p.run([&](const BodyInput& in) {
    if (const auto* g = std::get_if<body::GloveSample>(&in.sample)) {
      (in.device == "glove-left" ? left : right).add(*g);
    }
  });
  for (Side side : {Side::Left, Side::Right}) {
    const body::GloveCalibrator& c = side == Side::Left ? left : right;
    for (std::size_t k = 0; k < 10; ++k) EXPECT_GT(c.samplesIn(k), 60u) << "pose " << k;
    body::GloveCalibration got;
    const Status s = c.finish(body::nominalGlove(side, sensors), &got);
    ASSERT_TRUE(s.isOk()) << s.toString();
    const auto table = body::gloveSensors(sensors);
    double worstOffset = 0, worstGain = 0;
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].kind == body::GloveSensorKind::Unmodelled) continue;
      const body::SensorCalibration& want = p.truth.glove(side).sensor[i];
      worstOffset = std::max(worstOffset, std::abs(got.sensor[i].offset - want.offset));
      worstGain =
          std::max(worstGain, std::abs(got.sensor[i].gainDegPerCount / want.gainDegPerCount - 1.0));
    }
    std::printf("  %s glove through the rig: worst offset error %.3f counts, gain error %.3f %%\n",
                side == Side::Left ? "left" : "right", worstOffset, 100 * worstGain);
    // As without the rig (tests/core/motion): the bytes are exact, so the
    // fit is limited by their one-count steps.
    EXPECT_LT(worstOffset, 0.5);
    EXPECT_LT(worstGain, 0.01);
  }
}

TEST(CalibrationThroughTheRig, BodyRecoversStatureLengthsAndBirdAlignment) {
  ProcedureRun p("calibrate-body", 168.0);
  body::BodyCalibrator calibrator(p.rigFile.body, kProcedureStart);
  p.run([&](const BodyInput& in) {
    if (const auto* b = std::get_if<body::BirdSample>(&in.sample)) calibrator.addBird(in.unit, *b);
  });
  body::SubjectCalibration got;
  const Status s =
      calibrator.finish(body::SubjectCalibration::nominal(p.rigFile.body, 175.0), &got);
  ASSERT_TRUE(s.isOk()) << s.toString();
  std::printf("  through the rig: span %.3f cm (true %.3f), stature %.3f cm (true 168)\n",
              calibrator.measuredSpanCm(), p.truth.body.wristSpanCm(), got.body.statureCm);
  EXPECT_NEAR(got.body.statureCm, 168.0, 0.1);
  EXPECT_NEAR(got.body.upperArmCm, p.truth.body.upperArmCm, 0.05);
  EXPECT_NEAR(got.body.forearmCm, p.truth.body.forearmCm, 0.05);
  for (std::size_t i = 0; i < body::kSiteCount; ++i) {
    const double errDeg = body::radToDeg(
        Eigen::AngleAxisd(got.mounts[i].R_Seg_S.transpose() * p.truth.mounts[i].R_Seg_S).angle());
    EXPECT_LT(errDeg, 0.1) << body::siteName(static_cast<body::Site>(i));
  }
}

TEST(CalibrationThroughTheRig, EyeRecoversTheNinePointTable) {
  ProcedureRun p("calibrate-eye", 175.0);
  body::EyeCalibrator calibrator(kProcedureStart);
  p.run([&](const BodyInput& in) {
    if (const auto* e = std::get_if<body::EyeSample>(&in.sample)) calibrator.add(*e);
  });
  body::EyeCalibration got;
  const Status s = calibrator.finish(&got);
  ASSERT_TRUE(s.isOk()) << s.toString();
  double worst = 0;
  for (std::size_t j = 0; j < 9; ++j)
    worst = std::max(worst, (got.rawPx[j] - p.truth.eye.rawPx[j]).norm());
  std::printf("  through the rig: worst eye table error %.3f px\n", worst);
  EXPECT_LT(worst, 0.1);  // ISCAN words are 0.1 px (eyetracker spec §2.3)
}

}  // namespace
}  // namespace director::rig
