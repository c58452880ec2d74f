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
#include <optional>
#include <string>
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
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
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

}  // namespace director::testing
