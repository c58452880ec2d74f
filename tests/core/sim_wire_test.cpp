// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/link/sim_wire.hpp: SimWire.
#include "core/link/sim_wire.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "core/scheduler.hpp"

namespace director::link {
namespace {

struct Received {
  std::vector<std::uint8_t> bytes;
  std::vector<Instant> at;
  std::vector<Hangup> hangups;
  int calls = 0;
};

void listen(ByteEnd& end, Received& r) {
  end.onReceive([&r](std::span<const std::uint8_t> b, Instant at) {
    ++r.calls;
    for (auto x : b) {
      r.bytes.push_back(x);
      r.at.push_back(at);
    }
  });
  end.onHangup([&r](const Hangup& h) { r.hangups.push_back(h); });
}

std::vector<std::uint8_t> counting(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i);
  return v;
}

class SimWireTest : public ::testing::Test {
 protected:
  SimWireConfig config(std::uint32_t baud = 9600) {
    SimWireConfig c;
    c.name = "test";
    c.device = serial8N1(baud);
    c.host = serial8N1(baud);
    return c;
  }
  VirtualScheduler sched;
};

TEST_F(SimWireTest, ThousandBytesAt9600TakeExactlyTheirLineTime) {
  SimWire wire(sched, config());
  Received host;
  listen(wire.host(), host);
  const auto data = counting(1000);
  wire.device().write(data);
  EXPECT_EQ(wire.device().transmitIdleAt(), kTimeZero + 1'041'666'666ns);
  sched.runUntilIdle();
  ASSERT_EQ(host.bytes, data);
  EXPECT_EQ(host.at.front(), kTimeZero + 1'041'666ns);      // 10 bits of the first byte
  EXPECT_EQ(host.at.back(), kTimeZero + 1'041'666'666ns);   // exactly 10000 / 9600 s
  for (std::size_t i = 0; i < host.at.size(); ++i) {
    EXPECT_EQ(host.at[i], serial8N1(9600).charactersEnd(kTimeZero, static_cast<std::int64_t>(i) + 1));
  }
  EXPECT_EQ(wire.stats(Direction::DeviceToHost).bytesDelivered, 1000u);
  EXPECT_EQ(wire.host().counters().bytesReceived, 1000u);
  EXPECT_EQ(wire.device().counters().bytesWritten, 1000u);
}

TEST_F(SimWireTest, WritesWhileBusyQueueBehindAndIdleWritesStartNow) {
  SimWire wire(sched, config());
  Received host;
  listen(wire.host(), host);
  wire.device().write(counting(10));
  sched.runUntil(kTimeZero + 5ms);  // mid-burst
  wire.device().write(counting(10));
  sched.runUntilIdle();
  ASSERT_EQ(host.at.size(), 20u);
  EXPECT_EQ(host.at[19], serial8N1(9600).charactersEnd(kTimeZero, 20));
  sched.runUntil(kTimeZero + 1s);
  wire.device().write(counting(1));
  sched.runUntilIdle();
  EXPECT_EQ(host.at.back(), kTimeZero + 1s + 1'041'666ns);
}

TEST_F(SimWireTest, FullDuplexDirectionsAreIndependent) {
  SimWire wire(sched, config(115200));
  Received host, device;
  listen(wire.host(), host);
  listen(wire.device(), device);
  wire.device().write(counting(100));
  wire.host().write(counting(50));
  sched.runUntilIdle();
  EXPECT_EQ(host.bytes, counting(100));
  EXPECT_EQ(device.bytes, counting(50));
  EXPECT_EQ(device.at.back(), serial8N1(115200).charactersEnd(kTimeZero, 50));
  EXPECT_EQ(host.at.back(), serial8N1(115200).charactersEnd(kTimeZero, 100));
}

TEST_F(SimWireTest, BaudMismatchGarblesBothDirectionsUntilTheHostMatches) {
  auto c = config(9600);
  c.host = serial8N1(19200);
  SimWire wire(sched, c);
  Received host, device;
  listen(wire.host(), host);
  listen(wire.device(), device);
  const std::vector<std::uint8_t> record{0xE3, 0x11, 0x0E, 0x77, 0x1C, 0x06, 0x00, 0x20, 0x00, 0x00, 0x00, 0x70};
  wire.device().write(record);
  wire.host().write(std::vector<std::uint8_t>{0x42, 0x42, 0x42});
  sched.runUntilIdle();
  EXPECT_NE(host.bytes, record);
  EXPECT_GT(wire.host().counters().framingErrors, 0u);
  EXPECT_NE(device.bytes, (std::vector<std::uint8_t>{0x42, 0x42, 0x42}));
  EXPECT_EQ(wire.device().hostLineSettings(), serial8N1(19200));

  host = {};
  ASSERT_TRUE(wire.host().setLineSettings(serial8N1(9600)));
  sched.runFor(10ms);
  wire.device().write(record);
  sched.runUntilIdle();
  EXPECT_EQ(host.bytes, record);
}

TEST_F(SimWireTest, ReceiveBufferHoldsWhileNotReceivingThenDropsAndCounts) {
  auto c = config(115200);
  c.hostReceiveBuffer = 100;
  SimWire wire(sched, c);
  Received host;
  listen(wire.host(), host);
  wire.host().setReceiving(false);
  wire.device().write(counting(250));
  sched.runUntilIdle();
  EXPECT_TRUE(host.bytes.empty());
  EXPECT_EQ(wire.host().counters().bytesDroppedOverflow, 150u);
  wire.host().setReceiving(true);
  sched.runUntilIdle();
  EXPECT_EQ(host.bytes, counting(100));  // the oldest 100: the newest were lost on overrun
  EXPECT_EQ(host.calls, 1);              // delivered as one chunk
  EXPECT_EQ(wire.host().counters().bytesReceived, 100u);
}

TEST_F(SimWireTest, FlushInputDiscardsWaitingBytes) {
  SimWire wire(sched, config(115200));
  Received host;
  listen(wire.host(), host);
  wire.host().setReceiving(false);
  wire.device().write(counting(20));
  sched.runUntilIdle();
  ASSERT_TRUE(wire.host().flushInput());
  wire.host().setReceiving(true);
  sched.runUntilIdle();
  EXPECT_TRUE(host.bytes.empty());
}

TEST_F(SimWireTest, RtsAndDtrReachTheDeviceWithTheirInstants) {
  SimWire wire(sched, config());
  std::vector<std::pair<ModemControl, Instant>> seen;
  wire.device().onModemControl([&](ModemControl m, Instant at) { seen.emplace_back(m, at); });
  EXPECT_EQ(wire.device().modemControl(), (ModemControl{true, true}));  // raised on open
  sched.runUntil(kTimeZero + 3ms);
  ASSERT_TRUE(wire.host().setRts(false));
  sched.runUntil(kTimeZero + 1003ms);
  ASSERT_TRUE(wire.host().setDtr(false));
  ASSERT_TRUE(wire.host().setDtr(false));  // no change: no event
  sched.runUntilIdle();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].first, (ModemControl{false, true}));
  EXPECT_EQ(seen[0].second, kTimeZero + 3ms);
  EXPECT_EQ(seen[1].first, (ModemControl{false, false}));
  EXPECT_EQ(seen[1].second, kTimeZero + 1003ms);
  wire.device().setModemStatus(ModemStatus{true, true, true, false});
  EXPECT_EQ(wire.host().modemStatus(), (ModemStatus{true, true, true, false}));
}

TEST_F(SimWireTest, ThreeWireCableHasNoModemLines) {
  auto c = config();
  c.modemLines = false;
  SimWire wire(sched, c);
  const Status s = wire.host().setRts(true);
  EXPECT_EQ(s.code(), Errc::Unsupported);
  EXPECT_FALSE(wire.device().modemControl());
  EXPECT_FALSE(wire.host().modemStatus());
}

TEST_F(SimWireTest, ClosingEitherEndHangsUpTheOther) {
  SimWire wire(sched, config());
  Received host, device;
  listen(wire.host(), host);
  listen(wire.device(), device);
  sched.runUntil(kTimeZero + 7ms);
  wire.host().close();
  sched.runUntilIdle();
  ASSERT_EQ(device.hangups.size(), 1u);
  EXPECT_EQ(device.hangups[0].at, kTimeZero + 7ms);
  EXPECT_EQ(device.hangups[0].reason, "host closed the port");
  EXPECT_FALSE(wire.device().isOpen());
  wire.device().write(counting(5));
  EXPECT_EQ(wire.device().counters().bytesDiscardedNoPeer, 5u);
}

// --- faults ------------------------------------------------------------------

class SimWireFaults : public SimWireTest {
 protected:
  std::vector<std::uint8_t> run(const Fault& f, std::size_t n = 20) {
    SimWire wire(sched, config(115200));
    Received host;
    listen(wire.host(), host);
    wire.addFault(f);
    wire.device().write(counting(n));
    sched.runUntilIdle();
    fired = wire.firedFaults();
    stats = wire.stats(Direction::DeviceToHost);
    at = host.at;
    hangups = host.hangups;
    return host.bytes;
  }
  std::vector<FaultEvent> fired;
  LineStats stats;
  std::vector<Instant> at;
  std::vector<Hangup> hangups;
};

TEST_F(SimWireFaults, DropRemovesExactlyTheNamedBytes) {
  Fault f{FaultKind::DropBytes, Direction::DeviceToHost, 5};
  f.count = 3;
  auto got = run(f);
  auto expected = counting(20);
  expected.erase(expected.begin() + 5, expected.begin() + 8);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(stats.faultDropped, 3u);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].byteIndex, 5u);
}

TEST_F(SimWireFaults, FlipXorsTheMask) {
  Fault f{FaultKind::FlipBits, Direction::DeviceToHost, 2};
  f.flipMask = 0x81;
  auto got = run(f);
  auto expected = counting(20);
  expected[2] ^= 0x81;
  EXPECT_EQ(got, expected);
}

TEST_F(SimWireFaults, GarbageIsInsertedBeforeTheTriggerByte) {
  Fault f{FaultKind::InsertGarbage, Direction::DeviceToHost, 4};
  f.count = 6;
  auto got = run(f);
  ASSERT_EQ(got.size(), 26u);
  EXPECT_EQ(std::vector<std::uint8_t>(got.begin(), got.begin() + 4), std::vector<std::uint8_t>({0, 1, 2, 3}));
  const auto sent = counting(20);
  EXPECT_EQ(std::vector<std::uint8_t>(got.begin() + 10, got.end()),
            std::vector<std::uint8_t>(sent.begin() + 4, sent.end()));
  EXPECT_EQ(stats.faultInserted, 6u);
}

TEST_F(SimWireFaults, TruncateLosesTheRestOfThatWriteOnly) {
  SimWire wire(sched, config(115200));
  Received host;
  listen(wire.host(), host);
  wire.addFault(Fault{FaultKind::Truncate, Direction::DeviceToHost, 3});
  wire.device().write(counting(8));
  wire.device().write(std::vector<std::uint8_t>{0xAA, 0xBB});
  sched.runUntilIdle();
  EXPECT_EQ(host.bytes, (std::vector<std::uint8_t>{0, 1, 2, 0xAA, 0xBB}));
}

TEST_F(SimWireFaults, StallDelaysTheTriggerByteAndEverythingBehindIt) {
  Fault f{FaultKind::Stall, Direction::DeviceToHost, 10};
  f.stall = 250ms;
  auto got = run(f);
  EXPECT_EQ(got, counting(20));
  const LineSettings s = serial8N1(115200);
  EXPECT_EQ(at[9], s.charactersEnd(kTimeZero, 10));
  EXPECT_EQ(at[10], s.charactersEnd(s.charactersEnd(kTimeZero, 10) + 250ms, 1));
  EXPECT_EQ(at[19], s.charactersEnd(s.charactersEnd(kTimeZero, 10) + 250ms, 10));
}

TEST_F(SimWireFaults, HangUpAtAByteCutsTheLine) {
  auto got = run(Fault{FaultKind::HangUp, Direction::DeviceToHost, 7});
  EXPECT_EQ(got, counting(7));
  ASSERT_EQ(hangups.size(), 1u);
}

TEST_F(SimWireFaults, HangUpAtAnInstantNeedsNoTraffic) {
  SimWire wire(sched, config());
  Received host, device;
  listen(wire.host(), host);
  listen(wire.device(), device);
  Fault f{FaultKind::HangUp, Direction::DeviceToHost};
  f.atInstant = kTimeZero + 2s;
  f.label = "cable pulled";
  wire.addFault(f);
  sched.runUntilIdle();
  ASSERT_EQ(host.hangups.size(), 1u);
  ASSERT_EQ(device.hangups.size(), 1u);
  EXPECT_EQ(host.hangups[0].at, kTimeZero + 2s);
  EXPECT_NE(host.hangups[0].reason.find("cable pulled"), std::string::npos);
  EXPECT_EQ(wire.firedFaults().size(), 1u);
}

TEST_F(SimWireFaults, FaultAtAnInstantHitsTheFirstByteAtOrAfterIt) {
  SimWire wire(sched, config(9600));
  Received host;
  listen(wire.host(), host);
  Fault f{FaultKind::DropBytes, Direction::DeviceToHost};
  f.atInstant = kTimeZero + 5ms;  // byte 4 starts at 4.17 ms, byte 5 at 5.21 ms
  wire.addFault(f);
  wire.device().write(counting(10));
  sched.runUntilIdle();
  auto expected = counting(10);
  expected.erase(expected.begin() + 5);
  EXPECT_EQ(host.bytes, expected);
}

TEST_F(SimWireFaults, HostToDeviceFaultsLeaveTheOtherDirectionAlone) {
  SimWire wire(sched, config(115200));
  Received host, device;
  listen(wire.host(), host);
  listen(wire.device(), device);
  wire.addFault(Fault{FaultKind::DropBytes, Direction::HostToDevice, 0});
  wire.host().write(counting(3));
  wire.device().write(counting(3));
  sched.runUntilIdle();
  EXPECT_EQ(device.bytes, (std::vector<std::uint8_t>{1, 2}));
  EXPECT_EQ(host.bytes, counting(3));
}

TEST_F(SimWireFaults, SeededRandomFaultsAreReproducible) {
  auto once = [&](std::uint64_t seed) {
    VirtualScheduler s;
    SimWire wire(s, config(115200));
    Received host;
    listen(wire.host(), host);
    RandomFaults r;
    r.seed = seed;
    r.dropProbability = 0.01;
    r.flipProbability = 0.01;
    r.insertProbability = 0.01;
    wire.setRandomFaults(r);
    wire.device().write(counting(5000));
    s.runUntilIdle();
    return host.bytes;
  };
  const auto a = once(11), b = once(11), c = once(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, counting(5000));
}

}  // namespace
}  // namespace director::link
