// SPDX-License-Identifier: MIT
// Ring 3: `director emulate eye` as a user runs it: a child process that
// prints `link eye <path>`, serves the driver session on that pty, applies
// a --fault, and exits 0 on SIGTERM; bad usage exits 2.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "drivers/eyetracker/session.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"

namespace director::eye {
namespace {

/// A child `director` with its stdout on a pipe (stderr goes to ours).
class Director {
 public:
  explicit Director(std::vector<std::string> args) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      std::string bin = DIRECTOR_BINARY;
      argv.push_back(bin.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
  }
  ~Director() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }

  /// The next line of stdout, waiting for it with poll() up to `timeout`.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[256];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// Sends `signal` and waits for the exit status (-1 if it did not exit normally).
  int stop(int signal) {
    kill(pid_, signal);
    return wait();
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  std::string buffer_;
};

TEST(EyeCli, EmulateEyeServesTheDriverAndStopsOnSigterm) {
  Director d(
      {"--log-level", "warn", "emulate", "eye", "--link", "pty", "--fault", "blink:200ms@300ms"});
  const auto line = d.readLine(std::chrono::seconds(5));
  ASSERT_TRUE(line);
  ASSERT_EQ(line->rfind("link eye /dev/pts/", 0), 0u) << *line;
  const std::string path = line->substr(std::string("link eye ").size());

  io::RealtimeRunner runner;
  Status status;
  auto host = io::openHostLink(runner, *io::LinkSpec::parse(path),
                               defaultLineSettings(EyeProtocol::Iscan), status);
  ASSERT_TRUE(host) << status.toString();
  EyeSession session(runner, *host, {});
  std::vector<EyeSample> samples;
  std::vector<EyeEvent> events;
  session.onSample([&](const EyeSample& s) { samples.push_back(s); });
  session.onEvent([&](const EyeEvent& e) { events.push_back(e); });
  ASSERT_TRUE(session.start());
  ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= 60; }, 5s)) << samples.size();
  EXPECT_GE(session.counters().trackLosses, 1u);  // the --fault blink
  EXPECT_EQ(session.counters().decoder.resyncs, 0u);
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
  EyeSession session(runner, *host, EyeSessionConfig{.protocol = EyeProtocol::Asl});
  std::vector<EyeSample> samples;
  session.onSample([&](const EyeSample& s) { samples.push_back(s); });
  ASSERT_TRUE(session.start());
  ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= 120; }, 5s)) << samples.size();
  EXPECT_EQ(session.counters().framesMissed, 0u);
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
