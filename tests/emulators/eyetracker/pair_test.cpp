// SPDX-License-Identifier: MIT
/// @file
/// @brief Driver session <-> emulated tracker over SimWire in virtual time, both protocols: exact
///        record counts and values over a ten-minute run, sample timing, each device fault and
///        each wire fault with its recovery bound, and a baud mismatch.
#include <gtest/gtest.h>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "drivers/eyetracker/session.hpp"
#include "emulators/eyetracker/faults.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/eyetracker/raw_script.hpp"

namespace director::eye {
namespace {

using link::serial8N1;

const RawEyeScript& defaultScript() {
  static const RawEyeScript script = *RawEyeScript::parse(defaultRawEyeScript(), nullptr);
  return script;
}

/// One tracker on one wire, with everything each side saw.
struct Rig {
  explicit Rig(EyeProtocol protocol, EyeDeviceConfig deviceConfig = {},
               SessionConfig sessionConfig = {})
      : wire(sched, wireConfig(protocol, deviceConfig)),
        source(defaultScript()),
        device(sched, wire.device(), source, withProtocol(deviceConfig, protocol)),
        session(sched, wire.host(), withProtocol(sessionConfig, protocol)) {
    device.onRecordSent([this](const SentRecord& r) { sent.push_back(r); });
    session.onSample([this](const EyeSample& s) { samples.push_back(s); });
    session.onEvent([this](const device::Event& e) { events.push_back(e); });
    EXPECT_TRUE(device.powerOn());
    EXPECT_TRUE(session.start());
  }

  static link::SimWireConfig wireConfig(EyeProtocol protocol, const EyeDeviceConfig& d) {
    link::SimWireConfig c;
    c.name = "eye";
    c.device = d.line.value_or(defaultLineSettings(protocol));
    c.host = serial8N1(9600);  // until the session sets it
    return c;
  }
  template <class Config>
  static Config withProtocol(Config c, EyeProtocol protocol) {
    c.protocol = protocol;
    return c;
  }

  [[nodiscard]] Duration period() const { return fromSeconds(1.0 / device.config().rateHz); }
  [[nodiscard]] std::size_t count(EventCode kind) const {
    std::size_t n = 0;
    for (const auto& e : events) n += is(e, kind) ? 1 : 0;
    return n;
  }
  /// Whether a record's last byte is due by now (on an unstalled line).
  [[nodiscard]] bool due(const SentRecord& r) const {
    return device.lineSettings().charactersEnd(
               r.measured, static_cast<std::int64_t>(device.recordLength())) <= sched.now();
  }
  /// Sent records (clean) that never arrived as a sample; records still on
  /// the line do not count. Matching is in order, skipping a few samples
  /// that match nothing (a damaged record delivered, a false record).
  [[nodiscard]] std::size_t recordsLost() const {
    std::size_t j = 0;
    std::size_t lost = 0;
    for (const SentRecord& r : sent) {
      if (!due(r)) continue;
      bool found = false;
      for (std::size_t k = j; k < samples.size() && k < j + 4; ++k) {
        if (samples[k].raw == r.record) {
          j = k + 1;
          found = true;
          break;
        }
      }
      if (!found) ++lost;
    }
    return lost;
  }
  /// The first sample whose first byte arrived at or after `t`.
  [[nodiscard]] const EyeSample* firstSampleFrom(Instant t) const {
    for (const auto& s : samples) {
      if (s.timing.firstByte >= t) return &s;
    }
    return nullptr;
  }

  VirtualScheduler sched;
  link::SimWire wire;
  ScriptedEyeSource source;
  EyeDevice device;
  Session session;
  std::vector<SentRecord> sent;
  std::vector<EyeSample> samples;
  std::vector<device::Event> events;
};

class EyePair : public ::testing::TestWithParam<EyeProtocol> {};

INSTANTIATE_TEST_SUITE_P(Protocols, EyePair,
                         ::testing::Values(EyeProtocol::Iscan, EyeProtocol::Asl),
                         [](const auto& p) { return std::string(eyeProtocolName(p.param)); });

TEST_P(EyePair, TenMinutesAt60HzDeliverEveryRecordExactlyWithItsTiming) {
  Rig rig(GetParam());
  rig.sched.runUntil(kTimeZero + 600s + 5ms);  // the record of the field at 600 s is in

  const ProtocolCounters c = rig.session.protocolCounters();
  // ISCAN starts at the first field after the start byte; ASL streams from field 0.
  const std::size_t fields = 36'001;
  EXPECT_EQ(rig.device.counters().fields, fields);
  EXPECT_EQ(rig.sent.size(), GetParam() == EyeProtocol::Iscan ? fields - 1 : fields);
  ASSERT_EQ(rig.samples.size(), rig.sent.size());
  EXPECT_EQ(c.decoder.records, rig.sent.size());
  EXPECT_EQ(c.decoder.resyncs, 0u);
  EXPECT_EQ(c.decoder.bytesDiscarded, 0u);
  EXPECT_EQ(c.decoder.locks, 1u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  EXPECT_EQ(c.framesMissed, 0u);
  EXPECT_EQ(c.lossOfTrackSamples, rig.device.counters().lossOfTrackRecords);
  EXPECT_EQ(c.trackLosses, 60u);  // one blink per ten-second loop
  EXPECT_EQ(rig.count(EventCode::TrackRegained), 60u);

  const link::LineSettings line = rig.device.lineSettings();
  const std::size_t length = rig.device.recordLength();
  for (std::size_t i = 0; i < rig.samples.size(); ++i) {
    const EyeSample& s = rig.samples[i];
    const SentRecord& r = rig.sent[i];
    ASSERT_EQ(s.raw, r.record) << i;
    ASSERT_EQ(s.lossOfTrack, !r.reading.tracking) << i;
    // §2.7: stamped at the first header byte; the record was written whole
    // at its field instant and paced at the baud.
    ASSERT_EQ(s.timing.firstByte, line.charactersEnd(r.measured, 1)) << i;
    ASSERT_EQ(s.timing.lastByte, line.charactersEnd(r.measured, static_cast<std::int64_t>(length)));
    if (i > 0) {
      ASSERT_EQ(s.timing.decoded, s.timing.lastByte) << i;  // locked: no wait
    }
    if (!s.lossOfTrack) {
      // The gaze signal is the source's P - CR, quantised by the protocol.
      const auto g = s.gazeSignal();
      ASSERT_TRUE(g);
      const double scale = GetParam() == EyeProtocol::Iscan ? 1.0 : 10.0;
      ASSERT_NEAR(g->h, (r.reading.pupilH - r.reading.crH) * scale, 0.1 * scale) << i;
      ASSERT_NEAR(g->v, (r.reading.pupilV - r.reading.crV) * scale, 0.1 * scale) << i;
    }
  }
}

TEST_P(EyePair, EveryRateAndTheSlowestPlausibleBaud) {
  for (double rate : kEyeRatesHz) {
    EyeDeviceConfig d;
    d.rateHz = rate;
    // The slowest standard line that carries the rate (§2.6 bandwidth).
    d.line = serial8N1(rate > 120 ? 38400 : rate > 60 ? 19200 : 9600);
    SessionConfig s;
    s.line = d.line;
    Rig rig(GetParam(), d, s);
    rig.sched.runUntil(kTimeZero + 20s);
    SCOPED_TRACE(rate);
    EXPECT_EQ(rig.device.counters().fieldsSkippedLineBusy, 0u);
    EXPECT_EQ(rig.recordsLost(), 0u);
    EXPECT_EQ(rig.session.protocolCounters().decoder.resyncs, 0u);
    EXPECT_NEAR(static_cast<double>(rig.samples.size()), rate * 20.0, 1.5);
  }
}

// --- device faults --------------------------------------------------------------------

TEST_P(EyePair, BlinkIsReportedWithItsDurationAndLosesNoRecord) {
  Rig rig(GetParam());
  rig.sched.runUntil(kTimeZero + 2s);
  // The script's own blink is at 4.40 s; this one is earlier.
  device::Fault blink = device::Fault::of(kBlink);
  blink.duration = 300ms;
  ASSERT_TRUE(rig.device.inject(blink));
  rig.sched.runUntil(kTimeZero + 3s);
  EXPECT_EQ(rig.recordsLost(), 0u);
  EXPECT_EQ(rig.session.protocolCounters().lossOfTrackSamples, 18u);  // 300 ms at 60 Hz
  ASSERT_EQ(rig.count(EventCode::TrackRegained), 1u);
  for (const auto& e : rig.events) {
    if (is(e, EventCode::TrackRegained)) {
      EXPECT_EQ(e.duration, 300ms);
    }
  }
  EXPECT_EQ(rig.session.protocolCounters().decoder.resyncs, 0u);
}

TEST_P(EyePair, ALostByteCostsExactlyThatRecordAndRecoversWithinTwoFields) {
  Rig rig(GetParam());
  rig.sched.runUntil(kTimeZero + 2s);
  device::Fault lose = device::Fault::of(device::fault::kLoseByte);
  lose.index = 4;
  ASSERT_TRUE(rig.device.inject(lose));
  rig.sched.runUntil(kTimeZero + 4s);
  EXPECT_EQ(rig.recordsLost(), 1u);
  EXPECT_EQ(rig.session.protocolCounters().decoder.resyncs, 1u);
  EXPECT_EQ(rig.session.protocolCounters().decoder.locks, 2u);
  if (GetParam() == EyeProtocol::Asl) {
    EXPECT_EQ(rig.session.protocolCounters().framesMissed, 1u);
  }
  // The record after the damaged one is hunted and confirmed by the next
  // header: it arrives one field late, two fields after the fault at most.
  const EyeSample* next = rig.firstSampleFrom(kTimeZero + 2s);
  ASSERT_TRUE(next);
  EXPECT_LE(next->timing.decoded - (kTimeZero + 2s), 3 * rig.period() + 1ms);
}

TEST_P(EyePair, ATruncatedRecordCostsExactlyThatRecord) {
  Rig rig(GetParam());
  rig.sched.runUntil(kTimeZero + 2s);
  ASSERT_TRUE(rig.device.inject(device::Fault::of(device::fault::kTruncate)));
  rig.sched.runUntil(kTimeZero + 4s);
  EXPECT_EQ(rig.recordsLost(), 1u);
  EXPECT_EQ(rig.session.protocolCounters().decoder.resyncs, 1u);
  EXPECT_EQ(rig.session.protocolCounters().decoder.bytesDiscarded, rig.device.recordLength() / 2);
}

TEST_P(EyePair, GarbageCostsAtMostTheRecordBehindIt) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    EyeDeviceConfig d;
    d.seed = seed;
    Rig rig(GetParam(), d);
    rig.sched.runUntil(kTimeZero + 2s);
    device::Fault garbage = device::Fault::of(device::fault::kGarbage);
    garbage.count = 16;
    ASSERT_TRUE(rig.device.inject(garbage));
    rig.sched.runUntil(kTimeZero + 4s);
    SCOPED_TRACE(seed);
    EXPECT_LE(rig.recordsLost(), 1u);
    EXPECT_LE(rig.session.protocolCounters().decoder.resyncs, 2u);
    EXPECT_TRUE(rig.session.locked());
    // Everything from three fields after the fault on arrives.
    const Instant settled = rig.device.fieldInstant(123) + rig.period() / 2;
    std::size_t late = 0;
    for (const auto& r : rig.sent) late += r.measured >= settled && rig.due(r) ? 1 : 0;
    std::size_t got = 0;
    for (const auto& s : rig.samples) got += s.timing.firstByte >= settled ? 1 : 0;
    EXPECT_EQ(got, late);
  }
}

TEST_P(EyePair, SilenceFiresTheWatchdogAndLosesNothingThatWasSent) {
  Rig rig(GetParam(), {}, SessionConfig{.watchdogTimeout = 400ms});
  rig.sched.runUntil(kTimeZero + 2s);
  device::Fault silence = device::Fault::of(device::fault::kSilence);
  silence.duration = 1s;
  ASSERT_TRUE(rig.device.inject(silence));
  rig.sched.runUntil(kTimeZero + 4s);
  EXPECT_EQ(rig.recordsLost(), 0u);
  EXPECT_EQ(rig.device.counters().fieldsSilenced, 60u);
  // Last record before the silence at ~2 s; fires at +0.4 and +0.8 s.
  EXPECT_EQ(rig.session.counters().watchdogExpiries, 2u);
  EXPECT_EQ(rig.count(EventCode::WatchdogFired), 2u);
  if (GetParam() == EyeProtocol::Iscan) {
    EXPECT_EQ(rig.device.counters().startCommands, 3u);  // start + two re-sends
  }
}

TEST(EyePairIscan, TheWatchdogRestartsATrackerWhoseOutputWasSwitchedOff) {
  Rig rig(EyeProtocol::Iscan, {}, SessionConfig{.watchdogTimeout = 250ms});
  rig.sched.runUntil(kTimeZero + 2s);
  ASSERT_TRUE(rig.device.inject(device::Fault::of(kSilenceUntilStart)));
  rig.sched.runUntil(kTimeZero + 4s);
  EXPECT_EQ(rig.session.counters().watchdogExpiries, 1u);
  EXPECT_TRUE(rig.device.outputOn());
  // Recovery bound: watchdog timeout + one field to the next field + one
  // field for the hunt's confirmation + the record's own line time.
  Instant lastBefore{};
  for (const auto& s : rig.samples) {
    if (s.timing.firstByte < kTimeZero + 2s + rig.period()) lastBefore = s.timing.decoded;
  }
  const EyeSample* after = rig.firstSampleFrom(kTimeZero + 2s + rig.period());
  ASSERT_TRUE(after);
  EXPECT_LE(after->timing.decoded - lastBefore, 250ms + 3 * rig.period());
  EXPECT_EQ(rig.recordsLost(), 0u);
}

// --- wire faults (SimWire's FaultInjector) --------------------------------------------

TEST_P(EyePair, WireFaultsCostAtMostTheRecordsTheyHit) {
  struct Case {
    link::FaultKind kind;
    std::uint64_t atByte;
    std::size_t maxLost;
    std::uint8_t flipMask = 0x01;
    std::uint32_t count = 1;
  };
  const std::size_t len = GetParam() == EyeProtocol::Iscan ? 10 : 12;
  const std::vector<Case> cases{
      {link::FaultKind::DropBytes, 50 * len + 5, 1},
      {link::FaultKind::DropBytes, 50 * len, 1, 0x01, 3},  // a header and two more
      {link::FaultKind::FlipBits, 50 * len, 1, 0x10},      // the header: framing lost
      {link::FaultKind::InsertGarbage, 50 * len + 3, 2, 0x01, 4},
      {link::FaultKind::Truncate, 50 * len + 4, 1},
  };
  for (const Case& c : cases) {
    Rig rig(GetParam());
    link::Fault f;
    f.kind = c.kind;
    f.atByte = c.atByte;
    f.flipMask = c.flipMask;
    f.count = c.count;
    rig.wire.addFault(f);
    rig.sched.runUntil(kTimeZero + 3s);
    SCOPED_TRACE(std::string(link::faultKindName(c.kind)) + " at " + std::to_string(c.atByte));
    ASSERT_EQ(rig.wire.firedFaults().size(), 1u);
    EXPECT_LE(rig.recordsLost(), c.maxLost);
    EXPECT_GE(rig.recordsLost(), 1u);
    EXPECT_TRUE(rig.session.locked());
    EXPECT_EQ(rig.session.counters().watchdogExpiries, 0u);
  }
}

TEST_P(EyePair, AFlippedDataBitIsDeliveredWrongBecauseNothingCanTell) {
  // §6 pitfall 15: no checksum in either protocol.
  Rig rig(GetParam());
  link::Fault f;
  f.kind = link::FaultKind::FlipBits;
  f.atByte = GetParam() == EyeProtocol::Iscan ? 10 * 50 + 2 : 12 * 50 + 4;
  f.flipMask = 0x04;
  rig.wire.addFault(f);
  rig.sched.runUntil(kTimeZero + 2s + 5ms);
  EXPECT_EQ(rig.samples.size(), rig.sent.size());
  EXPECT_EQ(rig.recordsLost(), 1u);  // one record differs from what was sent
  EXPECT_EQ(rig.session.protocolCounters().decoder.resyncs, 0u);
}

TEST_P(EyePair, AStalledLineQueuesBrieflyThenSkipsFieldsAndNeverBursts) {
  for (Duration stall : {Duration(100ms), Duration(1s)}) {
    Rig rig(GetParam());
    link::Fault f;
    f.kind = link::FaultKind::Stall;
    f.atInstant = kTimeZero + 1s;
    f.stall = stall;
    rig.wire.addFault(f);
    rig.sched.runUntil(kTimeZero + 4s);
    SCOPED_TRACE(formatDuration(stall));
    EXPECT_EQ(rig.recordsLost(), 0u);
    EXPECT_EQ(rig.device.counters().fieldsSkippedLineBusy, 0u);
    const std::uint64_t skipped = rig.device.counters().fieldsSkippedBacklog;
    if (stall < kMaxOutputLag) {
      EXPECT_EQ(skipped, 0u);  // records queue behind the stall
    } else {
      // Fields whose output would lag the field clock by more than
      // kMaxOutputLag: from the stall until 250 ms before it ends.
      const double expected = toSeconds(stall - kMaxOutputLag) * 60.0;
      EXPECT_NEAR(static_cast<double>(skipped), expected, 2.0);
    }
    if (GetParam() == EyeProtocol::Asl) {
      EXPECT_EQ(rig.session.protocolCounters().framesMissed, skipped);
    }
    // Never faster than the wire: consecutive records start at least one
    // record's line time apart, also while the queue drains.
    const Duration recordTime =
        rig.device.lineSettings().charactersEnd(
            kTimeZero, static_cast<std::int64_t>(rig.device.recordLength())) -
        kTimeZero;
    for (std::size_t i = 1; i < rig.samples.size(); ++i) {
      ASSERT_GE(rig.samples[i].timing.firstByte - rig.samples[i - 1].timing.firstByte, recordTime);
    }
  }
}

TEST_P(EyePair, RandomLineNoiseOverAMinuteIsSurvived) {
  Rig rig(GetParam());
  link::RandomFaults noise;
  noise.seed = 99;
  noise.dropProbability = 0.001;
  noise.flipProbability = 0.001;
  noise.insertProbability = 0.001;
  rig.wire.setRandomFaults(noise);
  rig.sched.runUntil(kTimeZero + 60s);
  const auto c = rig.session.protocolCounters();
  const link::LineStats line = rig.wire.stats(link::Direction::DeviceToHost);
  const std::size_t hits = line.faultDropped + line.faultFlipped + line.faultInserted;
  SCOPED_TRACE(std::to_string(hits) + " faults");
  EXPECT_GT(hits, 10u);
  // Each fault costs at most the two records around it.
  EXPECT_LE(rig.recordsLost(), 2 * hits);
  EXPECT_GE(rig.samples.size() + 2 * hits, rig.sent.size());
  // Every byte is in a record or discarded, but for one record's worth pending.
  const std::uint64_t accounted =
      c.decoder.records * rig.device.recordLength() + c.decoder.bytesDiscarded;
  EXPECT_LE(accounted, c.decoder.bytesFed);
  EXPECT_LE(c.decoder.bytesFed - accounted, rig.device.recordLength() + 2);
  EXPECT_EQ(c.watchdogExpiries, 0u);
}

TEST_P(EyePair, AHangUpIsReported) {
  Rig rig(GetParam());
  link::Fault f;
  f.kind = link::FaultKind::HangUp;
  f.atInstant = kTimeZero + 1s;
  rig.wire.addFault(f);
  rig.sched.runUntil(kTimeZero + 3s);
  EXPECT_EQ(rig.count(EventCode::HungUp), 1u);
  EXPECT_FALSE(rig.session.started());
  EXPECT_EQ(rig.session.counters().watchdogExpiries, 0u);
}

TEST_P(EyePair, ABaudMismatchYieldsNoRecordsUntilTheHostMatches) {
  EyeDeviceConfig d;
  d.line = serial8N1(9600);  // the tracker's DIP switches
  SessionConfig s;
  s.line = serial8N1(GetParam() == EyeProtocol::Iscan ? 115200 : 57600);  // the driver's guess
  Rig rig(GetParam(), d, s);
  rig.sched.runUntil(kTimeZero + 2s);
  EXPECT_LE(rig.samples.size(), 2u);  // garble can frame by chance, rarely
  if (GetParam() == EyeProtocol::Iscan) {
    // The start byte is garbled too: the tracker never started, the
    // watchdog keeps trying.
    EXPECT_EQ(rig.device.counters().recordsSent, 0u);
    EXPECT_GE(rig.session.counters().watchdogExpiries, 3u);
  } else {
    EXPECT_GT(rig.wire.host().counters().framingErrors, 0u);
  }
  ASSERT_TRUE(rig.wire.host().setLineSettings(serial8N1(9600)));
  const std::size_t before = rig.samples.size();
  rig.sched.runUntil(kTimeZero + 5s);  // ISCAN: the next watchdog start gets through
  EXPECT_GT(rig.samples.size(), before + 100);
}

}  // namespace
}  // namespace director::eye
