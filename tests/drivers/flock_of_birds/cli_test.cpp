// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: `director emulate flock` as a user runs it: start the program, read its `link
///        <unit> <path>` line, drive the flock with the session over the pty it printed, then stop
///        it with SIGINT.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/director_process.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "drivers/flock_of_birds/session.hpp"
#include "io/runner.hpp"
#include "io/serial_port.hpp"

namespace director::fob {
namespace {

using Director = testing::DirectorProcess;

TEST(FobCli, EmulateFlockServesAPtyUntilSigint) {
  const std::string link = "/tmp/director-fob-cli-test-" + std::to_string(getpid());
  Director emulator(
      {"--log-level", "warn", "emulate", "flock", "--birds", "2", "--link", "pty:" + link});
  const std::string line = emulator.readLine(10s).value_or("");
  ASSERT_EQ(line, "link 1 " + link);

  io::RealtimeRunner runner;
  Status status;
  auto host = io::SerialPortHostEnd::open(runner, link, link::serial8N1(115200), status);
  ASSERT_TRUE(status) << status.toString();
  SessionConfig config;
  config.configuration = Configuration::FlockOnePort;
  config.birds = 2;
  config.watchdogTimeout = 1s;
  config.timings.afterReset = 300ms;
  Session session(runner, *host, config);
  std::uint64_t samples = 0;
  session.onSample([&](const Sample&) { ++samples; });
  ASSERT_TRUE(session.start().isOk());
  ASSERT_TRUE(runner.runUntil([&] { return samples >= 100; }, 10s));
  EXPECT_EQ(session.info().model, "6DFOB");
  EXPECT_TRUE(session.stop());
  runner.runUntil([] { return false; }, 50ms);
  EXPECT_EQ(emulator.stop(SIGINT), 0);
  EXPECT_NE(access(link.c_str(), F_OK), 0) << "the symlink is removed on exit";
}

}  // namespace
}  // namespace director::fob
