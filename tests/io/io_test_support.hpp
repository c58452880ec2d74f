// SPDX-License-Identifier: MIT
/// @file
/// @brief Helpers shared by the real-time io tests: collect what an end receives, write to a
///        descriptor as fast as the kernel takes it.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <future>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/link/link.hpp"
#include "io/device_link.hpp"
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

/// What a host flooding a device link managed (floodFor).
struct Flood {
  std::size_t written = 0;   ///< bytes the kernel took from the host
  std::size_t mostHeld = 0;  ///< the most the link held for its line at once (hostBacklog)
};

/// A host writing `data` to the non-blocking `fd` as fast as the kernel
/// takes it (every 5 ms) for `length`, the link's backlog watched meanwhile.
inline Flood floodFor(RealtimeRunner& runner, int fd, std::span<const std::uint8_t> data,
                      const DeviceLink& link, Duration length) {
  Flood flood;
  PeriodicTimer writer(runner);
  writer.startHz(runner.now(), 200, [&](std::int64_t, Instant) {
    for (ssize_t n; flood.written < data.size() &&
                    (n = ::write(fd, data.data() + flood.written, data.size() - flood.written)) > 0;)
      flood.written += static_cast<std::size_t>(n);
    flood.mostHeld = std::max(flood.mostHeld, link.hostBacklog());
  });
  runner.runUntil([] { return false; }, length);
  return flood;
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
