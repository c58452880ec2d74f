// SPDX-License-Identifier: MIT
/// @file
/// @brief A ser2net (Debian 12: 4.3.11) started and ended by a test, on a free loopback port, with
///        the YAML configuration a test gives it.
#pragma once

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

namespace director::io::test {

/// A TCP port nobody listens on now (the kernel's pick for port 0). ser2net
/// cannot be told to pick one itself and say which, so the port is chosen
/// here and handed to it; a test retries if another process takes it first.
inline std::uint16_t freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof a;
  std::uint16_t port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) == 0) {
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

class Ser2net {
 public:
  /// `connections`: the YAML after the header, with ${PORT} for the
  /// accepter's port.
  explicit Ser2net(std::string connections) : yaml_(std::move(connections)) {}
  ~Ser2net() { stop(); }

  /// Starts ser2net and waits until it says "Ready" (-r: printed once its
  /// accepters listen). A probe connection would not do: ser2net takes it
  /// for its one user and turns the real client away ("Port already in
  /// use") until it has seen the probe leave.
  ::testing::AssertionResult start() {
    const std::string base =
        (std::filesystem::temp_directory_path() /
         ("director-ser2net-" + std::to_string(::getpid()) + "-" + std::to_string(instance()++)))
            .string();
    config_ = base + ".yaml";
    log_ = base + ".log";
    port_ = freeLoopbackPort();
    std::string text = yaml_;
    for (auto at = text.find("${PORT}"); at != std::string::npos; at = text.find("${PORT}")) {
      text.replace(at, 7, std::to_string(port_));
    }
    std::ofstream(config_) << "%YAML 1.1\n---\n" << text;
    // -n: stay in the foreground; -r: say "Ready"; -u: no UUCP lock files.
    std::vector<std::string> args{"ser2net", "-n", "-r", "-u", "-c", config_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) return ::testing::AssertionFailure() << "pipe2 failed";
    ready_ = out[0];
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = ::posix_spawnp(&pid_, "ser2net", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    if (rc != 0) {
      pid_ = -1;
      return ::testing::AssertionFailure() << "cannot start ser2net (ci/setup installs it)";
    }
    std::string said;
    for (char c = 0; said.find("Ready\n") == std::string::npos;) {
      pollfd p{ready_, POLLIN, 0};
      if (::poll(&p, 1, 5000) <= 0 || ::read(ready_, &c, 1) != 1) {
        return ::testing::AssertionFailure()
               << "ser2net did not get ready on port " << port_ << ": " << said << log();
      }
      said += c;
    }
    return ::testing::AssertionSuccess();
  }

  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    ::close(ready_);
    ready_ = -1;
    std::filesystem::remove(config_);
    std::filesystem::remove(log_);
  }

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  static int& instance() {
    static int n = 0;
    return n;
  }
  std::string yaml_;
  std::string config_;
  std::string log_;
  std::uint16_t port_ = 0;
  pid_t pid_ = -1;
  int ready_ = -1;  ///< ser2net's stdout, kept open while it runs
};

}  // namespace director::io::test
