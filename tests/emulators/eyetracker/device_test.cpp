// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated eye tracker alone, over SimWire in virtual time, with the host side driven
///        by hand: silent until started, start/stop bytes of both variants, one record per field
///        at the exact field instants (§4), markers (§2.2), the line never overrun, ASL streaming
///        (§3, §4), and each device fault.
#include "emulators/eyetracker/device.hpp"
#include "core/device/fault_schedule.hpp"
#include "emulators/eyetracker/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"

namespace director::eye {
namespace {

device::Fault timed(std::string_view kind, Duration d) {
  device::Fault f = device::Fault::of(kind);
  f.duration = d;
  return f;
}

device::Fault counted(std::string_view kind, std::uint32_t n) {
  device::Fault f = device::Fault::of(kind);
  f.count = n;
  return f;
}

using bytes::Bytes;
using link::serial8N1;

/// pupil H moves 10 px per second so every field's record differs.
EyeReading movingReading(Instant t) {
  const double s = toSeconds(t);
  return EyeReading{200.0 + 10.0 * s, 120.5, 250.0, 118.0, 40.0, true};
}

class EyeDeviceTest : public ::testing::Test {
 protected:
  void build(EyeDeviceConfig config, Executor* deviceExecutor = nullptr) {
    const link::LineSettings line = config.line.value_or(defaultLineSettings(config.protocol));
    link::SimWireConfig c;
    c.name = "eye";
    c.device = line;
    c.host = line;
    wire = std::make_unique<link::SimWire>(sched, c);
    wire->host().onReceive([this](std::span<const std::uint8_t> b, Instant at) {
      for (auto x : b) {
        hostGot.push_back(x);
        hostGotAt.push_back(at);
      }
    });
    device = std::make_unique<EyeDevice>(deviceExecutor ? *deviceExecutor : sched, wire->device(),
                                         source, config);
    device->onRecordSent([this](const SentRecord& r) { sent.push_back(r); });
    ASSERT_TRUE(device->powerOn());
  }
  void hostWrites(Bytes b) { wire->host().write(b); }

  VirtualScheduler sched;
  FunctionEyeSource source{movingReading};
  std::unique_ptr<link::SimWire> wire;
  std::unique_ptr<EyeDevice> device;
  Bytes hostGot;
  std::vector<Instant> hostGotAt;
  std::vector<SentRecord> sent;
};

TEST_F(EyeDeviceTest, IscanIsSilentUntilStartedThenSendsOneRecordPerField) {
  build({});
  sched.runUntil(kTimeZero + 1s - 1ns);
  EXPECT_TRUE(hostGot.empty());  // §4: stopped (silent) at power-on
  EXPECT_EQ(device->counters().fields, 60u);
  EXPECT_FALSE(device->outputOn());

  hostWrites({0x84});  // §2.5 start, arriving just after field 60
  sched.runUntil(kTimeZero + 2s - 1ns);
  EXPECT_TRUE(device->outputOn());
  ASSERT_EQ(sent.size(), 59u);  // fields 61..119
  const link::LineSettings line = serial8N1(115200);
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const std::int64_t k = 61 + static_cast<std::int64_t>(i);
    EXPECT_EQ(sent[i].field, k);
    EXPECT_EQ(sent[i].measured, nthTick(kTimeZero, k, 1'000'000'000, 60));
    EXPECT_EQ(sent[i].bytes, encodeIscanPacket(std::get<IscanPacket>(sent[i].record)));
    EXPECT_FALSE(sent[i].damaged);
    // Written whole at the field instant, paced at the baud by the line.
    EXPECT_EQ(hostGotAt[i * 10], line.charactersEnd(sent[i].measured, 1));
    EXPECT_EQ(hostGotAt[i * 10 + 9], line.charactersEnd(sent[i].measured, 10));
  }
  EXPECT_EQ(hostGot.size(), 590u);
  // The record holds the reading of its field, x10 (§2.3).
  const auto& p = std::get<IscanPacket>(sent[0].record);
  EXPECT_EQ(p.words[0],
            iscanWordFromValue(IscanParameter::PupilH, movingReading(sent[0].measured).pupilH));
  EXPECT_EQ(p.words[1], 1205);
  EXPECT_EQ(p.words[2], 2500);
  EXPECT_EQ(p.words[3], 1180);

  hostWrites({0x88});  // §2.5 stop, arriving just after field 120
  sched.runUntil(kTimeZero + 3s);
  EXPECT_EQ(sent.size(), 60u);
  EXPECT_EQ(device->counters().startCommands, 1u);
  EXPECT_EQ(device->counters().stopCommands, 1u);
}

TEST_F(EyeDeviceTest, BothStartStopVariantsAreAccepted) {
  build({});
  hostWrites({0x80});  // §4: also accept 0x80 / 0x81
  sched.runUntil(kTimeZero + 100ms);
  const std::size_t afterStart = sent.size();
  EXPECT_GT(afterStart, 4u);
  hostWrites({0x81});
  sched.runUntil(kTimeZero + 300ms);
  EXPECT_LE(sent.size(), afterStart + 1);
  EXPECT_FALSE(device->outputOn());
}

TEST_F(EyeDeviceTest, MarkersWhileTrackingFillSerIn0AndUnknownCommandsAreIgnored) {
  EyeDeviceConfig config;
  config.layout = *IscanLayout::parse("pupil_h,pupil_v,serin0", nullptr);
  build(config);
  hostWrites({0x11});  // while stopped: §2.2 only records markers while tracking
  sched.runUntil(kTimeZero + 20ms);
  hostWrites({0x84, 0x90, 0xFF});
  sched.runUntil(kTimeZero + 50ms);
  hostWrites({0x2A});
  sched.runUntil(kTimeZero + 100ms);
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(std::get<IscanPacket>(sent.front().record).words[2], 0);
  EXPECT_EQ(std::get<IscanPacket>(sent.back().record).words[2], 0x2A);
  EXPECT_EQ(device->lastMarker(), 0x2A);
  EXPECT_EQ(device->counters().markers, 1u);
  EXPECT_EQ(device->counters().markersIgnored, 1u);
  EXPECT_EQ(device->counters().unknownBytes, 2u);
  EXPECT_TRUE(device->outputOn());
}

TEST_F(EyeDeviceTest, EveryRateRunsOnExactFieldInstants) {
  for (double rate : kEyeRatesHz) {
    SCOPED_TRACE(rate);
    sent.clear();
    sched.runUntil(kTimeZero);  // fresh device each time; clock keeps running
    EyeDeviceConfig config;
    config.protocol = EyeProtocol::Asl;  // streams without a start byte
    config.rateHz = rate;
    const Instant start = sched.now();
    build(config);
    sched.runUntil(start + 10s - 1ns);
    const auto expected = static_cast<std::size_t>(std::ceil(rate * 10.0 - 1e-9));
    ASSERT_EQ(sent.size(), expected);
    const auto milliHz = static_cast<std::int64_t>(std::llround(rate * 1000));
    for (std::size_t i = 0; i < sent.size(); i += 97) {
      EXPECT_EQ(sent[i].measured,
                nthTick(start, static_cast<std::int64_t>(i), 1'000'000'000'000LL, milliHz));
    }
    device.reset();
  }
}

TEST_F(EyeDeviceTest, AslStreamsFromPowerOnWithAFrameCounterPerField) {
  EyeDeviceConfig config;
  config.protocol = EyeProtocol::Asl;
  build(config);
  EXPECT_EQ(wire->device().lineSettings(), serial8N1(57600));  // §3.1
  sched.runUntil(kTimeZero + 1s - 1ns);
  ASSERT_EQ(sent.size(), 60u);
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const auto& r = std::get<AslRecord>(sent[i].record);
    EXPECT_EQ(r.frame, i);  // §4: +1 per sample
    EXPECT_EQ(sent[i].bytes, encodeAslRecord(r));
  }
  const auto& r = std::get<AslRecord>(sent[0].record);
  EXPECT_EQ(r.pupil, 400);   // 40 px x 10 counts per px (our scale)
  EXPECT_EQ(r.horz, -500);   // (200 - 250) px x 10
  EXPECT_EQ(r.vert, 25);     // (120.5 - 118) px x 10
  hostWrites({0x84, 0x88});  // the ASL stream takes no host bytes (§3.1)
  sched.runUntil(kTimeZero + 2s - 1ns);
  EXPECT_EQ(sent.size(), 120u);
  EXPECT_EQ(device->counters().unknownBytes, 2u);
}

TEST_F(EyeDeviceTest, NeverFasterThanTheWireSkipsFieldsItCannotSend) {
  // §2.6 arithmetic: 10 bytes at 9600 8N1 take 10.4 ms, a 240 Hz field
  // 4.17 ms. The line carries what it can; the model keeps one record
  // waiting at most and skips the fields beyond that.
  EyeDeviceConfig config;
  config.rateHz = 240;
  config.line = serial8N1(9600);
  build(config);
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 1s - 1ns);
  const auto& c = device->counters();
  EXPECT_EQ(c.recordsSent + c.fieldsSkippedLineBusy + 1, c.fields);  // field 0 preceded the start
  // The line is the limit: 1 s carries 96 records of 10 bytes at 9600 8N1.
  EXPECT_GE(c.recordsSent, 95u);
  EXPECT_LE(c.recordsSent, 97u);
  EXPECT_GT(c.fieldsSkippedLineBusy, 130u);
  device->powerOff();
  sched.runFor(30ms);
  ASSERT_EQ(hostGot.size(), 10 * sent.size());
  const link::LineSettings line = serial8N1(9600);
  const Duration packetTime = line.charactersEnd(kTimeZero, 10) - kTimeZero;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const Instant first = hostGotAt[10 * i];
    // Never faster than the wire, and never more than one record behind.
    if (i > 0) {
      EXPECT_GE(first - hostGotAt[10 * i - 1], line.characterTime());
    }
    EXPECT_LE(first - sent[i].measured, 2 * packetTime + line.characterTime()) << i;
  }
}

/// Virtual time with a runner that is blocked during [from, to): tasks due
/// then run at `to`, back to back, as on a loaded real-time machine.
class BlockedExecutor final : public Executor {
 public:
  BlockedExecutor(VirtualScheduler& inner, Instant from, Instant to)
      : inner_(inner), from_(from), to_(to) {}
  Instant now() const override { return inner_.now(); }
  TimerId scheduleAt(Instant deadline, Task task) override {
    if (deadline >= from_ && deadline < to_) deadline = to_;
    return inner_.scheduleAt(deadline, std::move(task));
  }
  bool cancel(TimerId id) override { return inner_.cancel(id); }

 private:
  VirtualScheduler& inner_;
  Instant from_;
  Instant to_;
};

TEST_F(EyeDeviceTest, ALateRunnerCostsNoRecord) {
  // Fields 60..62 are due while the runner is blocked; they run at 1.05 s
  // together with field 63. The line can carry the rate, so every record
  // goes out, queued back to back at the baud (never faster).
  BlockedExecutor late(sched, kTimeZero + 1s, kTimeZero + 1050ms);
  build({}, &late);
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 2s);
  EXPECT_EQ(device->counters().fieldsSkippedLineBusy, 0u);
  EXPECT_EQ(device->counters().fieldsSkippedBacklog, 0u);
  EXPECT_EQ(sent.size(), 120u);  // fields 1..120
  for (std::size_t i = 1; i < sent.size(); ++i) EXPECT_EQ(sent[i].field, sent[i - 1].field + 1);
  const link::LineSettings line = serial8N1(115200);
  for (std::size_t i = 1; i < hostGotAt.size(); ++i) {
    EXPECT_GE(hostGotAt[i] - hostGotAt[i - 1], line.characterTime());
  }
  device.reset();  // its timers live on `late`
}

TEST_F(EyeDeviceTest, LossOfTrackSendsAllZeroWordsForItsDuration) {
  build({});
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 100ms);
  ASSERT_TRUE(device->inject(timed(kBlink, 200ms)));
  sched.runUntil(kTimeZero + 600ms);
  int lost = 0;
  for (const auto& r : sent) {
    const auto& p = std::get<IscanPacket>(r.record);
    const bool zero = p.words[0] == 0 && p.words[1] == 0 && p.words[2] == 0 && p.words[3] == 0;
    EXPECT_EQ(zero, !r.reading.tracking);
    lost += zero ? 1 : 0;
  }
  EXPECT_EQ(lost, 12);  // 200 ms at 60 Hz
  EXPECT_EQ(device->counters().lossOfTrackRecords, 12u);
}

TEST_F(EyeDeviceTest, RecordFaultsDamageExactlyTheNextRecord) {
  build({});
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 50ms);
  auto sendWith = [&](const device::Fault& f) -> SentRecord {
    EXPECT_TRUE(device->inject(f));
    const std::size_t before = sent.size();
    sched.runFor(20ms);
    if (sent.size() <= before) {
      ADD_FAILURE() << "no record after " << f.describe();
      return {};
    }
    return sent[before];
  };
  const SentRecord garbage = sendWith(counted(device::fault::kGarbage, 5));
  EXPECT_TRUE(garbage.damaged);
  ASSERT_EQ(garbage.bytes.size(), 15u);
  EXPECT_EQ(Bytes(garbage.bytes.begin() + 5, garbage.bytes.end()),
            encodeIscanPacket(std::get<IscanPacket>(garbage.record)));

  device::Fault lose = device::Fault::of(device::fault::kLoseByte);
  lose.index = 3;
  const SentRecord lost = sendWith(lose);
  Bytes clean = encodeIscanPacket(std::get<IscanPacket>(lost.record));
  clean.erase(clean.begin() + 3);
  EXPECT_EQ(lost.bytes, clean);

  const SentRecord cut = sendWith(counted(device::fault::kTruncate, 4));
  const Bytes whole = encodeIscanPacket(std::get<IscanPacket>(cut.record));
  EXPECT_EQ(cut.bytes, Bytes(whole.begin(), whole.begin() + 4));
  const SentRecord half = sendWith(device::Fault::of(device::fault::kTruncate));
  EXPECT_EQ(half.bytes.size(), 5u);

  const std::size_t before = sent.size();
  sched.runFor(50ms);
  for (std::size_t i = before; i < sent.size(); ++i) EXPECT_FALSE(sent[i].damaged);
  EXPECT_EQ(device->counters().faultsApplied, 4u);
}

TEST_F(EyeDeviceTest, SilenceForADurationAndUntilStart) {
  build({});
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 100ms);
  ASSERT_TRUE(device->inject(timed(device::fault::kSilence, 500ms)));
  const std::size_t before = sent.size();
  sched.runUntil(kTimeZero + 600ms);
  EXPECT_EQ(sent.size(), before);
  sched.runUntil(kTimeZero + 700ms);
  EXPECT_EQ(device->counters().fieldsSilenced, 30u);  // fields 7..36: 116.7 .. 600 ms
  EXPECT_GT(sent.size(), before);

  ASSERT_TRUE(device->inject(device::Fault::of(kSilenceUntilStart)));
  sched.runUntil(kTimeZero + 710ms);
  const std::size_t silent = sent.size();
  sched.runUntil(kTimeZero + 2s);
  EXPECT_EQ(sent.size(), silent);
  EXPECT_FALSE(device->outputOn());
  hostWrites({0x84});
  sched.runUntil(kTimeZero + 2100ms);
  EXPECT_GT(sent.size(), silent);
}

TEST_F(EyeDeviceTest, FaultsAtAFutureInstantWaitForIt) {
  build({});
  hostWrites({0x84});
  device::FaultSchedule schedule(sched, [&](const device::Fault& f) { return device->inject(f); });
  device::Fault blink = timed(kBlink, 100ms);
  blink.at = 500ms;
  schedule.add(blink, kTimeZero);
  sched.runUntil(kTimeZero + 1s);
  EXPECT_EQ(schedule.fired(), 1u);
  EXPECT_TRUE(schedule.status());
  for (const auto& r : sent) {
    const bool inBlink = r.measured >= kTimeZero + 500ms && r.measured < kTimeZero + 600ms;
    EXPECT_EQ(r.reading.tracking, !inBlink) << formatInstant(r.measured);
  }
}

TEST_F(EyeDeviceTest, FaultsTheProtocolCannotHaveAreRefused) {
  EyeDeviceConfig config;
  config.protocol = EyeProtocol::Asl;
  build(config);
  EXPECT_EQ(device->inject(device::Fault::of(kSilenceUntilStart)).code(), Errc::InvalidArgument);
  EXPECT_FALSE(device->inject(device::Fault::of(kBlink)));  // no duration
  EXPECT_FALSE(device->inject(device::Fault::of(device::fault::kReset)));  // not an eye fault
}

TEST(EyeDeviceConfigTest, ValidationNamesTheProblem) {
  EXPECT_TRUE(EyeDevice::validate({}));
  EyeDeviceConfig bad;
  bad.rateHz = 100;
  EXPECT_NE(EyeDevice::validate(bad).reason().find("59.94, 60, 120 or 240"), std::string::npos);
  bad = {};
  bad.line = serial8N1(12345);
  EXPECT_FALSE(EyeDevice::validate(bad));
  bad = {};
  bad.aslCountsPerPixel = 0;
  EXPECT_FALSE(EyeDevice::validate(bad));
}

TEST(EyeDeviceFaultParse, TheCommandLineForms) {
  std::string error;
  auto f = device::parseFault("blink@5s:for=200ms", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, kBlink);
  EXPECT_EQ(f->duration, 200ms);
  EXPECT_EQ(f->at, 5s);
  f = device::parseFault("garbage@250ms:count=12", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->count, 12u);
  EXPECT_EQ(f->at, 250ms);
  EXPECT_EQ(device::parseFault("lost-byte@1:index=7", faultKinds(), &error)->index, 7u);
  EXPECT_FALSE(device::parseFault("lost-byte@1", faultKinds(), &error)->index);
  EXPECT_EQ(device::parseFault("truncate@1:count=3", faultKinds(), &error)->count, 3u);
  EXPECT_TRUE(device::parseFault("silence-until-start@2", faultKinds(), &error));
  EXPECT_EQ(device::parseFault("silence@0:for=2s", faultKinds(), &error)->duration, 2s);

  EXPECT_FALSE(device::parseFault("sneeze@1", faultKinds(), &error));
  EXPECT_NE(error.find("unknown kind"), std::string::npos);
  EXPECT_FALSE(device::parseFault("silence", faultKinds(), &error));
  EXPECT_FALSE(device::parseFault("blink@1:for=soon", faultKinds(), &error));
  EXPECT_FALSE(device::parseFault("blink@later", faultKinds(), &error));
  EXPECT_NE(error.find("blink@later"), std::string::npos);
  EXPECT_FALSE(device::parseFault("blink@1:count=3", faultKinds(), &error));
  EXPECT_NE(error.find("takes no count"), std::string::npos);
}

}  // namespace
}  // namespace director::eye
