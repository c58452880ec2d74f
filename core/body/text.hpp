// SPDX-License-Identifier: MIT
/// @file
/// @brief Small text helpers for messages and the readable file formats of
///        the body model (GCC 12 has no std::format).
#pragma once

#include <string>
#include <string_view>

namespace director::body::text {

/// printf into a std::string.
[[nodiscard]] std::string printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// The shortest decimal that reads back to exactly `value` ("0.1", "175",
/// "-3.0000000000000004"): readable and lossless.
[[nodiscard]] std::string number(double value);

/// A fixed-size vector as a YAML flow list of lossless numbers
/// ("[1.5, 0, -2]"); `V` has size() and operator[] (an Eigen vector).
template <class V>
[[nodiscard]] std::string list(const V& v) {
  std::string out = "[";
  for (int i = 0; i < static_cast<int>(v.size()); ++i) out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

/// The candidate closest to `word` by edit distance, if it is close enough
/// to be a likely typo (for "unknown field 'keyframe' (did you mean
/// 'keyframes'?)"); empty otherwise.
[[nodiscard]] std::string closest(std::string_view word, const std::string_view* candidates,
                                  std::size_t count);

}  // namespace director::body::text
