// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: `director emulate eye` as a user runs it: a child process that prints `link eye
///        <path>`, serves the driver session on that pty, applies a --fault, and exits 0 on
///        SIGTERM; bad usage exits 2.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/director_process.hpp"

#include <chrono>
#include <string>
#include <vector>

#include "drivers/eyetracker/session.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"

namespace director::eye {
namespace {

using Director = testing::DirectorProcess;

TEST(EyeCli, EmulateEyeServesTheDriverAndStopsOnSigterm) {
  Director d(
      {"--log-level", "warn", "emulate", "eye", "--link", "pty", "--fault", "blink@300ms:for=200ms"});
  const auto line = d.readLine(std::chrono::seconds(5));
  ASSERT_TRUE(line);
  ASSERT_EQ(line->rfind("link eye /dev/pts/", 0), 0u) << *line;
  const std::string path = line->substr(std::string("link eye ").size());

  io::RealtimeRunner runner;
  Status status;
  auto host = io::openHostLink(runner, *io::LinkSpec::parse(path),
                               defaultLineSettings(EyeProtocol::Iscan), status);
  ASSERT_TRUE(host) << status.toString();
  Session session(runner, *host, {});
  std::vector<EyeSample> samples;
  std::vector<device::Event> events;
  session.onSample([&](const EyeSample& s) { samples.push_back(s); });
  session.onEvent([&](const device::Event& e) { events.push_back(e); });
  ASSERT_TRUE(session.start());
  ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= 60; }, 5s)) << samples.size();
  EXPECT_GE(session.protocolCounters().trackLosses, 1u);  // the --fault blink
  EXPECT_EQ(session.protocolCounters().decoder.resyncs, 0u);
  ASSERT_TRUE(samples.back().gazeSignal() || samples.back().lossOfTrack);
  EXPECT_EQ(d.stop(SIGTERM), 0);
}

TEST(EyeCli, AslAtAnotherRateOnASymlinkedPty) {
  const std::string link = "/tmp/director-eye-cli-test-" + std::to_string(getpid());
  Director d({"--log-level", "warn", "emulate", "eye", "--protocol", "asl", "--rate", "120",
              "--link", "pty:" + link});
  const auto line = d.readLine(std::chrono::seconds(5));
  ASSERT_TRUE(line);
  EXPECT_EQ(*line, "link eye " + link);
  io::RealtimeRunner runner;
  Status status;
  auto host = io::openHostLink(runner, *io::LinkSpec::parse("serial:" + link),
                               defaultLineSettings(EyeProtocol::Asl), status);
  ASSERT_TRUE(host) << status.toString();
  Session session(runner, *host, SessionConfig{.protocol = EyeProtocol::Asl});
  std::vector<EyeSample> samples;
  session.onSample([&](const EyeSample& s) { samples.push_back(s); });
  ASSERT_TRUE(session.start());
  ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= 120; }, 5s)) << samples.size();
  EXPECT_EQ(session.protocolCounters().framesMissed, 0u);
  EXPECT_EQ(d.stop(SIGINT), 0);
}

TEST(EyeCli, BadUsageExitsTwoWithAReason) {
  EXPECT_EQ(Director({"emulate", "eye", "--rate", "100"}).wait(), 2);
  // 240 Hz of 12-byte records does not fit 9600 baud.
  EXPECT_EQ(
      Director({"emulate", "eye", "--protocol", "asl", "--rate", "240", "--baud", "9600"}).wait(),
      2);
  EXPECT_EQ(Director({"emulate", "eye", "--channels", "pupil_h,nose"}).wait(), 2);
  EXPECT_EQ(Director({"emulate", "eye", "--raw-motion", "/nonexistent/eye.txt"}).wait(), 2);
  EXPECT_EQ(Director({"emulate", "eye", "--motion", "no-such-motion"}).wait(), 2);
  EXPECT_EQ(Director({"emulate", "eye", "--fault", "sneeze"}).wait(), 2);
  EXPECT_EQ(Director({"emulate", "eye", "--link", "carrier-pigeon"}).wait(), 2);
}

}  // namespace
}  // namespace director::eye
