// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements text.hpp: Small text helpers for messages and the readable file formats of
///        the body model (GCC 12 has no std::format).
#include "core/body/text.hpp"

#include <algorithm>
#include <charconv>
#include <cstdarg>
#include <cstdio>
#include <vector>

namespace director::body::text {

std::string printf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, args);
  va_end(args);
  return out;
}

std::string number(double value) {
  if (value == 0.0) return "0";  // also −0
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

namespace {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest(std::string_view word, const std::string_view* candidates, std::size_t count) {
  std::string_view best;
  std::size_t bestDistance = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t d = editDistance(word, candidates[i]);
    if (best.empty() || d < bestDistance) {
      best = candidates[i];
      bestDistance = d;
    }
  }
  // A typo is at most a third of the word wrong.
  if (best.empty() || bestDistance == 0 || bestDistance * 3 > std::max<std::size_t>(word.size(), 3))
    return {};
  return std::string(best);
}

}  // namespace director::body::text
