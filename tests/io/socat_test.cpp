// SPDX-License-Identifier: MIT
/// @file
/// @brief Interop: a socat-made pty pair in the path. The emulator side is our pty master; socat
///        opens our slave and bridges it to a new pty pair of its own, whose far end (a symlink)
///        the host opens: device end ─ master ═ slave ─ socat ─ socat's master ═ socat's slave ─
///        host end
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "io/pty.hpp"
#include "io/serial_port.hpp"
#include "tests/io/io_test_support.hpp"

extern char** environ;

namespace director::io {
namespace {

using test::collect;
using test::Collected;
using test::everyByteValue;

/// A child process we started, ended by its own pid.
struct Child {
  pid_t pid = -1;
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

TEST(SocatInterop, BytesPassIntactThroughASocatPtyPair) {
  RealtimeRunner runner;
  const auto settings = link::serial8N1(921600);
  Status status;
  DeviceLinkOptions options;
  options.waitForReconnect = false;
  auto pty = PtyDeviceLink::open(runner, settings, {}, options, status);
  ASSERT_TRUE(status) << status.toString();

  const std::string farEnd = "/tmp/director-socat-" + std::to_string(::getpid());
  std::filesystem::remove(farEnd);
  const std::string left = "FILE:" + pty->slavePath() + ",rawer";
  const std::string right = "PTY,link=" + farEnd + ",rawer";
  std::vector<std::string> args{"socat", "-b", "65536", left, right};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child socat;
  ASSERT_EQ(::posix_spawnp(&socat.pid, "socat", nullptr, nullptr, argv.data(), environ), 0)
      << "socat is installed by ci/setup";

  // socat opening our slave is an event the device end sees; the far end's
  // symlink appearing is checked by a timer on the runner (no sleeping).
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 5s));
  PeriodicTimer check(runner);
  bool linked = false;
  check.startHz(runner.now(), 200.0, [&](std::int64_t, Instant) {
    linked = std::filesystem::exists(farEnd);
    if (linked) check.stop();
  });
  ASSERT_TRUE(runner.runUntil([&] { return linked; }, 5s)) << "socat did not create " << farEnd;

  auto host = SerialPortHostEnd::open(runner, farEnd, settings, status);
  ASSERT_TRUE(status) << status.toString();
  Collected atHost, atDevice;
  collect(*host, atHost);
  collect(pty->device(), atDevice);
  const auto down = everyByteValue(4096);
  const auto up = everyByteValue(5000);
  pty->device().write(down);
  host->write(up);
  ASSERT_TRUE(runner.runUntil(
      [&] { return atHost.bytes.size() >= down.size() && atDevice.bytes.size() >= up.size(); },
      10s))
      << "host got " << atHost.bytes.size() << ", device got " << atDevice.bytes.size();
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_EQ(atDevice.bytes, up);

  // Ending socat closes our slave: the device end sees the hang-up.
  Collected hangups;
  pty->onHangup([&](const link::Hangup& h) { hangups.hangups.push_back(h); });
  ::kill(socat.pid, SIGTERM);
  ::waitpid(socat.pid, nullptr, 0);
  socat.pid = -1;
  EXPECT_TRUE(runner.runUntil([&] { return !hangups.hangups.empty(); }, 5s));
}

}  // namespace
}  // namespace director::io
