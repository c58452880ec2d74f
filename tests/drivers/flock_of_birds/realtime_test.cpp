// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the driver session against the device model across a real pty pair in real time.
///        Four birds in group mode at 115200 baud and 100 Hz for 10 s: no record lost, the rate
///        within 1 %.
#include <gtest/gtest.h>

#include <map>

#include "drivers/flock_of_birds/session.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"
#include "io/pty.hpp"
#include "io/runner.hpp"
#include "io/serial_port.hpp"
#include "rig/devices/flock.hpp"

namespace director::fob {
namespace {

struct Track {
  std::uint64_t count = 0;
  Instant first{};
  Instant last{};
};

TEST(FobRealtime, FourBirdsInGroupModeOverAPtyForTenSeconds) {
  io::RealtimeRunner runner;
  const auto line = link::serial8N1(115200);
  Status status;
  auto pty = io::PtyDeviceLink::open(runner, line, "", {}, status);
  ASSERT_TRUE(status) << status.toString();

  // The forward model of the idle motion on the thesis rig's four birds.
  const auto subject = motion::ScriptedSubject::nominal(body::defaultRig(), motion::idleMotion());
  rig::SubjectBirdSource motion(subject);
  emu::FlockDevice device(runner, emu::FlockConfig::flock(4, false, 115200), motion);
  ASSERT_TRUE(device.attach(pty->device()).isOk());

  auto host = io::SerialPortHostEnd::open(runner, pty->path(), line, status);
  ASSERT_TRUE(status) << status.toString();
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 5s));

  SessionConfig config;
  config.configuration = Configuration::FlockOnePort;
  config.birds = 4;
  config.line = line;
  config.measurementRateHz = 100.0;
  // A shared two-core machine can stall a process for a few hundred ms; a
  // spurious reset would lose records, so the watchdog is generous here.
  config.watchdogTimeout = 1s;
  config.timings.afterReset = 300ms;  // OpenTracker's wait (§8); the emulator boots in 200 ms
  Session session(runner, *host, config);
  std::map<int, Track> tracks;
  std::string log;
  session.onSample([&](const Sample& s) {
    Track& t = tracks[s.address];
    if (t.count == 0) t.first = s.timing.firstByte;
    t.last = s.timing.firstByte;
    ++t.count;
  });
  session.onEvent([&](const device::Event& e) {
    log += e.describe() + "\n";
  });
  const Instant began = runner.now();
  ASSERT_TRUE(session.start().isOk());
  ASSERT_TRUE(runner.runUntil([&] { return session.protocolState() == SessionState::Running; }, 15s))
      << log;
  ::testing::Test::RecordProperty("init_ms", static_cast<int>((runner.now() - began) / 1ms));
  EXPECT_EQ(session.protocolCounters().softwareResets, 1u) << "a pty has no RTS: the software path";

  const Instant start = runner.now();
  runner.runUntil([&] { return runner.now() - start >= 10s; }, 12s);
  std::map<int, std::uint64_t> sent;
  for (int a : session.sensorAddresses()) sent[a] = device.recordsSent(a);
  // Records sent by now are on their way; give them time to arrive.
  runner.runUntil(
      [&] {
        for (int a : session.sensorAddresses()) {
          if (tracks[a].count < sent[a]) return false;
        }
        return true;
      },
      2s);

  for (int a : session.sensorAddresses()) {
    SCOPED_TRACE("bird " + std::to_string(a));
    const Track& t = tracks[a];
    EXPECT_GE(t.count, sent[a]) << "records lost";
    EXPECT_LE(t.count, device.recordsSent(a));
    ASSERT_GT(t.count, 900u);
    const double rate = static_cast<double>(t.count - 1) / toSeconds(t.last - t.first);
    EXPECT_NEAR(rate, 100.0, 1.0);
    ::testing::Test::RecordProperty("rate_bird" + std::to_string(a) + "_mHz",
                                    static_cast<int>(rate * 1000));
  }
  const ProtocolCounters c = session.protocolCounters();
  EXPECT_EQ(c.recordsLost, 0u) << log;
  EXPECT_EQ(c.bytesDiscarded, 0u);
  EXPECT_EQ(c.watchdogExpiries, 0u) << log;
  EXPECT_FALSE(device.status().lineSaturated);
  EXPECT_TRUE(session.stop());
  runner.runUntil([] { return false; }, 100ms);
}

}  // namespace
}  // namespace director::fob
