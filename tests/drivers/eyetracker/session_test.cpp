// SPDX-License-Identifier: MIT
/// @file
/// @brief The host session over SimWire in virtual time, against bytes written by hand on the
///        device end: line set-up, start/stop/marker bytes (§2.5, §6 pitfalls 1 and 9), sample
///        timing (§2.7), loss of track (§2.6), the watchdog, lock events, layout diagnosis (§6
///        pitfall 2), ASL frame gaps (§6 pitfall 13) and hang-up.
#include "drivers/eyetracker/session.hpp"

#include <gtest/gtest.h>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"

namespace director::eye {
namespace {

using bytes::Bytes;
using link::serial8N1;

class EyeSessionTest : public ::testing::Test {
 protected:
  void SetUp() override { makeWire(115200); }

  void makeWire(std::uint32_t deviceBaud) {
    link::SimWireConfig c;
    c.name = "eye";
    c.device = serial8N1(deviceBaud);
    c.host = serial8N1(9600);  // the session must set the host UART
    wire = std::make_unique<link::SimWire>(sched, c);
    wire->device().onReceive([this](std::span<const std::uint8_t> b, Instant at) {
      for (auto x : b) {
        deviceGot.push_back(x);
        deviceGotAt.push_back(at);
      }
    });
  }

  std::unique_ptr<Session> makeSession(SessionConfig config = {}) {
    auto s = std::make_unique<Session>(sched, wire->host(), std::move(config));
    s->onSample([this](const EyeSample& x) { samples.push_back(x); });
    s->onEvent([this](const device::Event& e) { events.push_back(e); });
    return s;
  }

  /// Writes one 4-channel ISCAN packet on the device end at `at`.
  void sendIscanAt(Instant at, std::initializer_list<std::uint16_t> words) {
    IscanPacket p;
    for (auto w : words) p.words[p.count++] = w;
    sched.runUntil(at);
    wire->device().write(encodeIscanPacket(p));
  }

  std::size_t countEvents(EventCode kind) const {
    std::size_t n = 0;
    for (const auto& e : events) n += is(e, kind) ? 1 : 0;
    return n;
  }
  const device::Event* firstEvent(EventCode kind) const {
    for (const auto& e : events) {
      if (is(e, kind)) return &e;
    }
    return nullptr;
  }

  VirtualScheduler sched;
  std::unique_ptr<link::SimWire> wire;
  Bytes deviceGot;
  std::vector<Instant> deviceGotAt;
  std::vector<EyeSample> samples;
  std::vector<device::Event> events;
};

TEST_F(EyeSessionTest, StartSetsTheLineThenSendsStopPurgesAndStarts) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  EXPECT_EQ(wire->host().lineSettings(), serial8N1(115200));  // §2.1
  sched.runFor(10ms);
  EXPECT_EQ(bytes::toHex(deviceGot), "88 84");  // §6 pitfall 9, then §2.5 start
  EXPECT_EQ(s->protocolCounters().startsSent, 1u);
  EXPECT_EQ(s->protocolCounters().stopsSent, 1u);
  ASSERT_TRUE(s->stop());
  sched.runFor(10ms);
  EXPECT_EQ(bytes::toHex(deviceGot), "88 84 88");
  EXPECT_EQ(countEvents(EventCode::Started), 1u);
  EXPECT_EQ(countEvents(EventCode::Stopped), 1u);
}

TEST_F(EyeSessionTest, CommandBytesAreConfigurableAndPurgeIsOptional) {
  // §6 pitfall 1: 0x80/0x81 on some installations.
  auto s =
      makeSession(SessionConfig{.commands = kIscanCommandsAlternate, .purgeBeforeStart = false});
  ASSERT_TRUE(s->start());
  ASSERT_TRUE(s->stop());
  sched.runFor(10ms);
  EXPECT_EQ(bytes::toHex(deviceGot), "80 81");
  EXPECT_FALSE(Session::validate(SessionConfig{.commands = {0x84, 0x84}}));
  EXPECT_FALSE(Session::validate(SessionConfig{.commands = {0x04, 0x88}}));
}

TEST_F(EyeSessionTest, MarkersAreSentAndChecked) {
  auto s = makeSession(SessionConfig{.purgeBeforeStart = false});
  ASSERT_TRUE(s->start());  // sets the host UART; bytes before that would be garbled
  ASSERT_TRUE(s->sendMarker(0x05));
  ASSERT_TRUE(s->sendMarker(0x7F));
  EXPECT_EQ(s->sendMarker(0x80).code(), Errc::InvalidArgument);  // §2.2: a command
  sched.runFor(10ms);
  EXPECT_EQ(bytes::toHex(deviceGot), "84 05 7F");
  EXPECT_EQ(s->protocolCounters().markersSent, 2u);
}

TEST_F(EyeSessionTest, AslSendsNothingAndRefusesMarkers) {
  makeWire(57600);
  auto s = makeSession(SessionConfig{.protocol = EyeProtocol::Asl});
  ASSERT_TRUE(s->start());
  EXPECT_EQ(wire->host().lineSettings(), serial8N1(57600));  // §3.1
  EXPECT_EQ(s->sendMarker(1).code(), Errc::Unsupported);
  ASSERT_TRUE(s->stop());
  sched.runFor(10ms);
  EXPECT_TRUE(deviceGot.empty());
}

TEST_F(EyeSessionTest, SamplesCarryFirstAndLastByteInstantsAndDecodeTime) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  const link::LineSettings line = serial8N1(115200);
  const Instant t0 = kTimeZero + 10ms;
  const Instant t1 = kTimeZero + 30ms;
  const Instant t2 = kTimeZero + 50ms;
  sendIscanAt(t0, {2563, 1205, 2500, 1180});
  sendIscanAt(t1, {2564, 1206, 2501, 1181});
  sendIscanAt(t2, {2565, 1207, 2502, 1182});
  sched.runFor(20ms);
  ASSERT_EQ(samples.size(), 3u);
  // §2.7: stamped at the first header byte's arrival.
  EXPECT_EQ(samples[0].timing.firstByte, line.charactersEnd(t0, 1));
  EXPECT_EQ(samples[0].timing.lastByte, line.charactersEnd(t0, 10));
  // While hunting, the first packet waits for the next header to confirm it.
  EXPECT_EQ(samples[0].timing.decoded, line.charactersEnd(t1, 2));
  // Locked: delivered when its last byte is in.
  EXPECT_EQ(samples[1].timing.firstByte, line.charactersEnd(t1, 1));
  EXPECT_EQ(samples[1].timing.decoded, line.charactersEnd(t1, 10));
  EXPECT_EQ(samples[2].timing.decoded, line.charactersEnd(t2, 10));
  EXPECT_FALSE(samples[2].timing.measured);  // the device does not say
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(samples[i].index, i);
  ASSERT_TRUE(samples[0].pupilMinusCr);
  EXPECT_NEAR(samples[0].pupilMinusCr->h, 6.3, 1e-9);
  EXPECT_EQ(countEvents(EventCode::Locked), 1u);
}

TEST_F(EyeSessionTest, LossOfTrackIsFlaggedAndItsDurationReported) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  std::vector<Instant> at;
  for (int k = 0; k < 8; ++k) {
    at.push_back(kTimeZero + 10ms + k * 20ms);
    if (k >= 2 && k < 5) {
      sendIscanAt(at.back(), {0, 0, 0, 0});  // §2.6
    } else {
      sendIscanAt(at.back(), {2563, 1205, 2500, 1180});
    }
  }
  sched.runFor(20ms);
  ASSERT_EQ(samples.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(samples[k].lossOfTrack, k >= 2 && k < 5) << k;
  EXPECT_FALSE(samples[3].pupilMinusCr);
  EXPECT_EQ(countEvents(EventCode::TrackLost), 1u);
  ASSERT_EQ(countEvents(EventCode::TrackRegained), 1u);
  EXPECT_EQ(firstEvent(EventCode::TrackRegained)->duration, 60ms);
  EXPECT_EQ(s->protocolCounters().lossOfTrackSamples, 3u);
  EXPECT_EQ(s->protocolCounters().trackLosses, 1u);
  EXPECT_TRUE(s->tracking());
}

TEST_F(EyeSessionTest, WatchdogResendsStartWhileSilentAndStopsWhenRecordsFlow) {
  auto s = makeSession(SessionConfig{.watchdogTimeout = 500ms, .purgeBeforeStart = false});
  ASSERT_TRUE(s->start());
  sched.runUntil(kTimeZero + 1200ms);
  // Silent device: fires at 0.5 s and 1.0 s, each re-sending start.
  EXPECT_EQ(s->counters().watchdogExpiries, 2u);
  EXPECT_EQ(bytes::toHex(deviceGot), "84 84 84");
  ASSERT_EQ(deviceGotAt.size(), 3u);
  const link::LineSettings line = serial8N1(115200);
  EXPECT_EQ(deviceGotAt[1], line.charactersEnd(kTimeZero + 500ms, 1));
  EXPECT_EQ(deviceGotAt[2], line.charactersEnd(kTimeZero + 1000ms, 1));
  ASSERT_EQ(countEvents(EventCode::WatchdogFired), 2u);
  EXPECT_EQ(firstEvent(EventCode::WatchdogFired)->duration, 500ms);

  // Records every 20 ms from 1.2 s to 3 s: no further fire.
  for (int k = 0; k < 90; ++k) sendIscanAt(kTimeZero + 1200ms + k * 20ms, {1, 2, 3, 4});
  sched.runUntil(kTimeZero + 3100ms);
  EXPECT_EQ(s->counters().watchdogExpiries, 2u);
  // Silent again from ~3 s: the next fire is 500 ms after the last record.
  sched.runUntil(kTimeZero + 3400ms);
  EXPECT_EQ(s->counters().watchdogExpiries, 2u);
  sched.runUntil(kTimeZero + 3600ms);
  EXPECT_EQ(s->counters().watchdogExpiries, 3u);
  // Stopped: never again.
  ASSERT_TRUE(s->stop());
  sched.runUntil(kTimeZero + 10s);
  EXPECT_EQ(s->counters().watchdogExpiries, 3u);
}

TEST_F(EyeSessionTest, LockLossAndRelockAreEvents) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  sendIscanAt(kTimeZero + 10ms, {1000, 1001, 1002, 1003});
  sendIscanAt(kTimeZero + 30ms, {1000, 1001, 1002, 1003});
  sched.runUntil(kTimeZero + 45ms);
  wire->device().write(Bytes{0x17, 0x18});  // garbage between packets
  for (int k = 0; k < 3; ++k) sendIscanAt(kTimeZero + 50ms + k * 20ms, {1000, 1001, 1002, 1003});
  sched.runFor(20ms);
  ASSERT_EQ(events.size(), 4u);  // started, locked, lock-lost, locked
  EXPECT_TRUE(is(events[1], EventCode::Locked));
  EXPECT_TRUE(is(events[2], EventCode::LockLost));
  EXPECT_TRUE(is(events[3], EventCode::Locked));
  EXPECT_EQ(s->protocolCounters().decoder.bytesDiscarded, 2u);
  EXPECT_EQ(s->protocolCounters().decoder.records, 5u);
}

TEST_F(EyeSessionTest, AWrongLayoutIsReportedOnceWithTheChannelCount) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  for (int k = 0; k < 10; ++k) {
    IscanPacket p;
    for (std::uint16_t w : {1000, 1001, 1002, 1003, 400, 0}) p.words[p.count++] = w;
    sched.runUntil(kTimeZero + 10ms + k * 20ms);
    wire->device().write(encodeIscanPacket(p));
  }
  sched.runFor(20ms);
  EXPECT_TRUE(samples.empty());
  ASSERT_EQ(countEvents(EventCode::LayoutMismatch), 1u);
  const device::Event* e = firstEvent(EventCode::LayoutMismatch);
  EXPECT_EQ(e->count, 6u);
  EXPECT_NE(e->text.find("pitfall 2"), std::string::npos);
}

TEST_F(EyeSessionTest, PurgeOnStartDropsAStaleHalfPacket) {
  auto s = makeSession();
  ASSERT_TRUE(wire->host().setLineSettings(serial8N1(115200)));
  // Half a packet from an earlier run is waiting in the decoder.
  wire->device().write(*bytes::fromHex("44 44 03 0A B5"));
  sched.runFor(5ms);
  ASSERT_TRUE(s->start());
  for (int k = 0; k < 3; ++k) sendIscanAt(kTimeZero + 10ms + k * 20ms, {2563, 1205, 2500, 1180});
  sched.runFor(20ms);
  EXPECT_EQ(samples.size(), 3u);
  EXPECT_EQ(s->protocolCounters().decoder.bytesDiscarded, 5u);
  EXPECT_EQ(s->protocolCounters().decoder.candidatesRejected, 0u);
}

TEST_F(EyeSessionTest, AslFrameGapsAreCountedAndJumpsAreDiscontinuities) {
  makeWire(57600);
  auto s = makeSession(SessionConfig{.protocol = EyeProtocol::Asl});
  ASSERT_TRUE(s->start());
  int k = 0;
  for (std::uint16_t frame : {65534, 65535, 0, 1, 4, 5, 30000, 30001}) {  // wrap, gap, jump
    sched.runUntil(kTimeZero + 10ms + (k++) * 20ms);
    wire->device().write(encodeAslRecord(AslRecord{frame, 180, 0, 1, 2}));
  }
  sched.runFor(20ms);
  EXPECT_EQ(samples.size(), 8u);
  EXPECT_EQ(s->protocolCounters().framesMissed, 2u);  // 2 and 3
  EXPECT_EQ(s->protocolCounters().frameDiscontinuities, 1u);
  EXPECT_EQ(countEvents(EventCode::FramesMissed), 1u);
  EXPECT_EQ(firstEvent(EventCode::FramesMissed)->count, 2u);
}

TEST_F(EyeSessionTest, HangUpIsReportedAndStopsTheWatchdog) {
  auto s = makeSession();
  ASSERT_TRUE(s->start());
  sched.runFor(100ms);
  wire->hangUp("cable pulled");
  sched.runFor(2s);
  EXPECT_EQ(countEvents(EventCode::HungUp), 1u);
  EXPECT_EQ(s->counters().watchdogExpiries, 0u);
  EXPECT_FALSE(s->started());
}

}  // namespace
}  // namespace director::eye
