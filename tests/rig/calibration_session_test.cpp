// SPDX-License-Identifier: MIT
/// @file
/// @brief The calibration session's step logic in virtual time: each step prompted, settled and
///        held; a hold that moved too much is asked for again (the attempt counted), a step
///        never held still ends the procedure with the step named, and the whole glove procedure
///        performed by the emulated subject through the rig recovers the subject's sensors.
#include "rig/calibration_session.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/gestures.hpp"
#include "core/scheduler.hpp"
#include "rig/sim_rig.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using Phase = CalibrationSession::Progress::Phase;

// A glove sample every 1/85 s on "glove-right"; jittery while `shaking`.
struct FakeGlove {
  FakeGlove(VirtualScheduler& s, CalibrationSession& c) : sched(s), session(c), timer(s) {}
  void start() {
    timer.startHz(sched.now(), 85.0, [this](std::int64_t tick, Instant at) {
      body::GloveSample g;
      g.count = 18;
      g.measuredAt = at;
      for (std::size_t i = 0; i < g.count; ++i)
        g.raw[i] = static_cast<std::uint8_t>(120 + (shaking ? (tick % 2 == 0 ? 12 : -12) : 0));
      session.add(BodyInput{"glove-right", 0, g});
    });
  }
  VirtualScheduler& sched;
  CalibrationSession& session;
  PeriodicTimer timer;
  bool shaking = false;
};

TEST(CalibrationSession, AHoldThatMovedIsAskedForAgain) {
  VirtualScheduler sched;
  const RigFile rig = thesisRig();
  CalibrationSession session(sched, Procedure::Gloves, rig,
                             body::SubjectCalibration::nominal(rig.body), false);
  std::vector<Phase> phases;
  session.onProgress([&](const CalibrationSession::Progress& p) {
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
  });
  FakeGlove glove(sched, session);
  glove.shaking = true;
  glove.start();
  session.start();
  const body::CalibrationStep& first = session.plan().steps[0];
  sched.runFor(first.settle + first.hold + 10ms);  // the first hold ends, shaken
  EXPECT_EQ(session.attempts()[0], 2);
  ASSERT_GE(phases.size(), 4u);
  EXPECT_EQ(phases[0], Phase::Settling);
  EXPECT_EQ(phases[1], Phase::Holding);
  EXPECT_EQ(phases[2], Phase::NotStill);
  EXPECT_EQ(phases[3], Phase::Settling);
  glove.shaking = false;
  sched.runFor(first.settle + first.hold);  // held still this time
  EXPECT_EQ(session.attempts()[0], 2);
  EXPECT_EQ(session.attempts()[1], 1);  // the next pose is under way
  EXPECT_FALSE(session.finished());
}

TEST(CalibrationSession, AStepNeverHeldStillEndsTheProcedureNamingIt) {
  VirtualScheduler sched;
  const RigFile rig = thesisRig();
  CalibrationSession session(sched, Procedure::Gloves, rig,
                             body::SubjectCalibration::nominal(rig.body), false);
  FakeGlove glove(sched, session);
  glove.shaking = true;
  glove.start();
  session.start();
  sched.runFor(30s);
  ASSERT_TRUE(session.finished());
  EXPECT_FALSE(session.status());
  EXPECT_EQ(session.attempts()[0], CalibrationSession::kMaxAttempts);
  EXPECT_NE(session.status().reason().find("step 1 ("), std::string::npos)
      << session.status().reason();
  EXPECT_NE(session.status().reason().find("not held still"), std::string::npos);
}

TEST(CalibrationSession, TheEmulatedSubjectsGlovesAreRecoveredThroughTheRig) {
  VirtualScheduler sched;
  const RigFile rig = thesisRig();
  // The person: every glove sensor with its own gain and offset.
  body::SubjectCalibration truth = body::SubjectCalibration::nominal(rig.body);
  for (body::GloveCalibration& g : truth.gloves) {
    for (std::size_t i = 0; i < g.sensor.size(); ++i) {
      g.sensor[i].offset += static_cast<double>(i % 5) * 3.0 - 6.0;
      g.sensor[i].gainDegPerCount *= 1.0 + 0.02 * static_cast<double>(i % 4);
    }
  }
  const body::CalibrationPlan plan = planOf(Procedure::Gloves);
  motion::MotionScript performance;
  ASSERT_TRUE(motion::MotionScript::parse(motion::calibrationScriptText(plan), &performance));
  motion::ScriptedSubject subject(rig.body, truth, performance);
  subject.setNoise(false);
  const body::SubjectCalibration base = body::SubjectCalibration::nominal(rig.body);
  SimRig sim(sched, rig, subject, base, 3);
  ASSERT_TRUE(sim.start());
  ASSERT_TRUE(sim.runUntilStreaming(10s));
  CalibrationSession session(sched, Procedure::Gloves, rig, base, false);
  sim.layer().onBodyInput([&](const BodyInput& in) { session.add(in); });
  subject.setStart(sched.now());
  session.start();
  ASSERT_TRUE(sim.runUntil([&] { return session.finished(); }, plan.total() + 5s));
  ASSERT_TRUE(session.status()) << session.status().reason();
  for (int a : session.attempts()) EXPECT_EQ(a, 1);
  double worstOffset = 0;
  const auto table = body::gloveSensors(rig.body.gloves.front().sensors);
  for (const body::GloveBinding& g : rig.body.gloves) {
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].kind == body::GloveSensorKind::Unmodelled) continue;
      worstOffset = std::max(worstOffset, std::abs(session.result().glove(g.side).sensor[i].offset -
                                                   truth.glove(g.side).sensor[i].offset));
    }
  }
  EXPECT_LT(worstOffset, 0.5);  // counts: as the library's own end-to-end test
}

}  // namespace
}  // namespace director::rig
