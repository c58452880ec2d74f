// SPDX-License-Identifier: MIT
/// @file
/// @brief Hostile and careless clients of a Body Model Server, each on a
///        thread of its own with plain blocking-or-polled POSIX sockets (not
///        the server's runner), for the fairness tests and the soak
///        (bench/server/soak.cpp): POLL floods that read or do not, clients
///        that connect and drop, sockets that connect and say nothing, and
///        readers that stall.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/bms/wire.hpp"
#include "core/random.hpp"

namespace director::testing {

/// One `status DEVICE: ...` line of `director serve --status`.
struct ServeStatus {
  std::string device;  ///< flock, glove-left, glove-right, eye
  double rateHz = 0;   ///< over the last status window (per bird for the flock)
  std::uint64_t records = 0;
  std::uint64_t resyncs = 0;
  std::uint64_t resets = 0;
  std::uint64_t lost = 0;
};

/// "status flock: running, 100.0 Hz, records 1234, resyncs 0, discarded 0,
/// resets 0, lost 0, watchdog 0" (apps/director/cmd_serve.cpp; fields after
/// `lost` are not read); nullopt for other lines.
inline std::optional<ServeStatus> parseServeStatus(const std::string& line) {
  static const std::regex pattern(
      R"(status ([a-z-]+): [^,]*, ([0-9.]+) Hz, records (\d+), resyncs (\d+), discarded \d+, )"
      R"(resets (\d+), lost (\d+)(, .*)?)");
  std::smatch m;
  if (!std::regex_match(line, m, pattern)) return std::nullopt;
  return ServeStatus{m[1],
                     std::stod(m[2]),
                     std::stoull(m[3]),
                     std::stoull(m[4]),
                     std::stoull(m[5]),
                     std::stoull(m[6])};
}

/// A connected TCP socket to 127.0.0.1:port (fd -1 if it failed).
class PlainSocket {
 public:
  explicit PlainSocket(std::uint16_t port, int receiveBuffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return;
    if (receiveBuffer > 0)
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receiveBuffer, sizeof receiveBuffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~PlainSocket() { reset(); }
  PlainSocket(const PlainSocket&) = delete;
  PlainSocket& operator=(const PlainSocket&) = delete;
  PlainSocket(PlainSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] bool ok() const { return fd_ >= 0; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// Sends all of `data`, waiting for room at most `patience`; false if
  /// it could not (the peer does not read, or went away).
  bool send(const bytes::Bytes& data, std::chrono::milliseconds patience) {
    std::size_t done = 0;
    const auto end = std::chrono::steady_clock::now() + patience;
    while (done < data.size()) {
      const ssize_t n =
          ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return false;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, static_cast<int>(left.count()));
    }
    return true;
  }
  /// Reads and discards what has arrived; bytes read, -1 at end or error.
  long drain() {
    std::uint8_t buffer[16 * 1024];
    long total = 0;
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
      if (n > 0) {
        total += n;
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) return total > 0 ? total : -1;
      return total;
    }
  }

 private:
  int fd_ = -1;
};

/// Counts of what the abusive clients did.
struct AbuseCounts {
  std::atomic<std::uint64_t> pollsSent{0};
  std::atomic<std::uint64_t> bytesRead{0};
  std::atomic<std::uint64_t> connections{0};
  std::atomic<std::uint64_t> refused{0};  ///< connections that failed
};

/// Runs abusive clients on threads until stop() (or destruction). The
/// threads run at nice 19: the server under test is to divide its own
/// thread's time fairly between connections, and a test on a two-core
/// machine should measure that, not how the kernel shares the CPU between
/// the server and a dozen spinning client threads in the same process (a
/// remote attacker spends its own CPU).
class Abuse {
 public:
  explicit Abuse(std::uint16_t port) : port_(port) {}
  ~Abuse() { stop(); }
  Abuse(const Abuse&) = delete;
  Abuse& operator=(const Abuse&) = delete;

  /// A client in polled mode that sends POLLs as fast as the server takes
  /// them, 1024 per write; `reading`: it reads (and drops) what comes back,
  /// else it never reads.
  void flood(bool reading) {
    threads_.emplace_back([this, reading] {
      lowerPriority();
      PlainSocket s(port_);
      if (!s.ok()) {
        ++counts.refused;
        return;
      }
      ++counts.connections;
      const bms::Hello hello{1, {body::kMaskAll, 0, bms::Mode::Polled}};
      s.send(bms::encode(hello), std::chrono::milliseconds(500));
      bytes::Bytes polls;
      const bytes::Bytes one = bms::encode(bms::Poll{});
      for (int i = 0; i < 1024; ++i) polls.insert(polls.end(), one.begin(), one.end());
      while (!stopping_) {
        if (s.send(polls, std::chrono::milliseconds(50))) counts.pollsSent += 1024;
        if (reading) {
          const long n = s.drain();
          if (n < 0) break;
          counts.bytesRead += static_cast<std::uint64_t>(n);
        }
      }
    });
  }

  /// Clients that connect and drop, `perSecond` of them: most send HELLO
  /// first, every fourth says nothing, every tenth stops mid-HELLO.
  void churn(double perSecond, std::uint64_t seed = 1) {
    threads_.emplace_back([this, perSecond, seed] {
      lowerPriority();
      Rng rng(seed);
      const auto period = std::chrono::duration<double>(1.0 / perSecond);
      auto next = std::chrono::steady_clock::now();
      for (std::uint64_t n = 0; !stopping_; ++n) {
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
        {
          PlainSocket s(port_);
          if (!s.ok()) {
            ++counts.refused;
          } else {
            ++counts.connections;
            if (n % 10 == 9) {
              const bytes::Bytes half = {0x01, 0x00, 0x00, 0x14, 'B', 'M'};
              s.send(half, std::chrono::milliseconds(100));
            } else if (n % 4 != 3) {
              const bms::Hello hello{1, {body::kMaskTOR, 50'000, bms::Mode::Stream}};
              s.send(bms::encode(hello), std::chrono::milliseconds(100));
              if (rng.chance(0.5)) s.drain();
            }
          }
        }
        waitUntil(next);
      }
    });
  }

  /// `count` sockets that connect and never send a byte, held until stop().
  void silent(int count) {
    threads_.emplace_back([this, count] {
      lowerPriority();
      std::vector<PlainSocket> held;
      for (int i = 0; i < count && !stopping_; ++i) {
        held.emplace_back(port_);
        if (held.back().ok()) {
          ++counts.connections;
        } else {
          ++counts.refused;
        }
      }
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_.load(); });
    });
  }

  /// A stream client at `rateHz` that reads for `readFor`, then stops
  /// reading for `stallFor`, over and over, with a small receive buffer.
  void staller(double rateHz, std::chrono::milliseconds readFor,
               std::chrono::milliseconds stallFor) {
    threads_.emplace_back([this, rateHz, readFor, stallFor] {
      lowerPriority();
      PlainSocket s(port_, 16 * 1024);
      if (!s.ok()) {
        ++counts.refused;
        return;
      }
      ++counts.connections;
      const bms::Hello hello{
          1, {body::kMaskAll, static_cast<std::uint32_t>(rateHz * 1000), bms::Mode::Stream}};
      s.send(bms::encode(hello), std::chrono::milliseconds(500));
      while (!stopping_) {
        const auto readUntil = std::chrono::steady_clock::now() + readFor;
        while (!stopping_ && std::chrono::steady_clock::now() < readUntil) {
          pollfd p{s.fd(), POLLIN, 0};
          ::poll(&p, 1, 20);
          const long n = s.drain();
          if (n < 0) return;
          counts.bytesRead += static_cast<std::uint64_t>(n);
        }
        waitUntil(std::chrono::steady_clock::now() + stallFor);
      }
    });
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
    threads_.clear();
  }

  AbuseCounts counts;

 private:
  /// nice 19 for the calling thread only (Linux: a thread's own priority).
  static void lowerPriority() {
    (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 19);
  }
  /// Blocks until `t` or stop(), on a condition variable (no sleeping).
  void waitUntil(std::chrono::steady_clock::time_point t) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait_until(lock, t, [this] { return stopping_.load(); });
  }

  std::uint16_t port_;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::thread> threads_;
};

}  // namespace director::testing
