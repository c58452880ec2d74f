// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock of Birds device model on its own, over SimWire in virtual time: the power-up
///        state (§1.5), every command's reply bytes (§3, §6), the error codes a host can provoke
///        (§7), modem lines (§1.1, §1.4), line pacing (§4.5) and each device fault.
#include "emulators/flock_of_birds/flock_device.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "emulators/flock_of_birds/faults.hpp"

namespace director::fob::emu {
namespace {

using bytes::Bytes;

Bytes hex(std::string_view text) {
  return bytes::fromHex(text).value();
}
std::string hexOf(const Bytes& b) {
  return bytes::toHex(b);
}

BirdReading pose10_2() {
  BirdReading r;
  r.positionIn = {10.0, -5.0, 3.5};
  r.orientation = rotationFromAngles({90.0, 0.0, -45.0});
  return r;
}

link::SimWireConfig wireFor(const link::LineSettings& line) {
  link::SimWireConfig c;
  c.name = "fob";
  c.device = line;
  c.host = line;
  c.hostReceiveBuffer = 1 << 20;
  return c;
}

/// One device on one SimWire, with a host that writes bytes and keeps
/// what comes back.
class Rig {
 public:
  explicit Rig(FlockConfig config)
      : wire(sched, wireFor(config.line)), device(sched, config, source) {
    source.set(0, pose10_2());
    for (int a = 1; a <= 30; ++a) source.set(a, pose10_2());
    EXPECT_TRUE(device.attach(wire.device()).isOk());
    wire.host().onReceive([this](std::span<const std::uint8_t> b, Instant at) {
      rx.insert(rx.end(), b.begin(), b.end());
      lastAt = at;
    });
  }

  /// Drops RTS (the wire starts with it high: the unit is held in reset)
  /// and waits for the boot.
  void powerOn() {
    EXPECT_TRUE(wire.host().setRts(false).isOk());
    sched.runFor(device.config().bootTime + 10ms);
  }

  Bytes exchange(const Bytes& out, Duration wait = 20ms) {
    rx.clear();
    wire.host().write(out);
    sched.runFor(wait);
    return rx;
  }
  Bytes send(const Command& c, Duration wait = 20ms) {
    return exchange(encodeCommand(c, device.config().addressing), wait);
  }
  Bytes examine(std::uint8_t p, std::optional<std::uint8_t> to = {}) {
    Command c = cmd::examine(p);
    if (to) c = c.to(*to);
    return send(c);
  }
  void autoConfig(int units) {
    send(cmd::autoConfig(static_cast<std::uint8_t>(units)), device.config().autoConfigBusy + 10ms);
  }

  VirtualScheduler sched;
  link::SimWire wire;
  StaticSource source;
  FlockDevice device;
  Bytes rx;
  Instant lastAt{};
};

// --- power-up (§1.5, §11.1) -----------------------------------------------------------

TEST(FobDevice, HeldInResetWhileRtsIsHigh) {
  Rig rig(FlockConfig::standalone());
  rig.sched.runFor(2s);
  EXPECT_TRUE(rig.exchange(hex("4F 01")).empty());
  EXPECT_GT(rig.device.counters().bytesIgnored, 0u);
  rig.powerOn();
  EXPECT_EQ(hexOf(rig.examine(param::kSoftwareRevision)), "03 43");
}

TEST(FobDevice, StandalonePowerUpStateAnswersEveryParameter) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  // §6.2 table, power-up values (§1.5); the EXAMINE reply lengths of every
  // parameter follow the table.
  const std::pair<std::uint8_t, std::string> expected[] = {
      {0, "08 11"},  // running, no sync, POSITION/ANGLES, POINT (§6.3 example 0x1108)
      {1, "03 43"},
      {2, "28 00"},
      {3, "00 00"},
      {4, "04 00"},
      {5, "8F 02 8F 02 8F 02 8F 02 8F 02 8F 02 8F 02"},
      {6, "5D 2F"},  // 12125
      {7, "00 64"},  // 100 Hz * 256
      {8, "00"},
      {9, "2C"},
      {10, "00"},
      {11, "00"},
      {12, "02 00 04 00 08 00 20 00 40 00 00 01 00 02"},
      {13, "33 73 33 73 33 73 33 73 33 73 33 73 33 73"},
      {14, "00"},
      {15, "36 44 46 4F 42 20 20 20 20 20"},  // "6DFOB     "
      {16, "00 00"},
      {17, "00"},
      {18, "00"},
      {19, "00"},
      {20, "3C"},
      {21, "00"},
      {22, "00 00"},
      {23, "00 00 00 00 00 00"},
      {24, "00 00 00 00 00 00"},
      {25, "E9 03"},
      {28, "00 00 20 00 00 00 00 00 0C 00"},
      {29, "01"},
      {32, "00 00"},
      {35, "00"},
      {36, "E1 00 00 00 00 00 00 00 00 00 00 00 00 00"},
      {50, "00 00 00 00 00"},
  };
  // Params 26 and 27 need firmware 3.71 (§6.2 notes); this bird runs 3.67.
  ASSERT_EQ(std::size(expected) + 2, parameters().size());
  for (const auto& [p, bytesHex] : expected) {
    const Bytes reply = rig.examine(p);
    EXPECT_EQ(hexOf(reply), bytesHex) << "param " << int(p);
    EXPECT_EQ(reply.size(), paramInfo(p)->replyLength(AddressingMode::Normal))
        << "param " << int(p);
  }
  EXPECT_EQ(rig.device.counters().errorsRaised, 0u);
}

// The parameter table's firmware limits (§6.2 notes) hold on the device:
// what a revision lacks is an invalid command (error 6), as the host
// session expects when it reads the same row.
TEST(FobDevice, ParametersNewerThanTheFirmwareAreInvalidCommands) {
  Rig old([] {
    FlockConfig c = FlockConfig::standalone();
    c.firmwareMinor = 40;  // 3.40: no params 17 and up but group mode (3.33)
    return c;
  }());
  old.powerOn();
  EXPECT_TRUE(old.examine(param::kAddressingMode).empty());
  EXPECT_EQ(hexOf(old.examine(param::kErrorCode)), "06");
  EXPECT_EQ(hexOf(old.examine(param::kGroupMode)), "00");
  EXPECT_EQ(old.device.counters().invalidCommands, 1u);
  EXPECT_FALSE(paramInfo(param::kAddressingMode)->availableOn(3, 40));
  Rig recent([] {
    FlockConfig c = FlockConfig::standalone();
    c.firmwareMinor = 71;
    return c;
  }());
  recent.powerOn();
  EXPECT_EQ(hexOf(recent.examine(param::kSensorSerial)), "D1 07");
  EXPECT_EQ(hexOf(recent.examine(param::kTransmitterSerial)), "B9 0B");
  EXPECT_EQ(recent.device.counters().errorsRaised, 0u);
}

TEST(FobDevice, PointGivesTheWorkedExampleRecord) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 00 20 00 00 00 70");  // §10.2
  rig.send(cmd::format(Format::Matrix));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 00 5F 52 5F 52 7F 3F 00 00 00 00 00 00 5F 52 20 2D");
  rig.send(cmd::format(Format::PositionQuaternion));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 67 29 28 11 28 11 18 56");  // (b)
  rig.send(cmd::changeWord(param::kPositionScaling, 1));
  rig.send(cmd::format(Format::Position));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "F1 08 47 7B 0E 03");  // 72 in full scale
}

TEST(FobDevice, QuaternionConventionIsAConfigurationFlag) {
  FlockConfig config = FlockConfig::standalone();
  config.quaternion = QuaternionConvention::SensorOrientation;
  Rig rig(config);
  rig.powerOn();
  rig.send(cmd::format(Format::PositionQuaternion));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 67 29 57 6E 57 6E 67 29");  // (a)
}

TEST(FobDevice, RecordReplyTimingIsTheWireTime) {
  Rig rig(FlockConfig::standalone(9600));
  rig.powerOn();
  const Instant sent = rig.sched.now();
  EXPECT_EQ(rig.send(cmd::point(), 100ms).size(), 12u);
  // The command byte (1.04 ms) then 12 bytes at 9600 8N1, back to back.
  const auto line = link::serial8N1(9600);
  EXPECT_EQ(rig.lastAt, line.charactersEnd(line.charactersEnd(sent, 1), 12));
}

// --- invalid commands and the errors a host can provoke (§7) -------------------------

TEST(FobDevice, InvalidCommandSetsErrorSixAndReadingClearsIt) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.exchange(hex("5B"));                                     // factory-only format code
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "08 31");  // B13 error detected
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "08 11");  // reading the status cleared it
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "06");
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "00");
  rig.exchange(hex("4F 1E"));     // EXAMINE 30: not a parameter
  rig.exchange(hex("50 01 03"));  // CHANGE of read-only param 1, then 0x03: not a command
  EXPECT_EQ(rig.device.counters().invalidCommands, 4u);
  rig.exchange(hex("50"));  // CHANGE without its data waits for it (§2.1)
  EXPECT_EQ(rig.device.counters().invalidCommands, 4u);
  EXPECT_EQ(rig.device.counters().errorsRaised, 4u);
}

TEST(FobDevice, ExpandedErrorCodeDrainsTheQueue) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.exchange(hex("5B"));
  rig.send(cmd::hemisphere(Hemisphere::Lower));
  rig.exchange(hex("4C 01 01"));  // not a hemisphere
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "06 00");
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "06 00");
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "00 00");
}

// §7 error 11: a host at another baud makes framing errors at the bird's
// UART, which the bird reports as "RS-232 receive overrun or framing error".
TEST(FobDevice, FramingErrorsAtItsUartRaiseErrorEleven) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  const link::LineSettings right = rig.device.config().line;
  ASSERT_TRUE(rig.wire.host().setLineSettings(link::serial8N1(right.baud / 12)).isOk());
  rig.exchange(hex("4F 0A 4F 0A"));
  ASSERT_GT(rig.wire.device().counters().framingErrors, 0u);
  ASSERT_TRUE(rig.wire.host().setLineSettings(right).isOk());
  std::vector<std::string> codes;
  for (int i = 0; i < 8; ++i) {
    const std::string code = hexOf(rig.examine(param::kExpandedErrorCode));
    if (code == "00 00") break;
    codes.push_back(code.substr(0, 2));
  }
  EXPECT_NE(std::find(codes.begin(), codes.end(), "0B"), codes.end()) << ::testing::PrintToString(codes);
}

TEST(FobDevice, StandaloneRefusesFbbCommands) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::autoConfig(1));
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "07");
  rig.send(cmd::fbbReset());
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "07");
}

TEST(FobDevice, FlockBeforeAutoConfigIsNotRunning) {
  Rig rig(FlockConfig::flock(4));
  rig.powerOn();
  // §11.5: not running, not initialised; data requests raise error 9.
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "28 81");  // master, no sync, sleep, POS/ANG
  EXPECT_TRUE(rig.send(cmd::point()).empty());
  EXPECT_TRUE(rig.send(cmd::stream(), 100ms).empty());
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "09");
  EXPECT_EQ(hexOf(rig.examine(param::kSystemStatus)), "80 80 80 80 00 00 00 00 00 00 00 00 00 00");
  // Slaves answer through the FBB before auto-configuration (VR Juggler
  // configures them first, §1.6).
  EXPECT_EQ(hexOf(rig.examine(param::kFbbAddress, 3)), "03");
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus, 3)), "28 01");  // slave, not running
}

TEST(FobDevice, AutoConfigurationRunsTheFlock) {
  Rig rig(FlockConfig::flock(4));
  rig.powerOn();
  rig.autoConfig(4);
  EXPECT_EQ(hexOf(rig.examine(param::kSystemStatus)), "E1 E0 E0 E0 00 00 00 00 00 00 00 00 00 00");
  EXPECT_EQ(hexOf(rig.examine(param::kAutoConfig)), "01 1E 00 1E 00");
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "08 D1");  // master, initialised, running
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus, 2)), "08 51");
  EXPECT_EQ(rig.send(cmd::point()).size(), 12u);
  EXPECT_EQ(rig.send(cmd::point().to(3)).size(), 12u);
}

TEST(FobDevice, ErcFlockStatusAndAutoConfig) {
  Rig rig(FlockConfig::flock(2, true));
  rig.powerOn();
  EXPECT_EQ(hexOf(rig.examine(param::kSystemModelId)), "36 44 45 52 43 20 20 20 20 20");  // 6DERC
  EXPECT_EQ(hexOf(rig.examine(param::kSoftwareRevision)), "04 43");  // ERC major + 1
  rig.autoConfig(3);
  // §10.5: D1 E0 E0 00 ...
  EXPECT_EQ(hexOf(rig.examine(param::kSystemStatus)), "D1 E0 E0 00 00 00 00 00 00 00 00 00 00 00");
  EXPECT_EQ(hexOf(rig.examine(param::kAutoConfig)), "01 0E 00 0C 00");
  // §2.3: a data request to the ERC gives a fixed position, zero orientation.
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 00 00 00 00 00 00 00 00 00 00 00");
  // Birds at 2 and 3 measure at 144 in full scale (§5.1).
  EXPECT_EQ(hexOf(rig.send(cmd::format(Format::Position).to(2))), "");
  EXPECT_EQ(hexOf(rig.send(cmd::point().to(2))), "B9 04 63 7D 47 01");
}

TEST(FobDevice, AutoConfigWithAMissingUnitRaisesErrorThirteen) {
  Rig rig(FlockConfig::flock(3));
  rig.powerOn();
  rig.autoConfig(5);
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "0D 04");  // no response from 4
  EXPECT_EQ(hexOf(rig.examine(param::kSystemStatus)).substr(0, 8), "80 80 80");
  rig.send(cmd::point().to(9));  // nobody at 9
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "0D 09");
}

TEST(FobDevice, MasterOnlyCommandsToASlaveRaiseErrorSeven) {
  Rig rig(FlockConfig::flock(2));
  rig.powerOn();
  rig.autoConfig(2);
  rig.send(cmd::run().to(2));  // slaves can't run or sleep (§2.3)
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode, 2)), "07");
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "07 02");  // reached the master
  rig.send(cmd::groupMode(true));
  rig.send(cmd::point().to(2));  // master only in group mode
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode, 2)), "07");
  rig.send(cmd::examine(param::kSystemStatus).to(2));
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode, 2)), "07");
}

TEST(FobDevice, NextTransmitterMustExist) {
  Rig rig(FlockConfig::flock(2, true));
  rig.powerOn();
  rig.autoConfig(3);
  rig.send(cmd::nextTransmitter(1, 0));
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "00");
  rig.send(cmd::nextTransmitter(1, 2));                    // the ERC has one ERT
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "1D");  // 29
  rig.send(cmd::nextTransmitter(2, 0));                    // bird 2 has no transmitter
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "1D");
}

// --- group mode and streaming (§4.4, §4.5) ---------------------------------------------

TEST(FobDevice, GroupStreamSendsOneSetPerCycleInAddressOrder) {
  Rig rig(FlockConfig::flock(4));
  rig.powerOn();
  rig.autoConfig(4);
  rig.send(cmd::groupMode(true));
  rig.send(cmd::format(Format::Position).to(2));  // mixed formats (§4.4)
  rig.rx.clear();
  rig.wire.host().write(encodeCommand(cmd::stream()));
  rig.sched.runFor(1s);
  rig.wire.host().write(encodeCommand(cmd::streamStop()));
  rig.sched.runFor(50ms);
  const Bytes out = rig.rx;
  // One set per cycle, each 13 + 7 + 13 + 13 bytes; about 100 cycles in 1 s.
  const std::uint64_t sets = rig.device.recordsSent(1);
  EXPECT_GE(sets, 99u);
  EXPECT_LE(sets, 100u);
  for (int a = 2; a <= 4; ++a) EXPECT_EQ(rig.device.recordsSent(a), sets);
  ASSERT_EQ(out.size(), sets * 46u);
  RecordDecoder d;
  const RecordShape pa{Format::PositionAngles, false, false, true};
  const RecordShape p{Format::Position, false, false, true};
  d.setExpected({{pa, 1}, {p, 2}, {pa, 3}, {pa, 4}});
  std::vector<int> order;
  for (const auto& e : d.feed(out, kTimeZero)) {
    ASSERT_EQ(e.kind, DecodeEvent::Kind::Record);
    order.push_back(e.record.address);
  }
  ASSERT_EQ(order.size(), 4 * sets);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], 1 + static_cast<int>(i % 4));
  EXPECT_FALSE(rig.device.status().lineSaturated);
  EXPECT_TRUE(rig.exchange({}, 100ms).empty());  // stopped
}

TEST(FobDevice, ReportRateAndMeasurementRateChangeTheStream) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  auto recordsIn = [&](Duration d) {
    const Bytes b = rig.send(cmd::stream(), d);
    EXPECT_EQ(b.size() % 12, 0u);
    return b.size() / 12;
  };
  rig.send(cmd::reportRate(2));
  EXPECT_NEAR(recordsIn(1s), 50, 1);
  rig.send(cmd::streamStop(), 50ms);
  rig.send(cmd::changeByte(param::kReportRate, 5));
  EXPECT_EQ(hexOf(rig.examine(param::kReportRate)), "05");
  rig.send(cmd::reportRate(1));
  rig.send(cmd::setMeasurementRate(50.0));
  EXPECT_EQ(hexOf(rig.examine(param::kMeasurementRate)), "00 32");  // 50 * 256 = 0x3200
  const Bytes count = rig.examine(param::kMeasurementRateCount);
  EXPECT_NEAR(measurementRateHz(static_cast<std::uint16_t>(getPlainWord(count, 0)), 40), 50.0,
              0.01);
  rig.send(cmd::streamStop(), 50ms);
  EXPECT_NEAR(recordsIn(1s), 50, 1);
  rig.send(cmd::streamStop(), 50ms);
  rig.send(cmd::reportRate(8));
  EXPECT_NEAR(recordsIn(1600ms), 10, 1);
  rig.send(cmd::setMeasurementRate(200.0));  // outside 20..144 Hz
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "06");
}

TEST(FobDevice, FormatCommandAndPointEndTheStream) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::stream(), 100ms);
  rig.send(cmd::format(Format::Angles), 20ms);
  EXPECT_TRUE(rig.exchange({}, 100ms).empty());
  rig.send(cmd::stream(), 100ms);
  EXPECT_EQ(rig.send(cmd::point(), 100ms).size() % 6, 0u);
  EXPECT_TRUE(rig.exchange({}, 100ms).empty());
}

TEST(FobDevice, ButtonMetalAndTrailingBytes) {
  Rig rig(FlockConfig::standalone());
  BirdReading r = pose10_2();
  r.buttons = 0x10;
  r.metal = 0x2A;
  rig.source.set(0, r);
  rig.powerOn();
  rig.send(cmd::buttonMode(true));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 00 20 00 00 00 70 10");
  rig.send(cmd::metal(1, 0));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 00 20 00 00 00 70 10 2A");
  EXPECT_EQ(hexOf(rig.send(cmd::buttonRead())), "10");
  EXPECT_EQ(hexOf(rig.send(cmd::metalError())), "2A");
  EXPECT_EQ(hexOf(rig.examine(param::kMetalDetection)), "01 00 20 00 00 00 00 00 0C 00");
  EXPECT_EQ(hexOf(rig.send(cmd::sync(255))), "00 00 00 00");
  EXPECT_TRUE(rig.send(cmd::sync(1)).empty());
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "08 12");  // CRT sync, running
}

TEST(FobDevice, DataReadyCharacterEachCycle) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::changeByte(param::kDataReadyCharacter, '*'));
  rig.send(cmd::changeByte(param::kDataReadyOutput, 1), 5ms);  // between two cycles
  const Bytes b = rig.exchange({}, 100ms);
  EXPECT_EQ(b, Bytes(10, '*'));  // §6.2 param 8: one character per 10 ms cycle
  rig.send(cmd::changeByte(param::kDataReadyOutput, 0));
  EXPECT_TRUE(rig.exchange({}, 100ms).empty());
  EXPECT_EQ(hexOf(rig.examine(param::kDataReadyOutput)), "00");
  EXPECT_EQ(hexOf(rig.examine(param::kDataReadyCharacter)), "2A");
}

TEST(FobDevice, HemisphereMirrorsThePosition) {
  Rig rig(FlockConfig::standalone());
  BirdReading r = pose10_2();
  r.positionIn = {-10.0, 5.0, -3.5};  // behind the transmitter: wrong for FORWARD
  rig.source.set(0, r);
  rig.powerOn();
  rig.send(cmd::format(Format::Position));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06");  // mirrored to (10, -5, 3.5)
  rig.send(cmd::changeWord(param::kHemisphere, 0x0100));          // AFT via param 22: 00 01
  EXPECT_EQ(hexOf(rig.examine(param::kHemisphere)), "00 01");
  const Bytes aft = rig.send(cmd::point());
  RecordDecoder d;
  d.setExpected({{{Format::Position}, 0}});
  const auto ev = d.feed(aft, kTimeZero);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_LT(ev[0].record.words.w[0], 0);  // X kept negative
  rig.send(cmd::hemisphere(Hemisphere::Lower));
  EXPECT_EQ(hexOf(rig.examine(param::kHemisphere)), "00 01");  // §9 pitfall 18: stale
}

TEST(FobDevice, BoresightZeroesTheOrientation) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::format(Format::Angles));
  rig.send(cmd::boresight());
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 00 00 00 00 00");
  rig.send(cmd::boresightRemove());
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 20 00 00 00 70");
  rig.send(cmd::angleAlign2({90.0, 0.0, -45.0}));
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 00 00 00 00 00");
}

TEST(FobDevice, SleepFreezesTheDataAndRunResumes) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::sleep());
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "28 01");  // not running (B5)
  rig.source.set(0, BirdReading{});
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "E3 11 0E 77 1C 06 00 20 00 00 00 70");  // frozen
  EXPECT_TRUE(rig.send(cmd::stream(), 100ms).empty());  // no cycles while asleep
  rig.send(cmd::run(), 50ms);
  rig.send(cmd::streamStop(), 50ms);
  EXPECT_EQ(hexOf(rig.send(cmd::point())), "80 00 00 00 00 00 00 00 00 00 00 00");
}

TEST(FobDevice, FbbResetUnconfiguresTheFlock) {
  Rig rig(FlockConfig::flock(3));
  rig.powerOn();
  rig.autoConfig(3);
  rig.send(cmd::format(Format::Position).to(2));
  rig.send(cmd::fbbReset(), 300ms);
  EXPECT_EQ(hexOf(rig.examine(param::kSystemStatus)).substr(0, 8), "80 80 80");
  rig.autoConfig(3);
  EXPECT_EQ(rig.send(cmd::point().to(2)).size(), 12u);  // bird 2 is back at its power-up format
}

// --- modem lines, XON/XOFF (§1.1, §1.4) -------------------------------------------------

TEST(FobDevice, RtsHighMidStreamResetsToPowerUpState) {
  Rig rig(FlockConfig::standalone());
  rig.powerOn();
  rig.send(cmd::format(Format::Position));
  rig.send(cmd::stream(), 100ms);
  ASSERT_TRUE(rig.wire.host().setRts(true).isOk());
  rig.sched.runFor(5ms);
  EXPECT_TRUE(rig.exchange({}, 500ms).empty());
  rig.powerOn();
  EXPECT_TRUE(rig.exchange({}, 100ms).empty());   // not streaming after power-up
  EXPECT_EQ(rig.send(cmd::point()).size(), 12u);  // POSITION/ANGLES again
}

TEST(FobDevice, DtrLowStopsOutputAtOnceAndResumes) {
  Rig rig(FlockConfig::standalone(9600));
  rig.powerOn();
  rig.send(cmd::stream(), 100ms);
  for (int i = 0; i < 50 && rig.rx.size() % 12 == 0; ++i) rig.sched.runFor(1ms);
  ASSERT_NE(rig.rx.size() % 12, 0u);  // a record is on the line now
  ASSERT_TRUE(rig.wire.host().setDtr(false).isOk());
  const std::size_t atDrop = rig.rx.size();
  rig.sched.runFor(500ms);
  const std::size_t stoppedAt = rig.rx.size();
  EXPECT_LE(stoppedAt, atDrop + 1);  // at most the character already on the line
  EXPECT_NE(stoppedAt % 12, 0u);     // it stopped inside a record
  EXPECT_GT(rig.device.counters().cyclesSuppressed, 0u);
  ASSERT_TRUE(rig.wire.host().setDtr(true).isOk());
  rig.sched.runFor(100ms);
  EXPECT_GT(rig.rx.size(), stoppedAt);
}

TEST(FobDevice, XoffStopsAtTheEndOfARecord) {
  Rig rig(FlockConfig::standalone(9600));
  rig.powerOn();
  rig.send(cmd::stream(), 103ms);  // a record is on the line now
  rig.wire.host().write(encodeCommand(cmd::xoff()));
  rig.sched.runFor(300ms);
  EXPECT_EQ(rig.rx.size() % 12, 0u);  // the record was finished, none started
  const std::size_t before = rig.rx.size();
  rig.wire.host().write(encodeCommand(cmd::examine(param::kBirdStatus)));
  rig.sched.runFor(100ms);
  EXPECT_EQ(rig.rx.size(), before);  // XOFF holds replies too
  rig.wire.host().write(encodeCommand(cmd::xon()));
  rig.sched.runFor(5ms);
  // The held reply goes first: XOFF in effect when it was read, streaming.
  ASSERT_GE(rig.rx.size(), before + 2);
  EXPECT_EQ(hexOf(Bytes(rig.rx.begin() + before, rig.rx.begin() + before + 2)), "49 11");
}

// --- the line cannot keep up (§4.5) ------------------------------------------------------

TEST(FobDevice, StreamNeverOutrunsTheWireAndFlagsSaturation) {
  // Four birds in POSITION/MATRIX (25 bytes with the address) at 100 Hz
  // need 10 000 bytes/s; 9600 baud carries 960.
  Rig rig(FlockConfig::flock(4, false, 9600));
  rig.powerOn();
  rig.autoConfig(4);
  rig.send(cmd::groupMode(true));
  for (std::uint8_t a = 1; a <= 4; ++a) rig.send(cmd::format(Format::PositionMatrix).to(a));
  rig.rx.clear();
  rig.wire.host().write(encodeCommand(cmd::stream()));
  rig.sched.runFor(10s);
  const auto& c = rig.device.counters();
  EXPECT_GT(c.cyclesSkippedLineBusy, 0u);
  EXPECT_TRUE(rig.device.status().lineSaturated);
  // Never faster than the wire: 960 bytes/s.
  EXPECT_LE(rig.rx.size(), 9600u);
  // Whole sets only, every record decodable.
  RecordDecoder d;
  const RecordShape s{Format::PositionMatrix, false, false, true};
  d.setExpected({{s, 1}, {s, 2}, {s, 3}, {s, 4}});
  d.feed(rig.rx, kTimeZero);
  EXPECT_EQ(d.counters().bytesDiscarded, 0u);
  EXPECT_EQ(d.counters().records, rig.rx.size() / 25);
  // A set takes 104 ms at 9600: the bird sends every 11th cycle.
  EXPECT_NEAR(static_cast<double>(rig.device.recordsSent(1)), 1000.0 / 11, 2);
}

// --- device faults ------------------------------------------------------------------------

class FobDeviceFaults : public ::testing::Test {
 protected:
  FobDeviceFaults() : rig(FlockConfig::standalone()) {
    rig.powerOn();
    rig.send(cmd::stream(), 95ms);
  }
  /// The windows end 5 ms after a measurement instant, so each 10 ms
  /// holds exactly one cycle's output.
  Bytes nextRecords(Duration d) { return rig.exchange({}, d); }
  Rig rig;
};

TEST_F(FobDeviceFaults, DropPhasingByte) {
  ASSERT_TRUE(rig.device.inject(device::Fault::of(device::fault::kLoseByte)));
  const Bytes b = nextRecords(20ms);  // two cycles
  ASSERT_EQ(b.size(), 11u + 12u);
  EXPECT_EQ(b[0] & 0x80, 0);
  EXPECT_EQ(b[11] & 0x80, 0x80);
}

TEST_F(FobDeviceFaults, GarbageBurstTruncateAndFlip) {
  device::Fault g = device::Fault::of(device::fault::kGarbage);
  g.count = 20;
  ASSERT_TRUE(rig.device.inject(g));
  EXPECT_EQ(nextRecords(10ms).size(), 32u);
  device::Fault t = device::Fault::of(device::fault::kTruncate);
  t.count = 5;
  ASSERT_TRUE(rig.device.inject(t));
  EXPECT_EQ(nextRecords(10ms).size(), 5u);
  device::Fault f = device::Fault::of(device::fault::kFlip);
  f.index = 3;
  f.mask = 0x40;
  ASSERT_TRUE(rig.device.inject(f));
  const Bytes flipped = nextRecords(10ms);
  ASSERT_EQ(flipped.size(), 12u);
  EXPECT_EQ(flipped[3], 0x77 ^ 0x40);
  EXPECT_EQ(rig.device.counters().faultsFired, 3u);
}

TEST_F(FobDeviceFaults, BirdErrorWarningContinuesFatalStops) {
  device::Fault e = device::Fault::of(kBirdError);
  e.code = error::kSensorSaturated;
  ASSERT_TRUE(rig.device.inject(e));
  EXPECT_EQ(nextRecords(100ms).size(), 120u);  // WARNING1: operation continues
  e.code = 1;  // System RAM failure: FATAL
  ASSERT_TRUE(rig.device.inject(e));
  EXPECT_LE(nextRecords(100ms).size(), 12u);
  EXPECT_TRUE(nextRecords(100ms).empty());
  // It still answers EXAMINE so the host can read why (our choice).
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "20 00");
  EXPECT_EQ(hexOf(rig.examine(param::kExpandedErrorCode)), "01 00");
}

TEST_F(FobDeviceFaults, SilenceHangsTheDeviceForItsDuration) {
  device::Fault s = device::Fault::of(device::fault::kSilence);
  s.duration = 300ms;
  ASSERT_TRUE(rig.device.inject(s));
  EXPECT_TRUE(rig.exchange(hex("4F 01"), 250ms).empty());  // no output, input ignored
  EXPECT_EQ(nextRecords(100ms).size() % 12, 0u);
  EXPECT_GT(nextRecords(100ms).size(), 0u);  // streaming again
}

TEST_F(FobDeviceFaults, ResetMidStreamReturnsToPowerUpState) {
  ASSERT_TRUE(rig.device.inject(device::Fault::of(device::fault::kReset)));
  EXPECT_LE(nextRecords(500ms).size(), 12u);
  EXPECT_TRUE(nextRecords(100ms).empty());
  EXPECT_EQ(hexOf(rig.examine(param::kBirdStatus)), "08 11");
}

TEST(FobDeviceFaultText, ParsesTheCommandLineForm) {
  std::string error;
  auto f = device::parseFault("error@4:bird=3,code=32", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, kBirdError);
  EXPECT_EQ(f->bird, 3);
  EXPECT_EQ(f->code, 32u);
  EXPECT_EQ(f->at, 4s);
  f = device::parseFault("flip@1.5:mask=0x40,index=2", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->mask, 0x40);
  EXPECT_EQ(f->at, 1500ms);
  f = device::parseFault("silence@6:for=1.5", faultKinds(), &error);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->duration, 1500ms);
  EXPECT_FALSE(device::parseFault("melt@1", faultKinds(), &error));
  EXPECT_NE(error.find("unknown kind"), std::string::npos);
  EXPECT_FALSE(device::parseFault("reset", faultKinds(), &error));
  EXPECT_FALSE(device::parseFault("reset@1:count=2", faultKinds(), &error));
  EXPECT_NE(error.find("takes no count"), std::string::npos) << error;
  // A code the flock has no row for is refused when it fires.
  Rig rig(FlockConfig::standalone());
  f = device::parseFault("error@1:code=99", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_FALSE(rig.device.inject(*f));
  EXPECT_FALSE(rig.device.inject(device::Fault::of("blink")));
}

// --- addressing modes and DIP switches ----------------------------------------------------

TEST(FobDevice, ExpandedAddressing) {
  FlockConfig config = FlockConfig::flock(17);
  config.addressing = AddressingMode::Expanded;
  Rig rig(config);
  rig.powerOn();
  EXPECT_EQ(hexOf(rig.examine(param::kAddressingMode)), "01");
  EXPECT_EQ(rig.examine(param::kSystemStatus).size(), 30u);
  EXPECT_EQ(hexOf(rig.exchange(hex("E0 4F 15"))), "10");  // bird 16 via E0
  rig.autoConfig(17);
  EXPECT_EQ(rig.examine(param::kAutoConfig).size(), 7u);
  // 11.3 in from the transmitter: fine; 5 in: all zeros (§1.3).
  EXPECT_NE(hexOf(rig.send(cmd::point().to(16))), "80 00 00 00 00 00 00 00 00 00 00 00");
  BirdReading close;
  close.positionIn = {3, 3, 2};
  rig.source.set(16, close);
  rig.exchange({}, 20ms);  // a new measurement
  EXPECT_EQ(hexOf(rig.send(cmd::point().to(16))), "80 00 00 00 00 00 00 00 00 00 00 00");
}

TEST(FobDevice, IllegalDipBaudRaisesErrorEighteen) {
  FlockConfig config = FlockConfig::standalone(9600);
  config.units[0].dip = encodeDipSwitches(AddressingMode::Normal, 9600, 0);
  config.units[0].dip->bits &= 0xF8;  // switches 1-3 off: illegal (§1.3)
  Rig rig(config);
  rig.powerOn();
  EXPECT_EQ(hexOf(rig.examine(param::kErrorCode)), "12");
}

}  // namespace
}  // namespace director::fob::emu
