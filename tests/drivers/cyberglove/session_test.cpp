// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 2: the host session against the emulated glove over SimWire, in virtual time: both
///        gloves of the thesis rig, stream and poll, every device and wire fault with its recovery
///        bound (docs/cyberglove.md § "Recovery"), every firmware variant the spec lists, and
///        exact record counts over a ten-minute run.
#include "drivers/cyberglove/session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "emulators/cyberglove/device.hpp"
#include "emulators/cyberglove/raw_script.hpp"

namespace director::glove {
namespace {

using Kind = EventCode;

/// A value per sensor slot that changes with time, so samples can be
/// checked against what the glove read.
class RampSource final : public SensorSource {
 public:
  SensorFrame read(Instant t) override {
    SensorFrame f;
    const auto ms = static_cast<std::int64_t>(toSeconds(t) * 1000.0);
    for (std::size_t i = 0; i < kMaskBits; ++i) {
      f.raw[i] = static_cast<std::uint8_t>(1 + (ms / 10 + static_cast<std::int64_t>(i) * 7) % 250);
    }
    return f;
  }
};

/// One glove of the rig: wire, emulated device, host session, and what the
/// session reported.
struct Glove {
  Glove(VirtualScheduler& sched, Hand hand, std::uint8_t sensors, SessionConfig sc = {},
        DeviceConfig dc = {}, std::uint32_t baud = 115200) {
    link::SimWireConfig w;
    w.name = std::string("glove-") + std::string(handName(hand));
    w.device = link::serial8N1(baud);
    w.host = link::serial8N1(9600);  // the session must set the host line itself
    wire = std::make_unique<link::SimWire>(sched, w);
    dc.sensors = sensors;
    dc.hand = hand;
    dc.baud = baud;
    device = std::make_unique<GloveDevice>(sched, wire->device(), source, dc);
    sc.name = w.name;
    sc.expectedHand = sc.expectedHand.value_or(hand);
    sc.line = link::serial8N1(baud);
    session = std::make_unique<Session>(sched, wire->host(), sc);
    session->onSample([this](const Sample& s) { samples.push_back(s); });
    session->onEvent([this](const device::Event& e) { events.push_back(e); });
  }
  ~Glove() {
    session.reset();
    device.reset();
  }

  [[nodiscard]] std::size_t count(Kind k) const {
    return static_cast<std::size_t>(std::count_if(
        events.begin(), events.end(), [k](const device::Event& e) { return is(e, k); }));
  }
  [[nodiscard]] std::optional<Instant> first(Kind k, Instant after = kTimeZero) const {
    for (const device::Event& e : events) {
      if (is(e, k) && e.at >= after) return e.at;
    }
    return std::nullopt;
  }
  [[nodiscard]] std::optional<Instant> firstSampleAfter(Instant t) const {
    for (const Sample& s : samples) {
      if (s.timing.lastByte >= t) return s.timing.lastByte;
    }
    return std::nullopt;
  }
  /// Samples whose record was sent clean, within [from, to).
  [[nodiscard]] std::size_t cleanSamplesBetween(Instant from, Instant to) const {
    return static_cast<std::size_t>(
        std::count_if(samples.begin(), samples.end(), [&](const Sample& s) {
          return s.timing.lastByte >= from && s.timing.lastByte < to && s.errors.empty();
        }));
  }

  RampSource source;
  std::unique_ptr<link::SimWire> wire;
  std::unique_ptr<GloveDevice> device;
  std::unique_ptr<Session> session;
  std::vector<Sample> samples;
  std::vector<device::Event> events;
};

class GloveSessionTest : public ::testing::Test {
 protected:
  VirtualScheduler sched;
};

// --- identification, configuration, streaming ---------------------------------------------

TEST_F(GloveSessionTest, BothGlovesIdentifyConfigureAndStream) {
  Glove left(sched, Hand::Left, 18);
  Glove right(sched, Hand::Right, 22);
  EXPECT_TRUE(left.session->start());
  EXPECT_TRUE(right.session->start());
  sched.runFor(2s);
  for (Glove* g : {&left, &right}) {
    SCOPED_TRACE(g->session->config().name);
    EXPECT_EQ(g->session->protocolState(), SessionState::Streaming);
    const GloveInfo& info = g->session->info();
    EXPECT_EQ(info.sensors, g->device->config().sensors);
    EXPECT_EQ(info.hardwareMask, g->device->hardwareMask());
    EXPECT_EQ(info.hand, g->device->config().hand);
    EXPECT_EQ(info.firmwareVersion, 0x0100);
    EXPECT_NE(info.infoText.find("CyberGlove"), std::string::npos);
    // §10 step 5: everything set explicitly.
    const DeviceState& st = g->device->state();
    EXPECT_EQ(st.mask, info.hardwareMask);
    EXPECT_EQ(st.valuesPerRecord, info.sensors);
    EXPECT_TRUE(st.statusByte);
    EXPECT_TRUE(st.timestamp);
    EXPECT_TRUE(st.filter);
    EXPECT_EQ(st.period, (SamplePeriod{1355, 1}));  // 85 Hz (thesis rig)
    EXPECT_EQ(g->wire->host().lineSettings(), link::serial8N1(115200));
    EXPECT_EQ(g->count(Kind::Identified), 1u);
    EXPECT_EQ(g->count(Kind::Configured), 1u);
    EXPECT_EQ(g->count(Kind::AttemptFailed), 0u);
    EXPECT_EQ(g->session->counters().bytesDiscarded, 0u);
    ASSERT_GT(g->samples.size(), 100u);
    const Sample& s = g->samples.back();
    EXPECT_EQ(s.hand, g->device->config().hand);
    EXPECT_EQ(s.count, info.sensors);
    ASSERT_TRUE(s.status);
    EXPECT_TRUE(s.status->plugged);
    EXPECT_TRUE(s.deviceTicks);
    EXPECT_TRUE(s.timing.measured);
    EXPECT_LE(s.timing.firstByte, s.timing.lastByte);
    EXPECT_LE(s.timing.lastByte, s.timing.decoded);
  }
  EXPECT_EQ(left.samples.back().hand, Hand::Left);
  EXPECT_EQ(right.samples.back().hand, Hand::Right);
}

TEST_F(GloveSessionTest, SampleValuesAreTheSensorsInGloveOrder) {
  Glove g(sched, Hand::Right, 22);
  EXPECT_TRUE(g.session->start());
  sched.runFor(1s);
  ASSERT_GT(g.samples.size(), 20u);
  const auto& sampledAt = g.device->sampledAt();
  std::array<Sensor, kMaskBits> order{};
  const std::size_t n = recordOrder(kMask22, 22, order);
  // Every sample carries exactly what the glove read when it sampled (§5.2 order).
  for (const Sample& s : g.samples) {
    ASSERT_LT(s.sequence, sampledAt.size());
    const SensorFrame f = g.source.read(sampledAt[s.sequence]);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(s.raw[i], clampSensorValue(f.raw[static_cast<std::size_t>(order[i])]))
          << s.sequence;
    }
    EXPECT_EQ(s.value(Sensor::WristYaw), s.raw[21]);
    EXPECT_EQ(s.value(Sensor::IndexDip), s.raw[6]);
    EXPECT_FALSE(s.value(Sensor::IndexAbduction));
  }
}

TEST_F(GloveSessionTest, DeviceTimestampMapsToTheSamplingInstant) {
  Glove g(sched, Hand::Right, 18);
  EXPECT_TRUE(g.session->start());
  sched.runFor(3s);
  const auto& sampledAt = g.device->sampledAt();
  ASSERT_GT(g.samples.size(), 200u);
  const Duration acq = acquisitionTime(18, true);
  for (const Sample& s : g.samples) {
    ASSERT_TRUE(s.timing.measured);
    // The estimate is late by the glove's own digitising time (it cannot see
    // it), give or take one 8.68 µs timer count.
    const Duration error = *s.timing.measured - (sampledAt[s.sequence] + acq);
    EXPECT_LE(std::chrono::abs(error), 10us) << s.sequence;
    EXPECT_LE(*s.timing.measured, s.timing.firstByte);
  }
  // Consecutive device times differ by one period in timer counts.
  for (std::size_t i = 1; i < g.samples.size(); ++i) {
    const auto d = *g.samples[i].deviceTime - *g.samples[i - 1].deviceTime;
    EXPECT_LE(std::chrono::abs(d - SamplePeriod{1355, 1}.period()), 10us);
  }
}

TEST_F(GloveSessionTest, TenMinutesOfTwoGlovesLoseNothing) {
  Glove left(sched, Hand::Left, 18);
  Glove right(sched, Hand::Right, 22);
  EXPECT_TRUE(left.session->start());
  EXPECT_TRUE(right.session->start());
  sched.runFor(600s);
  EXPECT_TRUE(left.session->stop());
  EXPECT_TRUE(right.session->stop());
  sched.runFor(1s);
  for (Glove* g : {&left, &right}) {
    SCOPED_TRACE(g->session->config().name);
    EXPECT_EQ(g->session->protocolState(), SessionState::Ready);
    EXPECT_EQ(g->count(Kind::StopUnacknowledged), 0u);
    // Every record the glove sent became a sample, in order, none twice.
    EXPECT_EQ(g->session->counters().records, g->device->counters().records);
    EXPECT_EQ(g->session->decoderCounters().records, g->device->counters().records);
    EXPECT_EQ(g->session->counters().bytesDiscarded, 0u);
    EXPECT_EQ(g->session->counters().reinitialisations, 0u);
    for (std::size_t i = 0; i < g->samples.size(); ++i) ASSERT_EQ(g->samples[i].sequence, i);
    // T = 1355 counts: one record every 1355 / 115200 s (85.018 Hz), so the
    // count is fixed by the device time the stream spanned.
    const Duration span = *g->samples.back().deviceTime - *g->samples.front().deviceTime;
    const auto periods = std::llround(toSeconds(span) / toSeconds(SamplePeriod{1355, 1}.period()));
    EXPECT_EQ(g->samples.size(), static_cast<std::size_t>(periods) + 1);
    EXPECT_GT(g->samples.size(), 50'900u);  // ~599.7 s of streaming
    const double rate =
        static_cast<double>(g->samples.size() - 1) /
        toSeconds(g->samples.back().timing.lastByte - g->samples.front().timing.lastByte);
    EXPECT_NEAR(rate, 115200.0 / 1355.0, 0.001);
    // The device counter moves by exactly 1355 ± 1 counts per record (§6.1).
    for (std::size_t i = 1; i < g->samples.size(); ++i) {
      const std::uint32_t d = *g->samples[i].deviceTicks - *g->samples[i - 1].deviceTicks;
      ASSERT_GE(d, 1354u);
      ASSERT_LE(d, 1356u);
    }
  }
}

TEST_F(GloveSessionTest, PollModeAt85Hz) {
  SessionConfig c;
  c.mode = SessionMode::Poll;
  Glove g(sched, Hand::Right, 18, c);
  EXPECT_TRUE(g.session->start());
  sched.runFor(1s);
  ASSERT_EQ(g.session->protocolState(), SessionState::Polling);
  const std::size_t before = g.samples.size();
  sched.runFor(10s);
  EXPECT_NEAR(static_cast<double>(g.samples.size() - before), 850.0, 1.0);
  EXPECT_EQ(g.session->protocolCounters().pollTimeouts, 0u);
  EXPECT_EQ(g.session->protocolCounters().pollsSkipped, 0u);
  EXPECT_EQ(g.samples.back().kind, RecordKind::Poll);
  EXPECT_FALSE(g.device->streaming());
  EXPECT_TRUE(g.session->stop());
  sched.runFor(100ms);
  EXPECT_EQ(g.session->protocolState(), SessionState::Ready);
}

TEST_F(GloveSessionTest, StopThenStartAgainWithoutReinitialising) {
  Glove g(sched, Hand::Right, 18);
  EXPECT_TRUE(g.session->start());
  sched.runFor(1s);
  EXPECT_TRUE(g.session->stop());
  sched.runFor(100ms);
  EXPECT_EQ(g.session->protocolState(), SessionState::Ready);
  EXPECT_FALSE(g.device->streaming());
  const std::size_t n = g.samples.size();
  sched.runFor(1s);
  EXPECT_EQ(g.samples.size(), n);
  EXPECT_TRUE(g.session->start());
  sched.runFor(1s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
  EXPECT_EQ(g.session->protocolCounters().attempts, 1u);
  EXPECT_GT(g.samples.size(), n + 80);
}

TEST_F(GloveSessionTest, AsciiPeriodCommand) {
  SessionConfig c;
  c.asciiPeriod = true;
  c.rateHz = 60;
  Glove g(sched, Hand::Right, 18, c);
  EXPECT_TRUE(g.session->start());
  sched.runFor(2s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
  EXPECT_EQ(g.device->state().period, (SamplePeriod{1920, 1}));  // `t 1920 1\r` (§6.1)
  EXPECT_GT(g.samples.size(), 90u);
}

TEST_F(GloveSessionTest, SubsetMaskAndCount) {
  SessionConfig c;
  c.sensorMask = static_cast<std::uint32_t>(1u << static_cast<int>(Sensor::WristPitch)) |
                 (1u << static_cast<int>(Sensor::WristYaw)) |
                 (1u << static_cast<int>(Sensor::ThumbRotation));
  c.timestamp = false;
  c.statusByte = false;
  Glove g(sched, Hand::Right, 18, c);
  EXPECT_TRUE(g.session->start());
  sched.runFor(1s);
  ASSERT_FALSE(g.samples.empty());
  const Sample& s = g.samples.back();
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.mask, *c.sensorMask);
  EXPECT_FALSE(s.status);
  EXPECT_FALSE(s.deviceTicks);
  EXPECT_TRUE(s.value(Sensor::WristYaw));
  EXPECT_FALSE(s.value(Sensor::IndexMcp));
}

// --- refusals and rate warnings ----------------------------------------------------------------

TEST_F(GloveSessionTest, SwappedPortsAreRefused) {
  SessionConfig c;
  c.expectedHand = Hand::Left;
  Glove g(sched, Hand::Right, 18, c);
  EXPECT_TRUE(g.session->start());
  sched.runFor(2s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Failed);
  EXPECT_EQ(g.count(Kind::HandMismatch), 1u);
  EXPECT_TRUE(g.samples.empty());
  EXPECT_FALSE(g.device->streaming());
}

TEST_F(GloveSessionTest, RateAboveWhatTheLineCarriesIsReportedAndFlagged) {
  // §6.2: at 38400 baud an 18-sensor glove with the filter reaches ≈84 Hz,
  // just below the thesis rig's 85 Hz.
  Glove g(sched, Hand::Right, 18, {}, {}, 38400);
  EXPECT_TRUE(g.session->start());
  sched.runFor(3s);
  EXPECT_EQ(g.count(Kind::RateAboveAchievable), 1u);
  EXPECT_EQ(g.count(Kind::SamplingTooFast), 1u);
  ASSERT_FALSE(g.samples.empty());
  EXPECT_TRUE(g.samples.back().errors.has(ErrorCode::SamplingTooFast));
  EXPECT_EQ(g.session->counters().reinitialisations, 0u);
  // Without the filter it fits (≈103 Hz): no warning, no e s.
  SessionConfig c;
  c.filter = false;
  Glove h(sched, Hand::Right, 18, c, {}, 38400);
  EXPECT_TRUE(h.session->start());
  sched.runFor(3s);
  EXPECT_EQ(h.count(Kind::RateAboveAchievable), 0u);
  EXPECT_EQ(h.count(Kind::SamplingTooFast), 0u);
  EXPECT_TRUE(h.samples.back().errors.empty());
}

// --- device faults and their recovery bounds ---------------------------------------------------

class GloveFaultTest : public GloveSessionTest {
 protected:
  void SetUp() override {
    right = std::make_unique<Glove>(sched, Hand::Right, 18);
    left = std::make_unique<Glove>(sched, Hand::Left, 18);
    EXPECT_TRUE(right->session->start());
    EXPECT_TRUE(left->session->start());
    sched.runFor(1s);
    ASSERT_EQ(right->session->protocolState(), SessionState::Streaming);
  }
  void TearDown() override {
    // The other glove never noticed.
    EXPECT_TRUE(left->session->stop());
    sched.runFor(100ms);
    EXPECT_EQ(left->session->counters().reinitialisations, 0u);
    EXPECT_EQ(left->session->counters().bytesDiscarded, 0u);
    EXPECT_EQ(left->session->counters().records, left->device->counters().records);
  }
  /// Records the glove sent that did not become samples. Stops the right
  /// glove first so that no record is still on the wire.
  std::uint64_t lost() {
    EXPECT_TRUE(right->session->stop());
    sched.runFor(100ms);
    EXPECT_EQ(right->session->protocolState(), SessionState::Ready);
    return right->device->counters().records - right->session->counters().records;
  }
  std::unique_ptr<Glove> right;
  std::unique_ptr<Glove> left;
};

TEST_F(GloveFaultTest, UnplugAndReplugAreReportedWithoutReinitialising) {
  const Instant out = sched.now();
  right->device->unplug();
  sched.runFor(500ms);
  const Instant in = sched.now();
  right->device->replug();
  sched.runFor(500ms);
  EXPECT_EQ(right->count(Kind::GloveUnplugged), 1u);
  EXPECT_EQ(right->count(Kind::GlovePlugged), 1u);
  // Reported with the first record after the event (one period, 11.8 ms).
  // Reported with the first record sampled after the event: within one
  // period plus one record's digitising and wire time (11.8 + 9.0 ms).
  EXPECT_LE(*right->first(Kind::GloveUnplugged, out) - out, 21ms);
  EXPECT_LE(*right->first(Kind::GlovePlugged, in) - in, 21ms);
  for (const Sample& s : right->samples) {
    const bool during = s.timing.lastByte > out + 20ms && s.timing.lastByte < in;
    if (during) {
      EXPECT_FALSE(s.plugged());
      EXPECT_TRUE(s.errors.has(ErrorCode::GloveNotPlugged));
      EXPECT_FALSE(s.status->plugged);
    }
  }
  EXPECT_EQ(lost(), 0u);
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
  EXPECT_FALSE(right->samples.back().errors.has(ErrorCode::GloveNotPlugged));
}

TEST_F(GloveFaultTest, GarbageBurstLosesNoRecord) {
  for (int i = 0; i < 20; ++i) {
    right->device->emitGarbage(64);
    sched.runFor(200ms);
  }
  EXPECT_EQ(lost(), 0u);
  EXPECT_GE(right->session->counters().bytesDiscarded, 64u * 20u - 64u);
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
}

TEST_F(GloveFaultTest, LostByteLosesExactlyThatRecord) {
  for (std::size_t offset : {0u, 1u, 10u, 19u, 22u, 25u}) {
    right->device->loseByteOfNextRecord(offset);
    sched.runFor(100ms);
  }
  EXPECT_EQ(lost(), 6u);
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
}

TEST_F(GloveFaultTest, TruncatedRecordLosesExactlyThatRecord) {
  for (std::size_t keep : {1u, 5u, 20u, 25u}) {
    right->device->truncateNextRecord(keep);
    sched.runFor(100ms);
  }
  EXPECT_EQ(lost(), 4u);
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
}

TEST_F(GloveFaultTest, SilenceTripsTheWatchdogAndRecoversWithinTheBound) {
  const Instant start = sched.now();
  right->device->silence(2s);
  const Instant end = start + 2s;
  sched.runFor(5s);
  EXPECT_GE(right->count(Kind::WatchdogExpired), 1u);
  const auto expired = right->first(Kind::WatchdogExpired, start);
  ASSERT_TRUE(expired);
  EXPECT_LE(*expired - start, right->session->watchdogTimeout() + 20ms);
  const auto back = right->firstSampleAfter(end);
  ASSERT_TRUE(back);
  // docs/cyberglove.md: samples return at most drain + reply timeout +
  // retry delay + drain + initialisation after the glove is back.
  EXPECT_LE(*back - end, 1300ms) << formatDuration(*back - end);
  EXPECT_EQ(right->session->protocolState(), SessionState::Streaming);
  EXPECT_GE(right->session->counters().reinitialisations, 1u);
}

TEST_F(GloveFaultTest, SpontaneousRestartIsDetectedAndRecovered) {
  const Instant start = sched.now();
  right->device->powerCycle();
  sched.runFor(5s);
  EXPECT_EQ(right->session->protocolState(), SessionState::Streaming);
  const auto back = right->firstSampleAfter(start + kResetDuration);
  ASSERT_TRUE(back);
  EXPECT_LE(*back - (start + kResetDuration), 1300ms) << formatDuration(*back - start);
  // The restart undid the configuration; the session put it back.
  EXPECT_TRUE(right->device->state().statusByte);
  EXPECT_EQ(right->device->state().period, (SamplePeriod{1355, 1}));
}

TEST_F(GloveFaultTest, SessionRequestedReset) {
  const Instant start = sched.now();
  right->session->reset();
  sched.runFor(4s);
  EXPECT_EQ(right->count(Kind::ResetDone), 1u);
  EXPECT_EQ(right->device->counters().resets, 1u);
  EXPECT_EQ(right->session->protocolState(), SessionState::Streaming);
  const auto back = right->firstSampleAfter(start);
  ASSERT_TRUE(back);
  // drain 250 ms + restart 1.75 s + identification and configuration.
  EXPECT_LE(*back - start, 2100ms) << formatDuration(*back - start);
  EXPECT_GE(*back - start, 2000ms);
}

TEST_F(GloveFaultTest, FaultScriptedBySourceUnplugsToo) {
  // A raw script's `plugged ... no` is the same as the device fault.
  auto script = RawScript::parse(
      "sensors 18\n0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18\n"
      "plugged 0.2 no\nplugged 0.4 yes\n",
      nullptr);
  ASSERT_TRUE(script);
  RawScriptSource src(*script, sched.now());
  right->device->setSource(src);
  sched.runFor(1s);
  right->device->setSource(right->source);
  EXPECT_EQ(right->count(Kind::GloveUnplugged), 1u);
  EXPECT_EQ(right->count(Kind::GlovePlugged), 1u);
  EXPECT_EQ(lost(), 0u);
}

// --- wire faults (SimWire) ----------------------------------------------------------------------

TEST_F(GloveFaultTest, WireFaultsLoseAtMostTheRecordTheyHit) {
  const std::uint64_t at = right->wire->stats(link::Direction::DeviceToHost).bytesOnLine;
  for (int i = 0; i < 10; ++i) {
    link::Fault drop;
    drop.kind = link::FaultKind::DropBytes;
    drop.atByte = at + 1000 + static_cast<std::uint64_t>(i) * 700;
    right->wire->addFault(drop);
    link::Fault flip;
    flip.kind = link::FaultKind::FlipBits;
    flip.flipMask = 0x40;
    flip.atByte = at + 1350 + static_cast<std::uint64_t>(i) * 700;
    right->wire->addFault(flip);
    link::Fault insert;
    insert.kind = link::FaultKind::InsertGarbage;
    insert.count = 7;
    insert.atByte = at + 1200 + static_cast<std::uint64_t>(i) * 700;
    right->wire->addFault(insert);
  }
  sched.runFor(10s);
  EXPECT_EQ(right->wire->firedFaults().size(), 30u);
  // Each fault damages at most the record it lands in; a flip may leave a
  // record valid with a changed value (no checksum in this protocol).
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
  EXPECT_EQ(right->session->protocolState(), SessionState::Streaming);
  const std::uint64_t n = lost();
  EXPECT_LE(n, 30u);
  EXPECT_GE(n, 10u);  // every drop costs its record
}

TEST_F(GloveFaultTest, RandomLineNoiseKeepsTheStreamGoing) {
  link::RandomFaults noise;
  noise.seed = 5;
  noise.dropProbability = 1e-3;
  noise.flipProbability = 1e-3;
  noise.insertProbability = 1e-3;
  right->wire->setRandomFaults(noise);
  const std::uint64_t before = right->session->counters().records;
  sched.runFor(60s);
  const std::uint64_t got = right->session->counters().records - before;
  // ~3 damaged bytes per thousand, 26-byte records: ~92 % survive.
  EXPECT_GT(got, static_cast<std::uint64_t>(60 * 85 * 0.85));
  EXPECT_EQ(right->session->protocolState(), SessionState::Streaming);
  EXPECT_EQ(right->session->counters().reinitialisations, 0u);
}

TEST_F(GloveFaultTest, HangUpIsReported) {
  right->wire->hangUp("cable pulled");
  sched.runFor(100ms);
  EXPECT_EQ(right->count(Kind::LinkHungUp), 1u);
  EXPECT_EQ(right->session->protocolState(), SessionState::Failed);
  EXPECT_EQ(right->session->state(), device::State::Failed);  // as every device says it
  sched.runFor(2s);  // and nothing more happens
  EXPECT_EQ(right->session->protocolState(), SessionState::Failed);
}

// --- start-up conditions ----------------------------------------------------------------------

TEST_F(GloveSessionTest, WaitsForAnUnpluggedGloveAtStart) {
  Glove g(sched, Hand::Right, 18);
  g.device->unplug();
  EXPECT_TRUE(g.session->start());
  sched.runFor(2s);
  EXPECT_EQ(g.session->protocolState(), SessionState::WaitingForGlove);  // VISTA: ?G must be 3
  EXPECT_EQ(g.count(Kind::GloveUnplugged), 1u);
  EXPECT_TRUE(g.samples.empty());
  g.device->replug();
  sched.runFor(1s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
  EXPECT_EQ(g.count(Kind::GlovePlugged), 1u);
  EXPECT_FALSE(g.samples.empty());
}

TEST_F(GloveSessionTest, StartsAGloveLeftStreamingByAnEarlierProgram) {
  Glove g(sched, Hand::Right, 18);
  // An earlier program left it streaming.
  ASSERT_TRUE(g.wire->host().setLineSettings(link::serial8N1(115200)));
  g.wire->host().write(Bytes{'S'});
  sched.runFor(500ms);
  ASSERT_TRUE(g.device->streaming());
  EXPECT_TRUE(g.session->start());
  sched.runFor(2s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
  EXPECT_EQ(g.session->protocolCounters().attempts, 1u);
  EXPECT_GT(g.session->protocolCounters().bytesDrained, 0u);
}

TEST_F(GloveSessionTest, RecoversFromAHalfReadCommand) {
  Glove g(sched, Hand::Right, 18);
  ASSERT_TRUE(g.wire->host().setLineSettings(link::serial8N1(115200)));
  g.wire->host().write(Bytes{'T', 0x04});  // a T waiting for two more bytes
  sched.runFor(100ms);
  EXPECT_TRUE(g.session->start());
  sched.runFor(5s);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
  EXPECT_GE(g.session->protocolCounters().attempts, 1u);
}

TEST_F(GloveSessionTest, ResetOnStart) {
  SessionConfig c;
  c.resetOnStart = true;
  Glove g(sched, Hand::Right, 18, c);
  EXPECT_TRUE(g.session->start());
  sched.runFor(3s);
  EXPECT_EQ(g.count(Kind::ResetDone), 1u);
  EXPECT_EQ(g.session->protocolState(), SessionState::Streaming);
}

// --- every firmware variant the spec lists
// ---------------------------------------------------------

struct VariantCase {
  const char* name;
  DeviceVariants variants;
};

class GloveVariantTest : public GloveSessionTest,
                         public ::testing::WithParamInterface<VariantCase> {};

TEST_P(GloveVariantTest, DriverAcceptsTheVariant) {
  DeviceConfig dc;
  dc.variants = GetParam().variants;
  SessionConfig sc;
  sc.resetOnStart = true;
  Glove g(sched, Hand::Right, 18, sc, dc);
  EXPECT_TRUE(g.session->start());
  sched.runFor(4s);
  ASSERT_EQ(g.session->protocolState(), SessionState::Streaming);
  g.device->unplug();
  sched.runFor(200ms);
  g.device->replug();
  sched.runFor(200ms);
  EXPECT_TRUE(g.session->stop());
  sched.runFor(300ms);
  EXPECT_EQ(g.session->protocolState(), SessionState::Ready);
  EXPECT_EQ(g.count(Kind::GloveUnplugged), 1u);
  EXPECT_EQ(g.count(Kind::GlovePlugged), 1u);
  EXPECT_EQ(g.session->counters().records, g.device->counters().records);
  EXPECT_EQ(g.session->counters().bytesDiscarded, 0u);
  EXPECT_EQ(g.session->protocolCounters().attemptsFailed, 0u);
  // Timestamps decode the same whatever the flag and stand-in bytes.
  for (std::size_t i = 1; i < g.samples.size(); ++i) {
    if (!g.samples[i].deviceTicks || !g.samples[i - 1].deviceTicks) continue;
    const std::uint32_t d = *g.samples[i].deviceTicks - *g.samples[i - 1].deviceTicks;
    ASSERT_GE(d, 1354u);
    ASSERT_LE(d, 1356u);
  }
}

DeviceVariants variant(void (*f)(DeviceVariants&)) {
  DeviceVariants v;
  f(v);
  return v;
}

INSTANTIATE_TEST_SUITE_P(
    Spec, GloveVariantTest,
    ::testing::Values(
        VariantCase{"defaults", {}},
        VariantCase{"VistaTimestampFlag",
                    variant([](DeviceVariants& v) { v.timestampFlagBit7 = false; })},
        VariantCase{"OtherStandIn", variant([](DeviceVariants& v) { v.timestampStandIn = 0x5A; })},
        VariantCase{"NoVersionQuery", variant([](DeviceVariants& v) { v.knowsVersion = false; })},
        VariantCase{"NoVersionQueryEchoed", variant([](DeviceVariants& v) {
                      v.knowsVersion = false;
                      v.unknownEchoesCommand =
                          true;  // `? V e ? 00`: ambiguous until the line is quiet
                    })},
        VariantCase{"NoSensorsWhenUnplugged",
                    variant([](DeviceVariants& v) { v.unpluggedSendsSensors = false; })},
        VariantCase{"NoStopReply", variant([](DeviceVariants& v) { v.stopReply = false; })},
        VariantCase{"IgnoresReset", variant([](DeviceVariants& v) { v.answersReset = false; })}),
    [](const ::testing::TestParamInfo<VariantCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace director::glove
