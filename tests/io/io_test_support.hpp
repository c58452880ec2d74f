// SPDX-License-Identifier: MIT
/// @file
/// @brief Helpers shared by the real-time io tests: collect what an end receives.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/link/link.hpp"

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

}  // namespace director::io::test
