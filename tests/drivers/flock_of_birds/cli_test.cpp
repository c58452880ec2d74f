// SPDX-License-Identifier: MIT
// Ring 3: `director emulate flock` as a user runs it: start the program,
// read its `link <unit> <path>` line, drive the flock with the session over
// the pty it printed, then stop it with SIGINT.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "drivers/flock_of_birds/session.hpp"
#include "io/runner.hpp"
#include "io/serial_port.hpp"

namespace director::fob {
namespace {

/// A child process whose stdout we read line by line.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (stdout_) fclose(stdout_);
  }
  std::string readLine() {
    char buf[512];
    if (!stdout_ || !fgets(buf, sizeof buf, stdout_)) return {};
    std::string s(buf);
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }
  /// SIGINT, then the exit status (or -1).
  int interrupt() {
    kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
  bool waited_ = false;
};

TEST(FobCli, EmulateFlockServesAPtyUntilSigint) {
  const std::string link = "/tmp/director-fob-cli-test-" + std::to_string(getpid());
  Child emulator({DIRECTOR_BIN, "--log-level", "warn", "emulate", "flock", "--birds", "2", "--link",
                  "pty:" + link});
  const std::string line = emulator.readLine();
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
  session.stop();
  runner.runUntil([] { return false; }, 50ms);
  EXPECT_EQ(emulator.interrupt(), 0);
  EXPECT_NE(access(link.c_str(), F_OK), 0) << "the symlink is removed on exit";
}

}  // namespace
}  // namespace director::fob
