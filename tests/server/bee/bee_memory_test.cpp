// SPDX-License-Identifier: MIT
/// @file
/// @brief `director bee` under abuse, measured from outside as a user would see it (its resident
///        set in /proc): a client that writes commands and never reads, a hundred clients that ask
///        for frames and never read, hundreds of connections holding half a 1 MiB line, and clients
///        holding half a line after a good one. Memory stays within the documented bounds
///        (docs/limits.md) and returns to where it was once they leave.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/director_process.hpp"

namespace director::beeserver {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr std::size_t kMiB = 1 << 20;

/// A non-blocking client socket; sends what the kernel takes.
class RawSocket {
 public:
  explicit RawSocket(std::uint16_t port, int sendBuffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (sendBuffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &sendBuffer, sizeof sendBuffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  [[nodiscard]] bool connected() const { return connected_; }
  [[nodiscard]] int fd() const { return fd_; }
  /// Sends from `data` at `offset` what the kernel takes now; the new offset.
  std::size_t sendSome(const std::string& data, std::size_t offset) {
    while (offset < data.size()) {
      const ssize_t n = ::send(fd_, data.data() + offset, data.size() - offset, MSG_NOSIGNAL);
      if (n <= 0) break;
      offset += static_cast<std::size_t>(n);
    }
    return offset;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

struct Bee {
  Bee() : process({"--log-level", "warn", "bee", "--listen", "127.0.0.1:0"}) {
    const auto line = process.readLine(10s);
    std::smatch m;
    if (line && std::regex_match(*line, m, std::regex(R"(listening 127\.0\.0\.1:(\d+))"))) {
      port = static_cast<std::uint16_t>(std::stoi(m[1]));
    }
  }
  [[nodiscard]] std::size_t rss() const { return testing::residentBytes(process.pid()); }

  /// Runs `step` (which sends what it can) for `duration`, waking whenever
  /// one of `sockets` can take more or every 50 ms, and returns the largest
  /// resident set seen meanwhile.
  std::size_t peakWhile(Clock::duration duration, const std::vector<RawSocket*>& sockets,
                        const std::function<void()>& step) {
    std::size_t peak = rss();
    const auto end = Clock::now() + duration;
    std::vector<pollfd> fds;
    for (RawSocket* s : sockets) fds.push_back({s->fd(), POLLOUT, 0});
    while (Clock::now() < end) {
      step();
      ::poll(fds.data(), fds.size(), 50);
      peak = std::max(peak, rss());
    }
    return peak;
  }

  /// Waits (sampling every 100 ms, up to `timeout`) for the resident set to
  /// come down to `limit`; returns the last sample.
  std::size_t settlesTo(std::size_t limit, Clock::duration timeout) const {
    const auto end = Clock::now() + timeout;
    std::size_t now = rss();
    while (now > limit && Clock::now() < end) {
      ::poll(nullptr, 0, 100);
      now = rss();
    }
    return now;
  }

  testing::DirectorProcess process;
  std::uint16_t port = 0;
};

std::string mib(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / kMiB);
  return text;
}

TEST(BeeMemory, AbusiveClientsAreBoundedAndMemoryReturnsWhenTheyLeave) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's quarantine and shadow memory make a resident set meaningless";
#endif
  Bee bee;
  ASSERT_NE(bee.port, 0);
  {  // warm up: one ordinary session
    RawSocket warm(bee.port);
    warm.sendSome("frames on\nfly 3 0.5 0.5 0.5 0.5\nquit\n", 0);
    bee.peakWhile(300ms, {}, [] {});
  }
  bee.peakWhile(200ms, {}, [] {});
  const std::size_t baseline = bee.rss();
  ASSERT_GT(baseline, 0u);
  std::vector<std::size_t> peaks;

  // 1. "x\n" over and over, never reading the replies: the bee's answer
  //    to each is 50 times its size.
  {
    const std::string flood = [] {
      std::string f;
      for (int i = 0; i < 3'300'000; ++i) f += "x\n";
      return f;
    }();
    RawSocket writer(bee.port, 64 * 1024);
    ASSERT_TRUE(writer.connected());
    std::size_t sent = 0;
    const std::size_t peak =
        bee.peakWhile(2s, {&writer}, [&] { sent = writer.sendSome(flood, sent); });
    EXPECT_LT(peak, baseline + 8 * kMiB) << "peak " << mib(peak) << " from " << mib(baseline);
    EXPECT_LT(sent, flood.size() / 4) << "the bee kept reading a client that reads nothing";
    peaks.push_back(peak);
  }

  // 2. A hundred clients ask for frames and never read: 32 are served
  //    (each at most 64 KiB of frames waiting), the rest told it is full.
  {
    std::vector<std::unique_ptr<RawSocket>> viewers;
    std::vector<RawSocket*> all;
    for (int i = 0; i < 100; ++i) {
      viewers.push_back(std::make_unique<RawSocket>(bee.port));
      viewers.back()->sendSome("frames on\n", 0);
      all.push_back(viewers.back().get());
    }
    const std::size_t peak = bee.peakWhile(2s, {}, [] {});
    EXPECT_LT(peak, baseline + 12 * kMiB) << "peak " << mib(peak) << " from " << mib(baseline);
    peaks.push_back(peak);
  }

  // 3. Hundreds of connections each sending half of a 1 MiB line: at most
  //    8 of them wait for a first line at once, the oldest is closed.
  {
    const std::string half(kMiB - 16, 'a');
    std::vector<std::unique_ptr<RawSocket>> holders;
    std::vector<std::size_t> sent;
    for (int i = 0; i < 300; ++i) {
      holders.push_back(std::make_unique<RawSocket>(bee.port));
      sent.push_back(holders.back()->sendSome(half, 0));
    }
    const std::size_t peak = bee.peakWhile(2s, {}, [&] {
      for (std::size_t i = 0; i < holders.size(); ++i)
        sent[i] = holders[i]->sendSome(half, sent[i]);
    });
    EXPECT_LT(peak, baseline + 24 * kMiB) << "peak " << mib(peak) << " from " << mib(baseline);
    peaks.push_back(peak);
  }

  // 4. Clients that sent one good line, then half of a 1 MiB line: each
  //    of the 32 holds at most its line (docs/limits.md).
  {
    const std::string line = "stop\n" + std::string(kMiB - 16, ' ');
    std::vector<std::unique_ptr<RawSocket>> holders;
    std::vector<std::size_t> sent;
    for (int i = 0; i < 40; ++i) {
      holders.push_back(std::make_unique<RawSocket>(bee.port));
      sent.push_back(holders.back()->sendSome(line, 0));
    }
    const std::size_t peak = bee.peakWhile(2s, {}, [&] {
      for (std::size_t i = 0; i < holders.size(); ++i)
        sent[i] = holders[i]->sendSome(line, sent[i]);
    });
    EXPECT_LT(peak, baseline + 48 * kMiB) << "peak " << mib(peak) << " from " << mib(baseline);
    peaks.push_back(peak);
  }

  // Everyone has left: the memory is given back.
  const std::size_t after = bee.settlesTo(baseline + 2 * kMiB, 5s);
  EXPECT_LE(after, baseline + 2 * kMiB) << "after " << mib(after) << ", baseline " << mib(baseline);
  // The figures (docs/limits.md): the resident set before, at each abuse's peak, after.
  std::printf("bee resident set: %s at rest; peaks", mib(baseline).c_str());
  for (const std::size_t p : peaks) std::printf(" %s", mib(p).c_str());
  std::printf("; %s once they left\n", mib(after).c_str());
  // And the bee still answers.
  RawSocket last(bee.port);
  last.sendSome("stop\n", 0);
  std::string reply;
  pollfd p{last.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 5000), 1);
  char buffer[64];
  const ssize_t n = ::recv(last.fd(), buffer, sizeof buffer, 0);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buffer, static_cast<std::size_t>(n)), "ok\n");
  EXPECT_EQ(bee.process.stop(SIGTERM), 0);
}

}  // namespace
}  // namespace director::beeserver
