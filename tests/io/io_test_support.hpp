// SPDX-License-Identifier: MIT
/// @file
/// @brief Helpers shared by the real-time io tests: collect what an end receives.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/link/link.hpp"
#include "io/runner.hpp"

namespace director::io::test {

struct Collected {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> countAfterRead;  ///< cumulative byte count after each delivery
  std::vector<Instant> at;                  ///< instant of each delivery
  std::vector<link::Hangup> hangups;
};

inline void collect(link::ByteEnd& end, Collected& c) {
  end.onReceive([&c](std::span<const std::uint8_t> b, Instant at) {
    c.bytes.insert(c.bytes.end(), b.begin(), b.end());
    c.countAfterRead.push_back(c.bytes.size());
    c.at.push_back(at);
  });
  end.onHangup([&c](const link::Hangup& h) { c.hangups.push_back(h); });
}

inline std::vector<std::uint8_t> everyByteValue(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i * 7 + i / 256) & 0xFF);
  return v;
}

/// Runs `done` every 5 ms on `runner` (a timer, no sleeping) until it is
/// true or `timeout` passes: for conditions no handler of this runner
/// changes (state on another thread or in another process).
inline bool eventually(RealtimeRunner& runner, const std::function<bool()>& done,
                       Duration timeout) {
  PeriodicTimer check(runner);
  bool met = done();
  if (!met) {
    check.startHz(runner.now(), 200.0, [&](std::int64_t, Instant) {
      met = done();
      if (met) check.stop();
    });
  }
  return runner.runUntil([&] { return met; }, timeout);
}

/// A RealtimeRunner on a thread of its own, for a peer that must go on
/// running while a call on the test's thread blocks (the RFC 2217 client
/// waits for its server's answers inside the call). Everything on it is
/// made, used and destroyed through call().
class RunnerThread {
 public:
  RunnerThread() : thread_([this] { runner_.run(); }) {}
  ~RunnerThread() {
    runner_.stop();
    thread_.join();
  }
  RunnerThread(const RunnerThread&) = delete;
  RunnerThread& operator=(const RunnerThread&) = delete;

  /// Runs `fn` on the thread and returns its result.
  template <typename F>
  auto call(F&& fn) -> decltype(fn()) {
    std::packaged_task<decltype(fn())()> task(std::forward<F>(fn));
    auto result = task.get_future();
    runner_.postFromAnyThread([&task] { task(); });
    return result.get();
  }
  [[nodiscard]] RealtimeRunner& runner() { return runner_; }

 private:
  RealtimeRunner runner_;
  std::thread thread_;
};

/// Writes `down` at `device` (made and used on `peer`'s thread) and `up` at
/// `host`, and waits until each has received as much: what reached the
/// host is in `atHost`, what reached the device is returned.
inline std::vector<std::uint8_t> exchangeWithPeer(RealtimeRunner& runner, RunnerThread& peer,
                                                  link::HostEnd& host, link::DeviceEnd& device,
                                                  const std::vector<std::uint8_t>& down,
                                                  const std::vector<std::uint8_t>& up,
                                                  Collected& atHost) {
  Collected atDevice;  // filled on the peer's thread
  collect(host, atHost);
  peer.call([&] {
    collect(device, atDevice);
    device.write(down);
  });
  host.write(up);
  const bool done = eventually(
      runner,
      [&] {
        return atHost.bytes.size() >= down.size() &&
               peer.call([&] { return atDevice.bytes.size(); }) >= up.size();
      },
      std::chrono::seconds(5));
  return peer.call([&] {
    device.onReceive({});
    device.onHangup({});
    return done ? atDevice.bytes : std::vector<std::uint8_t>{};
  });
}

}  // namespace director::io::test
