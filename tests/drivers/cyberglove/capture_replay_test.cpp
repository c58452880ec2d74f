// SPDX-License-Identifier: MIT
/// @file
/// @brief The glove driver against a replayed capture (core/capture/replay.hpp), in virtual time:
///        a session with the emulated glove is captured, then the same driver meets the capture
///        instead of the glove and gets the same identification and the same samples at the same
///        instants; answering from the capture follows a host that starts late, the timed replay
///        does not wait for it.
#include <gtest/gtest.h>

#include <memory>

#include "core/capture/replay.hpp"
#include "core/capture/tap.hpp"
#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "drivers/cyberglove/session.hpp"
#include "emulators/cyberglove/device.hpp"

namespace director::glove {
namespace {

using namespace std::chrono_literals;

class ReplayRampSource final : public SensorSource {
 public:
  SensorFrame read(Instant t) override {
    SensorFrame f;
    const auto ms = static_cast<std::int64_t>(toSeconds(t) * 1000.0);
    for (std::size_t i = 0; i < kMaskBits; ++i)
      f.raw[i] = static_cast<std::uint8_t>(1 + (ms / 10 + static_cast<std::int64_t>(i) * 7) % 250);
    return f;
  }
};

link::SimWireConfig wireConfig() {
  link::SimWireConfig w;
  w.name = "glove-right";
  w.device = link::serial8N1(115200);
  w.host = link::serial8N1(9600);
  return w;
}

SessionConfig sessionConfig() {
  SessionConfig sc;
  sc.name = "glove-right";
  sc.expectedHand = Hand::Right;
  sc.line = link::serial8N1(115200);
  return sc;
}

struct GloveRun {
  std::vector<Sample> samples;
  GloveInfo info;
  SessionState state{};
};

// The real thing: the emulated glove, the session through a tap.
GloveRun recordSession(capture::MemorySink& sink, Duration length) {
  VirtualScheduler sched;
  ReplayRampSource source;
  link::SimWire wire(sched, wireConfig());
  DeviceConfig dc;
  dc.sensors = 22;
  dc.hand = Hand::Right;
  dc.baud = 115200;
  GloveDevice device(sched, wire.device(), source, dc);
  capture::TapHostEnd tap(wire.host(), sched, sink);
  GloveRun run;
  Session session(sched, tap, sessionConfig());
  session.onSample([&](const Sample& s) { run.samples.push_back(s); });
  EXPECT_TRUE(session.start());
  sched.runFor(length);
  run.info = session.info();
  run.state = session.protocolState();
  return run;
}

// The driver against the capture; the session starts `hostDelay` after the replay.
GloveRun replaySession(const capture::Capture& capture, capture::ReplayMode mode, Duration length,
                  Duration hostDelay, capture::ReplayCounters* counters) {
  VirtualScheduler sched;
  link::SimWire wire(sched, wireConfig());
  capture::CaptureReplay replay(sched, wire.device(), capture, mode);
  GloveRun run;
  Session session(sched, wire.host(), sessionConfig());
  session.onSample([&](const Sample& s) { run.samples.push_back(s); });
  replay.start();
  sched.runFor(hostDelay);
  EXPECT_TRUE(session.start());
  sched.runFor(length);
  run.info = session.info();
  run.state = session.protocolState();
  *counters = replay.counters();
  return run;
}

TEST(GloveCaptureReplay, TheDriverGetsTheCapturedSessionBackSampleForSample) {
  capture::MemorySink sink;
  const GloveRun original = recordSession(sink, 2s);
  ASSERT_EQ(original.state, SessionState::Streaming);
  ASSERT_GT(original.samples.size(), 100u);
  capture::Capture cap;
  cap.events = sink.events;
  EXPECT_GT(capture::CaptureReplay::turnsOf(cap).size(), 3u);  // identification, setup, stream

  capture::ReplayCounters counters;
  const GloveRun replayed = replaySession(cap, capture::ReplayMode::Answer, 2s, 0s, &counters);
  EXPECT_EQ(replayed.state, SessionState::Streaming);
  EXPECT_EQ(replayed.info.sensors, original.info.sensors);
  EXPECT_EQ(replayed.info.hand, Hand::Right);
  EXPECT_EQ(replayed.info.infoText, original.info.infoText);
  ASSERT_EQ(replayed.samples.size(), original.samples.size());
  for (std::size_t i = 0; i < original.samples.size(); ++i) {
    EXPECT_EQ(replayed.samples[i].raw, original.samples[i].raw) << i;
    EXPECT_LE(std::chrono::abs(replayed.samples[i].timing.lastByte -
                               original.samples[i].timing.lastByte),
              1us)
        << i;
  }
  EXPECT_EQ(counters.turnsSkipped, 0u);
  EXPECT_EQ(counters.hostUnmatched, 0u);
}

TEST(GloveCaptureReplay, AnsweringFollowsALateHostTheTimedReplayDoesNot) {
  capture::MemorySink sink;
  const GloveRun original = recordSession(sink, 2s);
  capture::Capture cap;
  cap.events = sink.events;

  capture::ReplayCounters answered;
  const GloveRun late = replaySession(cap, capture::ReplayMode::Answer, 2s, 500ms, &answered);
  EXPECT_EQ(late.state, SessionState::Streaming);
  ASSERT_EQ(late.samples.size(), original.samples.size());
  for (std::size_t i = 0; i < original.samples.size(); ++i) {
    EXPECT_EQ(late.samples[i].raw, original.samples[i].raw) << i;
    EXPECT_LE(std::chrono::abs(late.samples[i].timing.lastByte -
                               (original.samples[i].timing.lastByte + 500ms)),
              1us)
        << i;
  }

  capture::ReplayCounters timed;
  const GloveRun deaf = replaySession(cap, capture::ReplayMode::Timed, 2s, 500ms, &timed);
  EXPECT_NE(deaf.state, SessionState::Streaming);  // its answers went by before it asked
  EXPECT_GT(timed.bytesSent, 0u);
}

}  // namespace
}  // namespace director::glove
