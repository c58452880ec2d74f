// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 2: the driver session against the device model over SimWire in virtual time, for
///        every configuration, both data modes and every fault: the driver initialises, delivers
///        each bird's pose, recovers within the documented bound and counts what it lost.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/drivers/flock_of_birds/pair_support.hpp"
#include "emulators/flock_of_birds/faults.hpp"

namespace director::fob {
namespace {

using testing::Pair;
using testing::PairOptions;
using testing::poseFor;

struct Case {
  std::string name;
  PairOptions options;
};

std::vector<Case> configurations() {
  auto make = [](std::string name, Configuration c, int birds, bool erc, DataMode mode,
                 bool rts = true) {
    PairOptions o;
    o.configuration = c;
    o.birds = birds;
    o.erc = erc;
    o.mode = mode;
    o.modemLines = rts;
    return Case{std::move(name), o};
  };
  using C = Configuration;
  using M = DataMode;
  return {
      make("StandaloneStream", C::Standalone, 1, false, M::Stream),
      make("StandalonePoint", C::Standalone, 1, false, M::Point),
      make("FlockOnePortStream", C::FlockOnePort, 4, false, M::Stream),
      make("FlockOnePortPoint", C::FlockOnePort, 4, false, M::Point),
      make("FlockOnePortErcStream", C::FlockOnePort, 4, true, M::Stream),
      make("FlockOnePortErcPoint", C::FlockOnePort, 4, true, M::Point),
      make("FlockPortPerBirdStream", C::FlockPortPerBird, 4, false, M::Stream),
      make("FlockPortPerBirdPoint", C::FlockPortPerBird, 4, false, M::Point),
      make("FlockPortPerBirdErcStream", C::FlockPortPerBird, 4, true, M::Stream),
      make("StandaloneNoRtsStream", C::Standalone, 1, false, M::Stream, false),
      make("FlockOnePortNoRtsStream", C::FlockOnePort, 4, false, M::Stream, false),
      make("FlockPortPerBirdNoRtsPoint", C::FlockPortPerBird, 4, false, M::Point, false),
  };
}

class FobPair : public ::testing::TestWithParam<Case> {};

TEST_P(FobPair, InitialisesAndDeliversEveryBirdsPoseAtTheRate) {
  Pair pair(GetParam().options);
  ASSERT_TRUE(pair.startAndRun()) << pair.eventLog();
  pair.sched.runFor(500ms);
  std::map<int, std::uint64_t> before;
  for (int a : pair.session->sensorAddresses()) before[a] = pair.tracks[a].count;
  pair.sched.runFor(5s);

  const auto addresses = pair.session->sensorAddresses();
  ASSERT_EQ(addresses.size(), static_cast<std::size_t>(GetParam().options.birds));
  const double fs = pair.session->positionFullScaleIn();
  EXPECT_EQ(fs, GetParam().options.erc ? 144.0 : 36.0);
  const double step = fs * 4 / 32768;
  for (int a : addresses) {
    SCOPED_TRACE("bird " + std::to_string(a));
    // 100 Hz: 500 records in 5 s, in both modes.
    const std::uint64_t n = pair.tracks[a].count - before[a];
    EXPECT_GE(n, 499u);
    EXPECT_LE(n, 501u);
    ASSERT_TRUE(pair.last.count(a));
    const Sample& s = pair.last[a];
    EXPECT_EQ(s.address, a);
    const emu::BirdReading truth = poseFor(a);
    ASSERT_TRUE(s.positionIn && s.angles);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR((*s.positionIn)[i], truth.positionIn[i], step);
      EXPECT_NEAR((*s.positionCm)[i], truth.positionIn[i] * 2.54, step * 2.54);
    }
    const Angles want = anglesFromRotation(truth.orientation);
    EXPECT_NEAR(s.angles->azimuthDeg, want.azimuthDeg, 0.03);
    EXPECT_NEAR(s.angles->elevationDeg, want.elevationDeg, 0.03);
    EXPECT_NEAR(s.angles->rollDeg, want.rollDeg, 0.03);
    // Sample timing: first and last byte of the record, decoded at once.
    const bool group = GetParam().options.configuration == Configuration::FlockOnePort;
    const auto length =
        static_cast<std::int64_t>(RecordShape{s.format, false, false, group}.length());
    const Duration span = link::serial8N1(115200).characterTime() * (length - 1);
    EXPECT_LE(std::abs((s.timing.lastByte - s.timing.firstByte - span).count()),
              length);  // 1 ns rounding per character
    EXPECT_EQ(s.timing.decoded, s.timing.lastByte);
  }
  const ProtocolCounters c = pair.session->protocolCounters();
  EXPECT_EQ(c.recordsLost, 0u);
  EXPECT_EQ(c.bytesDiscarded, 0u);
  EXPECT_EQ(c.resyncs, 0u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  EXPECT_EQ(c.stepFailures, 0u);
  EXPECT_EQ(c.deviceErrors, 0u) << pair.eventLog();
  EXPECT_EQ(c.initialisations, 1u);
  EXPECT_EQ(GetParam().options.modemLines ? c.hardwareResets : c.softwareResets, 1u);
  EXPECT_EQ(pair.device->counters().errorsRaised, 0u);
  EXPECT_EQ(pair.countEvents(EventCode::Identified), 1u);
  EXPECT_NEAR(pair.session->info().measurementRateHz, 100.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Configurations, FobPair, ::testing::ValuesIn(configurations()),
                         [](const auto& tc) { return tc.param.name; });

TEST(FobPairStop, StopLeavesStreamModeAndSleeps) {
  PairOptions o;
  Pair pair(o);
  ASSERT_TRUE(pair.startAndRun());
  pair.sched.runFor(1s);
  EXPECT_TRUE(pair.session->stop());
  pair.sched.runFor(100ms);
  const std::uint64_t n = pair.tracks[0].count;
  pair.sched.runFor(1s);
  EXPECT_EQ(pair.tracks[0].count, n);
  EXPECT_EQ(pair.session->protocolState(), SessionState::Stopped);
  EXPECT_TRUE(pair.device->status().sleeping);
}

TEST(FobPairStop, RestartResetsAndInitialisesAgain) {
  PairOptions o;
  o.configuration = Configuration::FlockPortPerBird;
  o.birds = 2;
  Pair pair(o);
  ASSERT_TRUE(pair.startAndRun());
  pair.session->restart("operator asked");
  EXPECT_EQ(pair.session->protocolState(), SessionState::Recovering);
  ASSERT_TRUE(pair.runUntilRunning(10s)) << pair.eventLog();
  const ProtocolCounters c = pair.session->protocolCounters();
  EXPECT_EQ(c.initialisations, 2u);
  EXPECT_EQ(c.hardwareResets, 2u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  EXPECT_EQ(pair.countEvents(EventCode::Recovered), 1u);
}

TEST(FobPairConfig, AMissingBirdIsReportedAndRetried) {
  PairOptions o;
  o.configuration = Configuration::FlockOnePort;
  o.birds = 4;
  o.configureSession = [](SessionConfig& c) { c.birds = 5; };
  Pair pair(o);
  EXPECT_FALSE(pair.startAndRun(8s));
  EXPECT_EQ(pair.session->protocolState(), SessionState::Recovering);
  EXPECT_GE(pair.session->protocolCounters().stepFailures, 2u);  // it keeps trying
  bool reported = false;
  for (const auto& e : pair.events) {
    reported |= is(e, EventCode::StepFailed) &&
                e.text.find("FBB address 5 is not accessible") != std::string::npos;
  }
  EXPECT_TRUE(reported) << pair.eventLog();
}

TEST(FobPairConfig, ValidateRejectsImpossibleConfigurations) {
  SessionConfig c;
  c.configuration = Configuration::Standalone;
  c.birds = 2;
  EXPECT_FALSE(validate(c, 1));
  c.configuration = Configuration::FlockPortPerBird;
  c.birds = 4;
  EXPECT_FALSE(validate(c, 1));
  EXPECT_TRUE(validate(c, 4));
  c.erc = true;
  EXPECT_TRUE(validate(c, 5));
  c.positionScale72 = true;
  EXPECT_FALSE(validate(c, 5));
  c = {};
  c.configuration = Configuration::FlockOnePort;
  c.birds = 15;
  EXPECT_FALSE(validate(c, 1));  // normal addressing: 14 units
  c.addressing = AddressingMode::Expanded;
  EXPECT_TRUE(validate(c, 1));
  c.measurementRateHz = 200;
  EXPECT_FALSE(validate(c, 1));
}

// --- formats, trailing bytes, conventions --------------------------------------------

TEST(FobPairFormats, MixedFormatsButtonMetalAndQuaternionConventions) {
  for (QuaternionConvention convention :
       {QuaternionConvention::MatrixQuaternion, QuaternionConvention::SensorOrientation}) {
    SCOPED_TRACE(std::string(quaternionConventionName(convention)));
    PairOptions o;
    o.configuration = Configuration::FlockOnePort;
    o.birds = 4;
    o.configureDevice = [convention](emu::FlockConfig& c) { c.quaternion = convention; };
    o.configureSession = [convention](SessionConfig& c) {
      c.formatByAddress = {{1, Format::Position},
                           {2, Format::PositionMatrix},
                           {3, Format::PositionQuaternion},
                           {4, Format::Quaternion}};
      c.buttonMode = true;
      c.metal = true;
      c.quaternionConvention = convention;
    };
    Pair pair(o);
    for (int a = 1; a <= 4; ++a) {
      emu::BirdReading r = poseFor(a);
      r.buttons = testing::kButtonValuesFor(a);
      r.metal = static_cast<std::uint8_t>(10 * a);
      pair.source.set(a, r);
    }
    ASSERT_TRUE(pair.startAndRun()) << pair.eventLog();
    pair.sched.runFor(1s);
    EXPECT_EQ(pair.session->counters().bytesDiscarded, 0u);
    for (int a = 1; a <= 4; ++a) {
      SCOPED_TRACE("bird " + std::to_string(a));
      const Sample& s = pair.last[a];
      EXPECT_EQ(s.format, pair.sessionConfig.formatByAddress.at(a));
      EXPECT_EQ(s.button, testing::kButtonValuesFor(a));
      EXPECT_EQ(s.metal, 10 * a);
      EXPECT_EQ(s.positionIn.has_value(), a != 4);
      const auto r = s.rotation();
      EXPECT_EQ(r.has_value(), a != 1);
      if (!r) continue;
      // The session reads the quaternion under the same convention the
      // device wrote it with: the orientation comes back (§5.4).
      const Matrix3 truth = poseFor(a).orientation;
      // Within the 14-bit quantisation of the words (4 / 32768 each).
      for (int k = 0; k < 9; ++k) EXPECT_NEAR((*r)[k], truth[k], 5e-4) << "element " << k;
    }
  }
}

// --- requests while running -------------------------------------------------------------

TEST(FobPairRequests, ReportRateMeasurementRateHemisphere) {
  PairOptions o;
  Pair pair(o);
  ASSERT_TRUE(pair.startAndRun());
  pair.session->setReportRate(2);
  pair.sched.runFor(500ms);
  ASSERT_EQ(pair.session->protocolState(), SessionState::Running);
  EXPECT_EQ(pair.session->info().recordPeriod, 20ms);
  std::uint64_t n = pair.tracks[0].count;
  pair.sched.runFor(2s);
  EXPECT_NEAR(static_cast<double>(pair.tracks[0].count - n), 100.0, 1.0);

  pair.session->setMeasurementRate(50.0);
  pair.sched.runFor(500ms);
  EXPECT_NEAR(pair.session->info().measurementRateHz, 50.0, 0.01);
  EXPECT_NEAR(toSeconds(pair.session->info().recordPeriod), 0.040, 1e-4);
  n = pair.tracks[0].count;
  pair.sched.runFor(2s);
  EXPECT_NEAR(static_cast<double>(pair.tracks[0].count - n), 50.0, 1.0);

  pair.session->setHemisphere(Hemisphere::Aft);
  pair.sched.runFor(500ms);
  ASSERT_TRUE(pair.last[0].positionIn);
  EXPECT_LT((*pair.last[0].positionIn)[0], 0.0);  // §5.5: mirrored into the aft hemisphere

  const std::size_t rates = pair.countEvents(EventCode::RateMeasured);
  pair.session->queryMeasurementRate();
  pair.sched.runFor(500ms);
  EXPECT_EQ(pair.countEvents(EventCode::RateMeasured), rates + 1);
  // Deliberate pauses are not losses.
  EXPECT_EQ(pair.session->counters().recordsLost, 0u);
  EXPECT_EQ(pair.session->counters().watchdogExpiries, 0u);
}

TEST(FobPairRequests, RequestsBeforeRunningWaitForIt) {
  PairOptions o;
  Pair pair(o);
  pair.session->setReportRate(8);
  ASSERT_TRUE(pair.startAndRun());
  pair.sched.runFor(1s);
  EXPECT_EQ(pair.session->info().recordPeriod, 80ms);
}

// --- faults ----------------------------------------------------------------------------

PairOptions flock4(DataMode mode = DataMode::Stream, bool rts = true) {
  PairOptions o;
  o.configuration = Configuration::FlockOnePort;
  o.birds = 4;
  o.mode = mode;
  o.modemLines = rts;
  return o;
}

class FobPairFaults : public ::testing::Test {
 protected:
  void startPair(PairOptions o) {
    pair = std::make_unique<Pair>(o);
    ASSERT_TRUE(pair->startAndRun()) << pair->eventLog();
    pair->sched.runFor(1s);
    pair->resetTracks();
  }
  void inject(const device::Fault& f) {
    ASSERT_TRUE(pair->device->inject(f));
    pair->sched.runFor(2s);
  }
  std::uint64_t missed(int address) {
    for (const auto& b : pair->session->birdCounters()) {
      if (b.address == address) return b.recordsLost;
    }
    return ~0ULL;
  }
  void expectEveryGapWithin(Duration bound) {
    for (int a : pair->session->sensorAddresses()) {
      EXPECT_LE(pair->tracks[a].maxGap, bound) << "bird " << a << "\n" << pair->eventLog();
    }
  }
  std::unique_ptr<Pair> pair;
};

// The session reads the same parameter table as the device: a master whose
// firmware lacks param 19 (§6.2 notes: 3.67) is not asked for it.
TEST(FobPairFirmware, AnOlderMasterIsNotAskedForTheParametersItLacks) {
  PairOptions o;
  o.configureDevice = [](emu::FlockConfig& c) { c.firmwareMinor = 50; };
  Pair pair(o);
  ASSERT_TRUE(pair.startAndRun()) << pair.eventLog();
  EXPECT_EQ(pair.session->info().firmwareMinor, 50);
  EXPECT_EQ(pair.device->counters().invalidCommands, 0u) << pair.eventLog();
  EXPECT_EQ(pair.device->counters().errorsRaised, 0u);
}

TEST_F(FobPairFaults, DropPhasingByteCostsOneRecordAndResyncs) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kLoseByte);
  f.bird = 3;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(missed(3), 1u);
  EXPECT_EQ(c.recordsLost, 1u);
  EXPECT_EQ(c.bytesDiscarded, 12u);  // the record without its phasing byte
  EXPECT_EQ(c.resyncs, 1u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  expectEveryGapWithin(pair->session->resyncBound());
}

TEST_F(FobPairFaults, GarbageBurstIsDiscardedWithoutLoss) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kGarbage);
  f.bird = 2;
  f.count = 20;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.recordsLost, 0u);
  EXPECT_GE(c.bytesDiscarded, 1u);
  EXPECT_LE(c.bytesDiscarded, 20u);
  EXPECT_EQ(c.resyncs, 1u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
}

TEST_F(FobPairFaults, TruncatedRecordCostsOneRecord) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kTruncate);
  f.bird = 2;
  f.count = 5;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(missed(2), 1u);
  EXPECT_EQ(c.recordsLost, 1u);
  EXPECT_EQ(c.truncatedRecords, 1u);
  EXPECT_EQ(c.bytesDiscarded, 5u);
  expectEveryGapWithin(pair->session->resyncBound());
}

TEST_F(FobPairFaults, AFlippedPhasingBitCostsOneRecord) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kFlip);
  f.bird = 2;
  f.index = 4;
  f.mask = 0x80;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(missed(2), 1u);
  EXPECT_EQ(c.bytesDiscarded, 13u);
  expectEveryGapWithin(pair->session->resyncBound());
}

TEST_F(FobPairFaults, AFlippedPayloadBitCannotBeDetected) {
  // §4.1: no checksum; a flipped data bit is a wrong value, not a loss.
  startPair(flock4());
  std::vector<Sample> bird2;
  pair->session->onSample([&](const Sample& s) {
    if (s.address == 2) bird2.push_back(s);
  });
  device::Fault f = device::Fault::of(device::fault::kFlip);
  f.bird = 2;
  f.index = 2;  // LS byte of Y
  f.mask = 0x01;
  inject(f);
  EXPECT_EQ(pair->session->counters().recordsLost, 0u);
  ASSERT_GT(bird2.size(), 100u);
  const std::int16_t truth = bird2.back().words.w[1];
  int odd = 0;
  for (const Sample& s : bird2) {
    if (s.words.w[1] != truth) {
      ++odd;
      EXPECT_EQ(std::abs(s.words.w[1] - truth), 4);  // bit 0 of the LS byte is word bit 2
    }
  }
  EXPECT_EQ(odd, 1);
}

TEST_F(FobPairFaults, AWarningIsReportedReadablyOnRequest) {
  startPair(flock4());
  device::Fault f = device::Fault::of(emu::kBirdError);
  f.bird = 2;
  f.code = error::kSensorSaturated;
  ASSERT_TRUE(pair->device->inject(f));
  pair->session->checkErrors();
  pair->sched.runFor(1s);
  bool reported = false;
  for (const auto& e : pair->events) {
    if (is(e, EventCode::DeviceError)) {
      EXPECT_EQ(e.count, error::kSensorSaturated);
      EXPECT_EQ(e.unit, 2);
      EXPECT_EQ(e.text, "bird 2: error 32: Sensor saturated at power-up (WARNING1)");
      reported = true;
    }
  }
  EXPECT_TRUE(reported) << pair->eventLog();
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
  EXPECT_EQ(pair->session->counters().recordsLost, 0u);
}

TEST_F(FobPairFaults, PeriodicErrorChecksFindAWarning) {
  PairOptions o = flock4();
  o.configureSession = [](SessionConfig& c) { c.errorCheckInterval = 1s; };
  startPair(o);
  device::Fault f = device::Fault::of(emu::kBirdError);
  f.bird = 4;
  f.code = error::kSensorSaturated;
  inject(f);
  EXPECT_EQ(pair->session->protocolCounters().deviceErrors, 1u) << pair->eventLog();
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
}

TEST_F(FobPairFaults, AFatalErrorIsReadThenTheFlockIsResetWithinTheBound) {
  startPair(flock4());
  device::Fault f = device::Fault::of(emu::kBirdError);
  f.code = 1;  // System RAM failure: FATAL, the flock stops
  ASSERT_TRUE(pair->device->inject(f));
  pair->sched.runFor(10s);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.watchdogExpiries, 1u);
  EXPECT_EQ(c.initialisations, 2u);
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
  EXPECT_EQ(pair->countEvents(EventCode::Recovered), 1u);
  bool fatalRead = false;
  for (const auto& e : pair->events)
    fatalRead |= is(e, EventCode::DeviceError) && e.count == 1;
  EXPECT_TRUE(fatalRead) << pair->eventLog();
  expectEveryGapWithin(pair->session->recoveryBound());
  // What was lost is counted: the gap in record periods.
  for (int a : pair->session->sensorAddresses()) {
    const double gapPeriods = toSeconds(pair->tracks[a].maxGap) / 0.010;
    EXPECT_NEAR(static_cast<double>(missed(a)), gapPeriods - 1, 1.0);
  }
}

TEST_F(FobPairFaults, ShortSilenceIsCountedWithoutAReset) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kSilence);
  f.duration = 100ms;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.watchdogExpiries, 0u);
  for (int a : pair->session->sensorAddresses()) {
    EXPECT_GE(missed(a), 9u);
    EXPECT_LE(missed(a), 11u);
  }
}

TEST_F(FobPairFaults, LongSilenceTriggersTheWatchdogAndAnRtsReset) {
  startPair(flock4());
  device::Fault f = device::Fault::of(device::fault::kSilence);
  f.duration = 5s;
  ASSERT_TRUE(pair->device->inject(f));
  pair->sched.runFor(8s);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.watchdogExpiries, 1u);
  EXPECT_EQ(c.hardwareResets, 2u);
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
  expectEveryGapWithin(pair->session->recoveryBound());
}

TEST_F(FobPairFaults, ResetMidStreamIsRecovered) {
  startPair(flock4());
  ASSERT_TRUE(pair->device->inject(device::Fault::of(device::fault::kReset)));
  pair->sched.runFor(8s);
  EXPECT_EQ(pair->session->counters().watchdogExpiries, 1u);
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
  expectEveryGapWithin(pair->session->recoveryBound());
}

TEST_F(FobPairFaults, SoftwarePathRecoversFromAResetWithoutRts) {
  startPair(flock4(DataMode::Stream, false));
  ASSERT_TRUE(pair->device->inject(device::Fault::of(device::fault::kReset)));
  pair->sched.runFor(8s);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.watchdogExpiries, 1u);
  EXPECT_EQ(c.softwareResets, 2u);
  EXPECT_EQ(c.hardwareResets, 0u);
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running);
  expectEveryGapWithin(pair->session->recoveryBound());
}

TEST_F(FobPairFaults, SoftwarePathRetriesUntilAHungFlockAnswers) {
  // Without RTS nothing can end a hang; the session keeps trying and is
  // running again as soon as the flock answers.
  startPair(flock4(DataMode::Stream, false));
  device::Fault f = device::Fault::of(device::fault::kSilence);
  f.duration = 4s;
  ASSERT_TRUE(pair->device->inject(f));
  pair->sched.runFor(15s);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_EQ(c.watchdogExpiries, 1u);
  EXPECT_GE(c.stepFailures, 1u);
  EXPECT_EQ(pair->session->protocolState(), SessionState::Running) << pair->eventLog();
  // Back within one retry cycle of the flock answering again.
  const Duration bound =
      4s + pair->session->recoveryBound() + pair->sessionConfig.timings.retryDelay;
  expectEveryGapWithin(bound);
}

TEST_F(FobPairFaults, PointModeCountsUnansweredRequests) {
  startPair(flock4(DataMode::Point));
  device::Fault f = device::Fault::of(device::fault::kSilence);
  f.duration = 150ms;
  inject(f);
  const ProtocolCounters c = pair->session->protocolCounters();
  EXPECT_GE(c.pointTimeouts, 1u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  for (int a : pair->session->sensorAddresses()) EXPECT_GE(missed(a), 1u);
}

TEST_F(FobPairFaults, RandomWireFaultsAreResynchronisedAndCounted) {
  startPair(flock4());
  link::RandomFaults r;
  r.seed = 77;
  r.dropProbability = 5e-4;
  r.flipProbability = 5e-4;
  r.insertProbability = 5e-4;
  pair->wires[0]->setRandomFaults(r);
  pair->sched.runFor(20s);
  const ProtocolCounters c = pair->session->protocolCounters();
  const link::LineStats line = pair->wires[0]->stats(link::Direction::DeviceToHost);
  const std::uint64_t fired = line.faultDropped + line.faultFlipped + line.faultInserted;
  ASSERT_GT(fired, 20u);
  EXPECT_GT(c.resyncs, 0u);
  EXPECT_GT(c.bytesDiscarded, 0u);
  EXPECT_GT(c.recordsLost, 0u);
  EXPECT_LE(c.recordsLost, 2 * fired);  // each fault costs at most the record it hit and one more
  EXPECT_EQ(c.watchdogExpiries, 0u);
  // Every record the device sent is either delivered or counted as missed,
  // give or take a few that a flip turned into a plausible record.
  for (int a : pair->session->sensorAddresses()) {
    const BirdCounters b = pair->session->birdCounters()[static_cast<std::size_t>(a - 1)];
    const auto sent = static_cast<double>(pair->device->recordsSent(a));
    EXPECT_NEAR(static_cast<double>(b.records + b.recordsLost), sent, 3.0) << "bird " << a;
  }
}

TEST_F(FobPairFaults, ALineTooSlowIsSeenAsMissedRecords) {
  // §4.5: four POSITION/MATRIX birds need 10 kB/s; 9600 baud carries 960 B/s.
  PairOptions o = flock4();
  o.baud = 9600;
  o.format = Format::PositionMatrix;
  startPair(o);
  pair->sched.runFor(10s);
  EXPECT_TRUE(pair->device->status().lineSaturated);
  const ProtocolCounters c = pair->session->protocolCounters();

  EXPECT_EQ(c.bytesDiscarded, 0u);  // whole sets only
  EXPECT_EQ(c.watchdogExpiries, 0u);
  for (int a : pair->session->sensorAddresses()) {
    const BirdCounters b = pair->session->birdCounters()[static_cast<std::size_t>(a - 1)];
    EXPECT_NEAR(static_cast<double>(b.records) / static_cast<double>(b.records + b.recordsLost),
                1.0 / 11, 0.01);
  }
}

// --- long run -----------------------------------------------------------------------------

TEST(FobPairLongRun, TenVirtualMinutesDeliverExactlyTheExpectedRecordsPerBird) {
  Pair pair(flock4());
  ASSERT_TRUE(pair.startAndRun());
  pair.sched.runFor(100ms);
  std::map<int, std::uint64_t> before;
  std::map<int, std::uint64_t> sentBefore;
  for (int a : pair.session->sensorAddresses()) {
    before[a] = pair.tracks[a].count;
    sentBefore[a] = pair.device->recordsSent(a);
  }
  pair.sched.runFor(std::chrono::minutes(10));
  for (int a : pair.session->sensorAddresses()) {
    // 100 Hz exactly (count 12125 on 40 MHz): 60 000 records in 600 s.
    EXPECT_EQ(pair.tracks[a].count - before[a], 60000u) << "bird " << a;
    EXPECT_EQ(pair.device->recordsSent(a) - sentBefore[a], 60000u) << "bird " << a;
  }
  const ProtocolCounters c = pair.session->protocolCounters();
  EXPECT_EQ(c.recordsLost, 0u);
  EXPECT_EQ(c.bytesDiscarded, 0u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
}

}  // namespace
}  // namespace director::fob
