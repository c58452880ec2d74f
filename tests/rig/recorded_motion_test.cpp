// SPDX-License-Identifier: MIT
/// @file
/// @brief Recordings as motion, end to end in virtual time: a rig's body model is recorded the way
///        `director record` records it, the recording is read back as a motion script and
///        performed by the emulated subject through the forward model, emulators, wires and
///        drivers, and the replayed body model reproduces the recorded joint angles
///        (docs/motion-scripts.md § Recordings as motion).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "core/director/recording.hpp"
#include "core/motion/script.hpp"
#include "core/scheduler.hpp"
#include "rig/sim_rig.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using body::Dof;
using body::Part;

// Both arms, a hand, the head, the eye and the torso move; an abduction
// crosses 270° → −90° (the model's cut), which the replay must take the short way.
const char* kPerformance = R"(name: performance
rest:
  left.shoulder.elevation: 45
  left.elbow.flex: 50
  right.shoulder.elevation: 60
  right.shoulder.abduction: 265
  right.elbow.flex: 40
  left.fore.mcp: 30
periodic:
  - {channel: left.shoulder.elevation, frequency_hz: 0.4, amplitude: 20}
  - {channel: left.elbow.flex, frequency_hz: 0.5, amplitude: 25}
  - {channel: right.shoulder.abduction, frequency_hz: 0.3, amplitude: 15}
  - {channel: left.fore.mcp, frequency_hz: 0.6, amplitude: 20}
  - {channel: neck.twist, frequency_hz: 0.3, amplitude: 15}
  - {channel: eye.azimuth, frequency_hz: 0.5, amplitude: 8}
  - {channel: torso.yaw, frequency_hz: 0.2, amplitude: 5}
check_ranges: false
)";

motion::MotionScript parsedScript(std::string_view text) {
  motion::MotionScript m;
  const Status s = motion::MotionScript::parse(text, &m);
  EXPECT_TRUE(s.isOk()) << s.toString();
  return m;
}

// Runs `subject` on the thesis rig for `seconds` after it streams and
// returns what a BMS client saw, as a body-data file.
std::string record(const motion::MotionScript& performance, double seconds,
                   std::vector<body::BodyFrame>* frames = nullptr) {
  VirtualScheduler sched;
  const RigFile rigFile = thesisRig();
  motion::ScriptedSubject subject = motion::ScriptedSubject::nominal(rigFile.body, performance);
  subject.setNoise(false);
  SimRig sim(sched, rigFile, subject, subject.model().subject(), 7);
  EXPECT_TRUE(sim.start().isOk());
  EXPECT_TRUE(sim.runUntilStreaming(20s));
  framing::TextHeader header;
  header["rig"] = rigFile.name;
  bytes::Bytes file = bms::encodeRecordingStart(header);
  bms::ClientSession::Handlers handlers;
  handlers.calibration = [&](const bms::Calibration& c) {
    bms::appendEntry(file, sched.now(), bms::encode(c));
  };
  handlers.sample = [&](const bms::BodySample& s) {
    bms::appendEntry(file, s.receivedAt, bms::encode(s.record));
    if (frames) frames->push_back(bms::frameOf(s.record));
  };
  Status status;
  auto connection = sim.connect({body::kMaskAll, bms::toMilliHz(100.0), bms::Mode::Stream}, handlers, status);
  EXPECT_TRUE(status.isOk()) << status.toString();
  sim.runUntil(sched.now() + fromSeconds(seconds));
  connection->close();
  return {file.begin(), file.end()};
}

TEST(RecordedMotion, AScriptOfARecordingPassesThroughEveryRecordedValue) {
  std::vector<body::BodyFrame> frames;
  const std::string file = record(parsedScript(kPerformance), 2.0, &frames);
  ASSERT_GT(frames.size(), 150u);
  const motion::MotionScript m = parsedScript(file);
  EXPECT_TRUE(m.torsoAbsolute);
  ASSERT_TRUE(m.duration());
  EXPECT_NEAR(*m.duration(), toSeconds(frames.back().updatedAt - frames.front().updatedAt), 1e-9);
  double worst = 0;
  for (const body::BodyFrame& f : frames) {
    const body::Posture p = m.at(toSeconds(f.updatedAt - frames.front().updatedAt));
    for (std::size_t d = 0; d < body::kDofCount; ++d)
      worst = std::max(worst, std::abs(std::remainder(p.angleDeg[d] - f.angleDeg[d], 360.0)));
    EXPECT_LT((p.torsoPositionCm - f.position(body::Point::TorsoCenter)).norm(), 1e-9);
  }
  EXPECT_LT(worst, 1e-9);
  // The abduction that crossed the model's cut is unwrapped: no step of a
  // quarter turn or more between updates.
  const double dt = 0.01;
  for (double t = dt; t < *m.duration(); t += dt) {
    const double step = m.at(t).angle(Dof::RightShoulderAbduction) -
                        m.at(t - dt).angle(Dof::RightShoulderAbduction);
    ASSERT_LT(std::abs(step), 5.0) << "at " << t;
  }
  // The director's motion reader takes the same file: its frames, from 0.
  Status status;
  const control::Recording r = control::parseRecording(file, status);
  ASSERT_TRUE(status.isOk()) << status.toString();
  ASSERT_EQ(r.frames.size(), frames.size());
  EXPECT_EQ(r.frames.front().updatedAt, kTimeZero);
  EXPECT_EQ(r.frames.back().angleDeg, frames.back().angleDeg);
}

TEST(RecordedMotion, ReplayThroughTheEmulatorsReproducesTheRecordedAngles) {
  const std::string file = record(parsedScript(kPerformance), 6.0);
  const motion::MotionScript recorded = parsedScript(file);

  VirtualScheduler sched;
  const RigFile rigFile = thesisRig();
  motion::ScriptedSubject subject = motion::ScriptedSubject::nominal(rigFile.body, recorded);
  SimRig sim(sched, rigFile, subject, subject.model().subject(), 11);
  ASSERT_TRUE(sim.start().isOk());
  ASSERT_TRUE(sim.runUntilStreaming(20s));
  sched.runFor(200ms);
  double arm = 0, hand = 0, head = 0, eye = 0, torso = 0, position = 0;
  int compared = 0;
  sim.layer().onFrame([&](const body::BodyFrame& got) {
    if (got.stale != 0) return;
    const double t = toSeconds(got.updatedAt - subject.start());
    if (t > *recorded.duration()) return;
    ++compared;
    const auto want = recorded.channelsAt(t);
    for (std::size_t d = 0; d < body::kDofCount; ++d) {
      const double e = std::abs(std::remainder(got.angleDeg[d] - want[d], 360.0));
      const Part part = body::partOf(static_cast<Dof>(d));
      double& slot = part == Part::LeftHand || part == Part::RightHand ? hand
                     : part == Part::Head                               ? head
                     : part == Part::Eye                                ? eye
                                                                        : arm;
      slot = std::max(slot, e);
    }
    for (int k = 0; k < 3; ++k)
      torso = std::max(torso, std::abs(got.torsoEulerDeg[k] - want[motion::kTorsoX + 3 + k]));
    const body::Vec3 wantTorso(want[motion::kTorsoX], want[motion::kTorsoX + 1],
                               want[motion::kTorsoX + 2]);
    position = std::max(position, (got.position(body::Point::TorsoCenter) - wantTorso).norm());
  });
  sched.runFor(fromSeconds(*recorded.duration()));
  EXPECT_GT(compared, 250);
  // The stated tolerance (docs/motion-scripts.md § Recordings as motion):
  // deterministic; measured arm 0.82, hand 2.08 (a glove count is rounded
  // twice, once recording and once replaying, and a finger at 75 deg/s moves
  // about 0.9 deg between 85 Hz samples), head 0.40, eye 0.54 (60 Hz).
  EXPECT_LT(arm, 1.0) << "arm";
  EXPECT_LT(hand, 2.5) << "hand";
  EXPECT_LT(head, 0.5) << "head";
  EXPECT_LT(eye, 0.75) << "eye";
  EXPECT_LT(torso, 0.5) << "torso";
  EXPECT_LT(position, 0.5) << "torso position";
  std::printf("replay error, degrees: arm %.3f hand %.3f head %.3f eye %.3f torso %.3f; "
              "torso position %.3f cm\n",
              arm, hand, head, eye, torso, position);
}

}  // namespace
}  // namespace director::rig
