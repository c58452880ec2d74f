// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements text.hpp: Words and numbers of the project's small line-based text formats
///        (the bee's command lines, transcripts, raw device scripts, fault specifications).
#include "core/text.hpp"

namespace director::text {

std::string_view trim(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<double> parseNumber(std::string_view word) {
  double value = 0.0;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<Duration> parseDuration(std::string_view word) {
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

}  // namespace director::text
