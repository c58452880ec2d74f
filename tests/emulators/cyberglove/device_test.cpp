// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated CGIU over SimWire, byte by byte: every command's exact reply, the §8 worked
///        examples, record pacing and `e s`, the ASCII dialect, the control characters, and each
///        device fault.
#include "emulators/cyberglove/device.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "core/device/fault_schedule.hpp"
#include "emulators/cyberglove/faults.hpp"

namespace director::glove {
namespace {

Bytes hex(std::string_view text) {
  return bytes::fromHex(text).value_or(Bytes{});
}
Bytes text(std::string_view t) {
  return Bytes(t.begin(), t.end());
}

/// Sensor values 10.. in record order of the glove's hardware mask (§8).
SensorFrame exampleFrame(std::size_t sensors) {
  SensorFrame f;
  f.raw.fill(200);
  std::array<Sensor, kMaskBits> order{};
  const std::size_t n = recordOrder(*hardwareMaskFor(sensors), sensors, order);
  for (std::size_t i = 0; i < n; ++i)
    f.raw[static_cast<std::size_t>(order[i])] = static_cast<std::uint8_t>(10 + i);
  return f;
}

class GloveDeviceTest : public ::testing::Test {
 protected:
  void build(DeviceConfig config = {}) {
    device.reset();  // before the wire it listens on
    link::SimWireConfig w;
    w.name = "glove";
    w.device = link::serial8N1(config.baud);
    w.host = link::serial8N1(config.baud);
    wire = std::make_unique<link::SimWire>(sched, w);
    source.set(exampleFrame(config.sensors));
    device = std::make_unique<GloveDevice>(sched, wire->device(), source, config);
    wire->host().onReceive([this](std::span<const std::uint8_t> b, Instant at) {
      for (auto x : b) {
        received.push_back(x);
        arrivals.push_back(at);
      }
    });
  }
  void SetUp() override { build(); }

  /// Sends `out`, runs for `wait`, returns what came back in that time.
  Bytes exchange(const Bytes& out, Duration wait = 20ms) {
    received.clear();
    arrivals.clear();
    wire->host().write(out);
    sched.runFor(wait);
    return received;
  }
  Bytes exchange(std::string_view hexText, Duration wait = 20ms) {
    return exchange(hex(hexText), wait);
  }

  VirtualScheduler sched;
  std::unique_ptr<link::SimWire> wire;
  ConstantSource source;
  std::unique_ptr<GloveDevice> device;
  Bytes received;
  std::vector<Instant> arrivals;
};

const char* const k18 = "0A 0B 0C 0D 0E 0F 10 11 12 13 14 15 16 17 18 19 1A 1B";

// --- §8 worked examples -----------------------------------------------------------------------

TEST_F(GloveDeviceTest, Example8_1PollTimedByTheDigitiserAndTheLine) {
  const Bytes reply = exchange("47");
  EXPECT_EQ(reply, hex(std::string("47 ") + k18 + " 00"));
  // G is on the line for 10 bit times; the glove then digitises 18 sensors
  // with the filter on (§6.2: 18 × 0.3756 ms) and sends 20 bytes.
  const link::LineSettings line = link::serial8N1(115200);
  const Instant commandIn = line.charactersEnd(kTimeZero, 1);
  const Instant sent = commandIn + acquisitionTime(18, true);
  EXPECT_EQ(arrivals.front(), line.charactersEnd(sent, 1));
  EXPECT_EQ(arrivals.back(), line.charactersEnd(sent, 20));
  EXPECT_EQ(device->sampledAt().back(), commandIn);
}

TEST_F(GloveDeviceTest, Example8_2StatusByte) {
  EXPECT_EQ(exchange("55 01"), hex("55 00"));
  EXPECT_EQ(exchange("47"), hex(std::string("47 ") + k18 + " 81 00"));
}

TEST_F(GloveDeviceTest, Example8_3StatusAndTimestamp) {
  // Start the timer so that it reads 0x00012345 when the G has arrived
  // (the G goes out at 40 ms, after two 20 ms exchanges).
  const Instant commandIn = link::serial8N1(115200).charactersEnd(kTimeZero + 40ms, 1);
  DeviceConfig c;
  c.timerStart = 0x00012345u - timerCount(kTimeZero, commandIn);
  build(c);
  EXPECT_EQ(exchange("55 01"), hex("55 00"));
  EXPECT_EQ(exchange("44 01"), hex("44 00"));
  const Bytes reply = exchange("47");
  EXPECT_EQ(reply, hex(std::string("47 ") + k18 + " 88 45 23 01 01 81 00")) << bytes::toHex(reply);
}

TEST_F(GloveDeviceTest, Example8_4StreamAt100HzThenStop) {
  const Bytes got = exchange("53", 1000ms);
  const Bytes one = hex(std::string("53 ") + k18 + " 00");
  ASSERT_EQ(got.size() % one.size(), 0u);
  // T = (1152, 1) at power-up (§11): exactly 100 records in a second.
  EXPECT_EQ(got.size() / one.size(), 100u);
  EXPECT_TRUE(std::equal(one.begin(), one.end(), got.begin()));
  EXPECT_EQ(device->counters().records, 100u);
  const Bytes tail = exchange("03", 50ms);
  ASSERT_GE(tail.size(), 2u);
  EXPECT_EQ(Bytes(tail.end() - 2, tail.end()), hex("03 00"));
  EXPECT_FALSE(device->streaming());
  EXPECT_TRUE(exchange("", 100ms).empty());
}

TEST_F(GloveDeviceTest, Example8_5Unplugged) {
  EXPECT_EQ(exchange("55 01"), hex("55 00"));
  EXPECT_EQ(exchange("47"), hex(std::string("47 ") + k18 + " 81 00"));
  device->unplug();
  SensorFrame moved = exampleFrame(18);
  moved.raw.fill(99);
  source.set(moved);  // an unplugged glove cannot see this
  EXPECT_EQ(exchange("47"),
            hex(std::string("47 ") + k18 + " 80 65 67 00"));  // last values, then e g
  EXPECT_EQ(exchange("3F 47"), hex("3F 47 01 00"));           // §4.5: ?G = 1
  device->replug();
  EXPECT_EQ(exchange("3F 47"), hex("3F 47 03 00"));
  source.set(exampleFrame(18));
  EXPECT_EQ(exchange("47"), hex(std::string("47 ") + k18 + " 81 00"));
}

TEST_F(GloveDeviceTest, GloveUnpluggedFromPowerUpSendsOnes) {
  device->unplug();
  EXPECT_EQ(exchange("47"),
            hex("47 01 01 01 01 01 01 01 01 01 01 01 01 01 01 01 01 01 01 65 67 00"));
  // The source can say so too (a script's `plugged ... no`).
  device->replug();
  SensorFrame out = exampleFrame(18);
  out.plugged = false;
  source.set(out);
  EXPECT_EQ(exchange("3F 47"), hex("3F 47 01 00"));
}

TEST_F(GloveDeviceTest, Example8_5SamplingTooFast) {
  // 200 Hz is faster than 18 sensors with the filter can go (≈118 Hz, §6.2).
  EXPECT_EQ(exchange("54 02 40 00 01"), hex("54 00"));
  const Bytes got = exchange("53", 1000ms);
  const Bytes one = hex(std::string("53 ") + k18 + " 65 73 00");
  ASSERT_EQ(got.size() % one.size(), 0u) << got.size();
  EXPECT_TRUE(std::equal(one.begin(), one.end(), got.begin()));
  // Back to back at the achievable rate: digitising + 22 bytes on the wire.
  const double expected = 1.0 / toSeconds(device->recordCycle(true));
  EXPECT_NEAR(static_cast<double>(got.size() / one.size()), expected, 1.0)
      << "cycle " << formatDuration(device->recordCycle(true));
  EXPECT_EQ(device->counters().recordsTooFast, device->counters().records);
}

TEST_F(GloveDeviceTest, FastestPeriodHasNoErrorTail) {
  // §6.1: w2 = 0 means "as fast as possible": no e s.
  EXPECT_EQ(exchange("54 04 80 00 00"), hex("54 00"));
  const Bytes got = exchange("53", 1000ms);
  const Bytes one = hex(std::string("53 ") + k18 + " 00");
  ASSERT_EQ(got.size() % one.size(), 0u);
  EXPECT_NEAR(static_cast<double>(got.size() / one.size()),
              1.0 / toSeconds(device->recordCycle(false)), 1.0);
  EXPECT_EQ(device->counters().recordsTooFast, 0u);
}

struct QueryCase {
  const char* host;
  const char* device;
};

TEST_F(GloveDeviceTest, Example8_6QueriesAndSets) {
  const QueryCase cases[] = {
      {"3F 53", "3F 53 12 00"},
      {"3F 47", "3F 47 03 00"},
      {"3F 4B", "3F 4B 3F BB 7B 00"},
      {"3F 4D", "3F 4D 3F BB 7B 00"},
      {"3F 4E", "3F 4E 12 00"},
      {"3F 52", "3F 52 01 00"},
      {"3F 55", "3F 55 00 00"},
      {"3F 54", "3F 54 04 80 00 01 00"},
      {"3F 50", "3F 50 81 D8 00 00"},
      {"4E 12", "4E 00"},
      {"4D 3F BB 7B", "4D 00"},
      {"46 00", "46 00"},
      {"4C 01", "4C 00"},
  };
  for (const QueryCase& c : cases) {
    EXPECT_EQ(bytes::toHex(exchange(c.host)), c.device) << c.host;
  }
  EXPECT_FALSE(device->state().filter);
  EXPECT_TRUE(device->state().light);
}

// --- every command of the table ----------------------------------------------------------------

TEST_F(GloveDeviceTest, EveryQueryAnswersWithItsTablePayload) {
  for (const CommandSpec& c : commandTable()) {
    SCOPED_TRACE(std::string(1, static_cast<char>(c.letter)));
    const Bytes reply = exchange(encodeQuery(c.letter), 50ms);
    ASSERT_GE(reply.size(), 3u);
    EXPECT_EQ(reply[0], kQuery);
    EXPECT_EQ(reply[1], c.letter);
    EXPECT_EQ(reply.back(), kNul);
    if (const auto n = queryPayloadBytes(c, 18)) {
      EXPECT_EQ(reply.size(), 3 + *n);
    } else {
      EXPECT_EQ(std::count(reply.begin(), reply.end(), 0), 1);  // text: one NUL at the end
    }
  }
  // Power-up values of the remaining settables (§11).
  const QueryCase defaults[] = {
      {"3F 42", "3F 42 00 00"},          {"3F 44", "3F 44 00 00"},
      {"3F 46", "3F 46 01 00"},          {"3F 4A", "3F 4A 01 00"},
      {"3F 4C", "3F 4C 00 00"},          {"3F 51", "3F 51 00 00"},
      {"3F 57", "3F 57 00 00"},          {"3F 59", "3F 59 00 00"},
      {"3F 79", "3F 79 00 00"},          {"3F 41", "3F 41 00 00 00 00 00 00 00"},
      {"3F 56", "3F 56 01 00 00 01 00"},
  };
  for (const QueryCase& c : defaults) EXPECT_EQ(bytes::toHex(exchange(c.host)), c.device) << c.host;
  const Bytes info = exchange("3F 69", 100ms);
  EXPECT_NE(std::string(info.begin(), info.end()).find("CyberGlove"), std::string::npos);
}

TEST_F(GloveDeviceTest, EverySetIsAcknowledgedAndReadBack) {
  struct SetCase {
    const char* set;
    const char* query;
    const char* readBack;
  };
  const SetCase cases[] = {
      {"44 01", "3F 44", "3F 44 01 00"},
      {"46 00", "3F 46", "3F 46 00 00"},
      {"4A 00", "3F 4A", "3F 4A 00 00"},
      {"4C 01", "3F 4C", "3F 4C 01 00"},
      {"4D 07 00 00", "3F 4D", "3F 4D 07 00 00 00"},
      {"4E 05", "3F 4E", "3F 4E 05 00"},
      {"51 01", "3F 51", "3F 51 01 00"},
      {"54 05 4B 00 01", "3F 54", "3F 54 05 4B 00 01 00"},
      {"55 01", "3F 55", "3F 55 01 00"},
      {"57 01", "3F 57", "3F 57 01 00"},
      {"59 01", "3F 59", "3F 59 01 00"},
      {"79 01", "3F 79", "3F 79 01 00"},
      {"41 02 00 10 05 20", "3F 41", "3F 41 10 00 00 00 00 20 00"},
      {"41 FF 01 02 03 04 05 06", "3F 41", "3F 41 01 02 03 04 05 06 00"},
      {"43 4F 02 09", "3F 43", ""},
      {"43 47 11 07", "3F 43", ""},
      {"50 06 00 00", "3F 50", "3F 50 87 C0 00 00"},  // W, L on; U, J, F, D... off; read-only kept
  };
  for (const SetCase& c : cases) {
    const Bytes set = hex(c.set);
    EXPECT_EQ(exchange(set), encodeSetAck(set[0])) << c.set;
    if (*c.readBack) {
      EXPECT_EQ(bytes::toHex(exchange(c.query)), c.readBack) << c.set;
    }
  }
  EXPECT_EQ(device->state().offsets[2], 9);
  EXPECT_EQ(device->state().gains[17], 7);
  // `C A`: all offsets and gains at once.
  Bytes ca{'C', 'A'};
  for (int i = 0; i < 36; ++i) ca.push_back(static_cast<std::uint8_t>(i + 1));
  EXPECT_EQ(exchange(ca), hex("43 00"));
  const Bytes c = exchange("3F 43");
  ASSERT_EQ(c.size(), 3u + 36u);
  EXPECT_EQ(c[2], 1);
  EXPECT_EQ(c[2 + 35], 36);
}

TEST_F(GloveDeviceTest, BadNumbersAndUnknownCommands) {
  const QueryCase cases[] = {
      {"55 02", "55 65 6E 00"},  // booleans are 0 or 1
      {"4E 00", "4E 65 6E 00"},  // N in 1..sensors
      {"4E 13", "4E 65 6E 00"},
      {"42 08", "42 65 6E 00"},        // a baud code outside VT's 0x37 layout (§1.1)
      {"41 01 06 10", "41 65 6E 00"},  // actuator index 0..5
      {"43 4F 12 01", "43 65 6E 00"},  // sensor index 0..17
      {"43 5A", "43 65 3F 00"},        // unknown C sub-command
      {"5A", "65 3F 00"},              // unknown letter
      {"4B", "65 3F 00"},              // a query-only letter without '?'
      {"3F 5A", "65 3F 00"},           // unknown query (§11)
      {"3F 45", "65 3F 00"},           // there is no E command (§3.2)
  };
  for (const QueryCase& c : cases) EXPECT_EQ(bytes::toHex(exchange(c.host)), c.device) << c.host;
  EXPECT_EQ(device->counters().badNumbers, 6u);
  EXPECT_EQ(device->counters().unknownCommands, 5u);
  // VISTA's strlen bug (§9.1): "D\0" sent as "D" alone takes the next byte as its argument.
  EXPECT_EQ(exchange("44 47"), hex("44 65 6E 00"));
}

TEST_F(GloveDeviceTest, MaskAndCountShapeTheRecord) {
  EXPECT_EQ(exchange("4D 07 00 00"), hex("4D 00"));  // thumb only
  EXPECT_EQ(exchange("47"), hex("47 0A 0B 0C 00"));  // N = min(18, |M & K|) = 3
  EXPECT_EQ(exchange("4D 3F BB 7B"), hex("4D 00"));
  EXPECT_EQ(exchange("4E 02"), hex("4E 00"));
  EXPECT_EQ(exchange("47"), hex("47 0A 0B 00"));  // the first N only (VISTA, §4.1)
}

TEST_F(GloveDeviceTest, TwentyTwoSensorLeftGlove) {
  DeviceConfig c;
  c.sensors = 22;
  c.hand = Hand::Left;
  build(c);
  EXPECT_EQ(bytes::toHex(exchange("3F 53")), "3F 53 16 00");
  EXPECT_EQ(bytes::toHex(exchange("3F 4B")), "3F 4B 7F FF 7F 00");
  EXPECT_EQ(bytes::toHex(exchange("3F 52")), "3F 52 00 00");
  EXPECT_EQ(bytes::toHex(exchange("3F 50")), "3F 50 81 98 00 00");  // no right-hand bit
  const Bytes rec = exchange("47");
  ASSERT_EQ(rec.size(), 24u);  // §4.1: 24 bytes
  EXPECT_EQ(rec[1], 10);
  EXPECT_EQ(rec[22], 31);
}

// --- control characters -------------------------------------------------------------------------

TEST_F(GloveDeviceTest, ResetRepliesAfterTheRestartAndRestoresDefaults) {
  EXPECT_EQ(exchange("55 01"), hex("55 00"));
  EXPECT_EQ(exchange("54 00 10 00 01"), hex("54 00"));
  EXPECT_TRUE(exchange("12", 1700ms).empty());   // nothing during the ~1.75 s restart
  EXPECT_TRUE(exchange("3F 53", 40ms).empty());  // input during the restart is dropped
  const Bytes banner = exchange("", 100ms);
  EXPECT_EQ(banner, hex("12 0D 0A 00"));
  EXPECT_EQ(arrivals.front(),
            link::serial8N1(115200).charactersEnd(
                link::serial8N1(115200).charactersEnd(kTimeZero + 40ms, 1) + kResetDuration, 1));
  EXPECT_EQ(exchange("3F 55"), hex("3F 55 00 00"));
  EXPECT_EQ(exchange("3F 54"), hex("3F 54 04 80 00 01 00"));
  EXPECT_EQ(device->counters().resets, 1u);
}

TEST_F(GloveDeviceTest, CaretFormsAndReinit) {
  EXPECT_EQ(exchange("09"), hex("09 0D 0A 00"));
  EXPECT_EQ(exchange("5E 49"), hex("5E 49 0D 0A 00"));
  EXPECT_EQ(exchange("5E 52", 1800ms), hex("5E 52 0D 0A 00"));
  EXPECT_EQ(exchange("03"), hex("03 00"));
  // `^c` stops a stream too (SHADOW-CPP's destructor), echoing both bytes.
  exchange("53", 100ms);
  const Bytes tail = exchange("5E 63", 50ms);
  ASSERT_GE(tail.size(), 5u);
  EXPECT_EQ(Bytes(tail.end() - 5, tail.end()), hex("5E 63 0D 0A 00"));
  EXPECT_FALSE(device->streaming());
}

TEST_F(GloveDeviceTest, CommandsAreIgnoredWhileStreaming) {
  exchange("53", 50ms);
  const auto before = device->counters().bytesIgnored;
  const Bytes got = exchange("3F 53 55 01", 50ms);
  EXPECT_EQ(device->counters().bytesIgnored, before + 4);
  EXPECT_FALSE(device->state().statusByte);
  const Bytes rec = hex(std::string("53 ") + k18 + " 00");
  EXPECT_EQ(got.size() % rec.size(), 0u);  // records only
}

// --- the ASCII dialect
// ----------------------------------------------------------------------------

TEST_F(GloveDeviceTest, AsciiSetEchoesThenNul) {
  EXPECT_EQ(exchange(text("u 1\r")), text(std::string("u 1\r\n") + '\0'));
  EXPECT_TRUE(device->state().statusByte);
  EXPECT_EQ(exchange(text("t 1355 1\r")), text(std::string("t 1355 1\r\n") + '\0'));
  EXPECT_EQ(device->state().period, (SamplePeriod{1355, 1}));
  EXPECT_EQ(exchange(text("m 7 0 0\r")), text(std::string("m 7 0 0\r\n") + '\0'));
  EXPECT_EQ(device->state().mask, 7u);
}

TEST_F(GloveDeviceTest, AsciiQueriesAnswerInDecimal) {
  EXPECT_EQ(exchange(text("l ?\r")), text(std::string("l ?\r\n0\r\n") + '\0'));
  EXPECT_EQ(exchange(text("t ?\r")), text(std::string("t ?\r\n1152 1\r\n") + '\0'));
  EXPECT_EQ(exchange(text("m ?\r")), text(std::string("m ?\r\n63 187 123\r\n") + '\0'));
  const Bytes c = exchange(text("c ?\r"), 50ms);
  const std::string s(c.begin(), c.end());
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 4);  // the echo, then 3 lines (FREEVR)
  EXPECT_NE(s.find("\r\n0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17\r\n"), std::string::npos);
}

TEST_F(GloveDeviceTest, AsciiErrorsFollowTheEcho) {
  EXPECT_EQ(exchange(text("t 99999 1\r")), text(std::string("t 99999 1\r\nen") + '\0'));
  EXPECT_EQ(exchange(text("u 2\r")), text(std::string("u 2\r\nen") + '\0'));
  EXPECT_EQ(exchange(text("u\r")), text(std::string("u\r\nen") + '\0'));
  EXPECT_EQ(exchange(text("x 1\r")),
            text(std::string("x 1\r\ne?") + '\0'));  // PYSER: echo, then e?
  const std::string tooLong(70, '1');
  const Bytes got = exchange(text("t " + tooLong + "\r"), 50ms);
  EXPECT_NE(std::string(got.begin(), got.end()).find(std::string("en") + '\0'), std::string::npos);
}

TEST_F(GloveDeviceTest, AsciiRecords) {
  const Bytes got = exchange(text("g"));
  EXPECT_EQ(std::string(got.begin(), got.end()),
            std::string("g 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27\r\n") + '\0');
  const Bytes stream = exchange(text("s"), 35ms);
  const std::string all(stream.begin(), stream.end());
  const auto r = parseAsciiRecord(all.substr(0, all.find('\0')), RecordFormat{18, false, false});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, RecordKind::Stream);
  EXPECT_EQ(exchange("03", 30ms).back(), 0);
  EXPECT_FALSE(device->streaming());
}

// --- baud change
// ------------------------------------------------------------------------------------

TEST_F(GloveDeviceTest, BaudChangeAcksAtTheOldRateThenSwitches) {
  EXPECT_EQ(exchange("42 01"), hex("42 00"));  // §1.1: ack at the old rate
  EXPECT_EQ(device->state().baudCode, 0x01);
  EXPECT_EQ(wire->device().lineSettings().baud, 57600u);
  // The host still at 115200 gets garbage; at 57600 the glove answers again.
  const Bytes garbled = exchange("3F 53", 30ms);
  EXPECT_NE(garbled, hex("3F 53 12 00"));
  ASSERT_TRUE(wire->host().setLineSettings(link::serial8N1(57600)));
  exchange("03 03 03 03 03", 30ms);  // garbage may have left a command half-read
  EXPECT_EQ(exchange("3F 53", 30ms), hex("3F 53 12 00"));
  EXPECT_EQ(exchange("3F 42", 30ms), hex("3F 42 01 00"));
}

// --- inputs and sync
// ------------------------------------------------------------------------------------

TEST_F(GloveDeviceTest, WristSwitchTogglesSwitchAndLight) {
  EXPECT_EQ(exchange("55 01"), hex("55 00"));
  SensorFrame f = exampleFrame(18);
  f.switchPressed = true;
  source.set(f);
  EXPECT_EQ(exchange("47").at(19), 0x87);  // J = 1: the press toggled the light too
  f.switchPressed = false;
  source.set(f);
  EXPECT_EQ(exchange("47").at(19), 0x87);  // releasing changes nothing
  EXPECT_EQ(exchange("4A 00"), hex("4A 00"));
  f.switchPressed = true;
  source.set(f);
  EXPECT_EQ(exchange("47").at(19), 0x85);  // J = 0: switch off, light stays on
  EXPECT_EQ(exchange("3F 57"), hex("3F 57 00 00"));
}

TEST_F(GloveDeviceTest, SensorValuesAreClampedTo1Through254) {
  SensorFrame f;
  f.raw.fill(0);
  f.raw[0] = 255;
  source.set(f);
  const Bytes rec = exchange("47");
  EXPECT_EQ(rec[1], 254);
  EXPECT_EQ(rec[2], 1);
}

TEST_F(GloveDeviceTest, ExternalSyncTriggersRecordsAndFlagsMissedPulses) {
  EXPECT_EQ(exchange("59 01"), hex("59 00"));
  EXPECT_TRUE(exchange("53", 50ms).empty());  // no pulses, no records
  device->syncPulse();
  device->syncPulse();  // while the first is being digitised: missed
  sched.runFor(20ms);
  device->syncPulse();
  received.clear();
  sched.runFor(20ms);
  const Bytes withEy = hex(std::string("53 ") + k18 + " 65 79 00");
  EXPECT_EQ(received, withEy);
  EXPECT_EQ(device->counters().syncPulsesMissed, 1u);
}

// --- device faults
// -------------------------------------------------------------------------------------

TEST_F(GloveDeviceTest, FaultsShapeTheNextRecord) {
  device->loseByteOfNextRecord(5);
  Bytes rec = exchange("47");
  EXPECT_EQ(rec.size(), 19u);
  EXPECT_EQ(rec[4], 0x0D);
  EXPECT_EQ(rec[5], 0x0F);
  device->truncateNextRecord(8);
  EXPECT_EQ(exchange("47").size(), 8u);
  EXPECT_EQ(exchange("47").size(), 20u);  // one record only
  device->emitGarbage(16);
  sched.runFor(5ms);
  EXPECT_EQ(device->counters().garbageBytes, 16u);
}

TEST_F(GloveDeviceTest, SilenceDropsBothDirections) {
  exchange("53", 100ms);
  device->silence(500ms);
  const Bytes during = exchange("3F 53", 490ms);
  EXPECT_LE(during.size(), 20u);  // at most the record already on the wire
  const Bytes after = exchange("", 100ms);
  EXPECT_GE(after.size(), 9u * 20u);  // the stream carries on
  EXPECT_TRUE(device->streaming());
}

TEST_F(GloveDeviceTest, PowerCycleStopsTheStreamAndAnnouncesItself) {
  exchange("55 01");
  exchange("53", 100ms);
  device->powerCycle();
  const Bytes got = exchange("", 2s);
  ASSERT_GE(got.size(), 4u);
  EXPECT_EQ(Bytes(got.end() - 4, got.end()), hex("12 0D 0A 00"));
  EXPECT_FALSE(device->streaming());
  EXPECT_FALSE(device->state().statusByte);
}

TEST_F(GloveDeviceTest, FaultsParseAndFireOnSchedule) {
  std::string error;
  const auto f = device::parseFault("garbage@0.5:count=12", faultKinds(), &error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, device::fault::kGarbage);
  EXPECT_EQ(f->at, 500ms);
  EXPECT_EQ(f->count, 12u);
  EXPECT_EQ(f->describe(), "garbage@0.5:count=12");
  EXPECT_EQ(device::parseFault("silence@1:for=0.25", faultKinds(), &error)->duration, 250ms);
  EXPECT_EQ(device::parseFault("unplug@3", faultKinds(), &error)->kind, device::fault::kUnplug);
  for (const char* bad : {"unplug", "unplug@x", "unplug@1:3", "garbage@1:count", "explode@1",
                          "silence@1:for=x", "lost-byte@-1:index=2", "reset@1:count=1"}) {
    EXPECT_FALSE(device::parseFault(bad, faultKinds(), &error)) << bad;
    EXPECT_FALSE(error.empty());
  }
  device::FaultSchedule plan(sched, [this](const device::Fault& x) { return device->inject(x); });
  plan.add(*device::parseFault("unplug@0.1", faultKinds(), nullptr), sched.now());
  plan.add(*device::parseFault("replug@0.2", faultKinds(), nullptr), sched.now());
  sched.runFor(150ms);
  EXPECT_FALSE(device->plugged());
  sched.runFor(100ms);
  EXPECT_TRUE(device->plugged());
  EXPECT_EQ(plan.fired(), 2u);
}

TEST_F(GloveDeviceTest, StreamPeriodIsExactOverLongRuns) {
  // 85 Hz as the session sets it: T = (1355, 1). Records start on absolute
  // deadlines k × 1355 / 115200 s, so none drifts.
  EXPECT_EQ(exchange("54 05 4B 00 01"), hex("54 00"));
  const Instant start = sched.now() + link::serial8N1(115200).characterTime();
  exchange("53", 60s);
  const std::int64_t expected = 60LL * 115200 / 1355 + 1;  // ticks 0..n within 60 s
  EXPECT_NEAR(static_cast<double>(device->counters().records), static_cast<double>(expected), 1.0);
  const SamplePeriod p{1355, 1};
  const Instant last = device->sampledAt().back();
  const auto k =
      static_cast<std::int64_t>(std::llround(toSeconds(last - start) / toSeconds(p.period())));
  EXPECT_GT(k, 5000);
  EXPECT_EQ(last, nthTick(start, k, p.periodNumeratorNs(), SamplePeriod::periodDenominator()));
}

}  // namespace
}  // namespace director::glove
