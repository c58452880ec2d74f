// SPDX-License-Identifier: MIT
/// @file
/// @brief Helpers shared by the real-time io tests: collect what an end receives, write to a
///        descriptor as fast as the kernel takes it.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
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

}  // namespace director::io::test
