// SPDX-License-Identifier: MIT
/// @file
/// @brief Words and numbers of the project's small line-based text formats
///        (the bee's command lines, transcripts, raw device scripts, fault
///        specifications). One definition of "a word" and "a number" for all.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "core/time.hpp"

namespace director::text {

/// Space, tab or carriage return (a CRLF line's CR is blank).
[[nodiscard]] constexpr bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

/// The line without leading and trailing blanks.
[[nodiscard]] std::string_view trim(std::string_view s);

/// The blank-separated words of one line, in order, as views into it.
[[nodiscard]] std::vector<std::string_view> words(std::string_view line);

/// A finite decimal number that fills the whole word ("0.5", "-3", "1e-3").
[[nodiscard]] std::optional<double> parseNumber(std::string_view word);

/// A whole number of type `Int` that fills the whole word (no sign for an
/// unsigned type; out of range is no number).
template <typename Int>
[[nodiscard]] std::optional<Int> parseInteger(std::string_view word) {
  static_assert(std::is_integral_v<Int>);
  Int value = 0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

/// A non-negative duration: "250us", "200ms", "1.5s", or a bare number of
/// seconds ("2").
[[nodiscard]] std::optional<Duration> parseDuration(std::string_view word);

}  // namespace director::text
