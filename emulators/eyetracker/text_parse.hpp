// SPDX-License-Identifier: MIT
/// @file
/// @brief Number and duration words for the emulator's small text formats
///        (raw eye scripts, fault specifications).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/time.hpp"

namespace director::eye::detail {

/// A finite decimal number filling the whole word.
inline std::optional<double> parseNumber(std::string_view word) {
  double value = 0.0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

/// A whole number filling the whole word.
inline std::optional<std::uint32_t> parseCount(std::string_view word) {
  std::uint32_t value = 0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

/// "200ms", "1.5s", "250us", "2" (seconds); not negative.
inline std::optional<Duration> parseDuration(std::string_view word) {
  double scale = 1.0;
  if (word.ends_with("ms")) {
    scale = 1e-3;
    word.remove_suffix(2);
  } else if (word.ends_with("us")) {
    scale = 1e-6;
    word.remove_suffix(2);
  } else if (word.ends_with("s")) {
    word.remove_suffix(1);
  }
  const auto value = parseNumber(word);
  if (!value || *value < 0.0) return std::nullopt;
  return fromSeconds(*value * scale);
}

}  // namespace director::eye::detail
