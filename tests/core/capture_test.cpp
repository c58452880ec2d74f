// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/capture/capture.hpp: Byte captures.
#include "core/capture/capture.hpp"

#include <gtest/gtest.h>

#include "core/capture/tap.hpp"
#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"

namespace director::capture {
namespace {

using link::Direction;

std::vector<Event> sample() {
  return {
      Event{kTimeZero + 1ms, EventKind::LineSettings, Direction::HostToDevice, {'3', '8', '4', '0', '0', ' ', '8', 'N', '1'}},
      Event{kTimeZero + 2ms, EventKind::Bytes, Direction::HostToDevice, {0x4F, 0x01}},
      Event{kTimeZero + 2'600'000ns, EventKind::Bytes, Direction::DeviceToHost, {0x03, 0x43}},
      Event{kTimeZero + 3ms, EventKind::Hangup, Direction::DeviceToHost, {'b', 'y', 'e'}},
  };
}

TEST(Capture, EncodeDecodeRoundTrip) {
  Header header{{"device", "flock"}, {"line", "38400 8N1"}};
  bytes::Bytes file = encodeHeader(header);
  for (const auto& e : sample()) appendEvent(file, e);
  std::string error;
  const auto decoded = decode(file, &error);
  ASSERT_TRUE(decoded) << error;
  EXPECT_EQ(decoded->header, header);
  EXPECT_EQ(decoded->events, sample());
  EXPECT_FALSE(decoded->problem);
}

TEST(Capture, TornTailKeepsEveryCompleteEvent) {
  bytes::Bytes file = encodeHeader({});
  for (const auto& e : sample()) appendEvent(file, e);
  file.resize(file.size() - 3);
  const auto decoded = decode(file);
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->events.size(), 3u);
  ASSERT_TRUE(decoded->problem);
  EXPECT_NE(decoded->problem->find("torn tail"), std::string::npos);
}

TEST(Capture, RejectsFilesThatAreNotCaptures) {
  std::string error;
  EXPECT_FALSE(decode(bytes::Bytes{'h', 'e', 'l', 'l', 'o'}, &error));
  EXPECT_NE(error.find("magic"), std::string::npos);
}

TEST(Capture, TextFormShowsInstantDirectionAndHex) {
  Capture c{{{"device", "flock"}}, sample(), std::nullopt};
  EXPECT_EQ(formatCapture(c),
            "# device: flock\n"
            "     0.000000000  H>D  -- line 38400 8N1\n"
            "     0.001000000  H>D  4F 01\n"
            "     0.001600000  D>H  03 43\n"
            "     0.002000000  D>H  -- hang-up: bye\n");
}

TEST(Capture, CoalesceJoinsCloseBytesOfOneDirection) {
  std::vector<Event> e{
      {kTimeZero, EventKind::Bytes, Direction::DeviceToHost, {1}},
      {kTimeZero + 80us, EventKind::Bytes, Direction::DeviceToHost, {2}},
      {kTimeZero + 160us, EventKind::Bytes, Direction::DeviceToHost, {3}},
      {kTimeZero + 170us, EventKind::Bytes, Direction::HostToDevice, {9}},
      {kTimeZero + 5ms, EventKind::Bytes, Direction::DeviceToHost, {4}},
  };
  const auto joined = coalesce(e, 100us);
  ASSERT_EQ(joined.size(), 3u);
  EXPECT_EQ(joined[0].data, (bytes::Bytes{1, 2, 3}));
  EXPECT_EQ(joined[0].at, kTimeZero);
}

TEST(TapHostEnd, RecordsBothDirectionsAndLineChanges) {
  VirtualScheduler sched;
  link::SimWireConfig config;
  config.device = link::serial8N1(115200);
  config.host = link::serial8N1(115200);
  link::SimWire wire(sched, config);
  MemorySink sink;
  TapHostEnd tap(wire.host(), sched, sink);
  tap.onReceive([](std::span<const std::uint8_t>, Instant) {});
  wire.device().onReceive([&](std::span<const std::uint8_t> b, Instant) {
    if (b[0] == 0x42) wire.device().write(std::vector<std::uint8_t>{0x80, 0x01});
  });
  ASSERT_TRUE(tap.setRts(false));
  tap.write(std::vector<std::uint8_t>{0x42});
  sched.runUntilIdle();
  const auto events = coalesce(sink.events, 1ms);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, EventKind::ModemControl);
  EXPECT_EQ(events[0].text(), "RTS=0 DTR=1");
  EXPECT_EQ(events[1].data, (bytes::Bytes{0x42}));
  EXPECT_EQ(events[2].direction, Direction::DeviceToHost);
  EXPECT_EQ(events[2].data, (bytes::Bytes{0x80, 0x01}));
}

}  // namespace
}  // namespace director::capture
