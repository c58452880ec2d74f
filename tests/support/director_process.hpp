// SPDX-License-Identifier: MIT
/// @file
/// @brief The `director` program as a child process for the CLI tests
///        (ring 3/4): its stdout on a pipe, read line by line with a
///        deadline (never a sleep), stopped by a signal.
///
/// The test target defines DIRECTOR_BINARY (the program's path).
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <future>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace director::testing {

/// A child `director` with its stdout on a pipe (stderr goes to ours).
class DirectorProcess {
 public:
  /// `withStdin`: its standard input is a pipe (writeLine, closeStdin);
  /// otherwise it inherits ours.
  explicit DirectorProcess(std::vector<std::string> args, bool withStdin = false) {
    int fds[2];
    int in[2] = {-1, -1};
    if (pipe(fds) != 0) return;
    if (withStdin && pipe(in) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      if (withStdin) {
        dup2(in[0], STDIN_FILENO);
        close(in[0]);
        close(in[1]);
      }
      std::vector<char*> argv;
      std::string bin = DIRECTOR_BINARY;  // the test target defines it
      argv.push_back(bin.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
    if (withStdin) {
      close(in[0]);
      in_ = in[1];
    }
  }
  ~DirectorProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
    closeStdin();
  }
  DirectorProcess(const DirectorProcess&) = delete;
  DirectorProcess& operator=(const DirectorProcess&) = delete;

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
      if (left.count() < 0) return std::nullopt;
      // With less than a millisecond left, one look at what has arrived.
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  [[nodiscard]] pid_t pid() const { return pid_; }
  /// Writes `line` and a newline to its standard input.
  bool writeLine(const std::string& line) {
    const std::string text = line + "\n";
    return in_ >= 0 && write(in_, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  }
  void closeStdin() {
    if (in_ >= 0) close(in_);
    in_ = -1;
  }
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
  int in_ = -1;
  bool exited_ = false;
  std::string buffer_;
};

/// What a finished `director` run printed and how it exited.
struct DirectorRun {
  int exit = -1;  ///< the exit status; -1 if it did not exit (a signal)
  std::string out;
  std::string err;
};

/// Runs `director args...` to its end with stdout and stderr captured
/// (through files: no pipe can fill up), killing it after `timeout`.
inline DirectorRun runDirector(std::vector<std::string> args,
                               std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  const std::string base =
      "/tmp/director-run-" + std::to_string(getpid()) + "-" +
      std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
  const std::string outPath = base + ".out";
  const std::string errPath = base + ".err";
  DirectorRun run;
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(outPath.c_str(), "w", stdout) || !freopen(errPath.c_str(), "w", stderr))
      _exit(126);
    std::vector<char*> argv;
    std::string bin = DIRECTOR_BINARY;
    argv.push_back(bin.data());
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  // A thread blocks in waitpid; this one waits for it with a deadline.
  std::promise<int> exited;
  std::future<int> result = exited.get_future();
  std::thread waiter([pid, &exited] {
    int status = 0;
    waitpid(pid, &status, 0);
    exited.set_value(status);
  });
  if (result.wait_for(timeout) != std::future_status::ready) kill(pid, SIGKILL);
  const int status = result.get();
  waiter.join();
  run.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  run.out = slurp(outPath);
  run.err = slurp(errPath);
  std::remove(outPath.c_str());
  std::remove(errPath.c_str());
  return run;
}

/// The resident set of process `pid` in bytes (VmRSS of /proc/PID/status), 0 if gone.
inline std::size_t residentBytes(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

}  // namespace director::testing
