// SPDX-License-Identifier: MIT
/// @file
/// @brief Words and numbers of the project's small line-based text formats
///        (the bee's command lines, transcripts, raw device scripts, fault
///        specifications). One definition of "a word" and "a number" for all.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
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

/// Text from outside (a file, a client) made safe to print on a terminal or
/// send back on one line: printable ASCII and well-formed UTF-8 of code
/// points from U+00A0 up are kept; every other byte (control characters,
/// escape sequences, DEL, C1 controls, broken UTF-8) becomes `\xNN`, and a
/// backslash becomes `\\`. At most `maxBytes` of output (cut at a
/// character, marked "..."); 0: no limit.
[[nodiscard]] std::string printable(std::string_view text, std::size_t maxBytes = 0);

/// Splits a byte stream (e.g. a TCP connection) into lines of at most
/// `maxLine` bytes, not counting the "\n" or "\r\n" that ends them. What
/// it holds is bounded: the unread lines of the last fragment fed, and a
/// partial line of at most `maxLine` + 1 bytes; a longer one is TooLong
/// (sticky: the rest of that line cannot be told from the next).
class LineSplitter {
 public:
  enum class Step { Line, NeedMore, TooLong };

  explicit LineSplitter(std::size_t maxLine) : maxLine_(maxLine) {}
  /// Appends a fragment of any size (call next() until NeedMore between feeds).
  void feed(std::string_view bytes);
  /// The next whole line, without its "\n" and a "\r" before it.
  Step next(std::string& line);
  /// Bytes fed and not yet returned as lines.
  [[nodiscard]] std::size_t buffered() const { return buffer_.size() - start_; }
  [[nodiscard]] std::size_t maxLine() const { return maxLine_; }
  /// Releases the buffer's memory (an idle connection holds none).
  void shrink();

 private:
  std::size_t maxLine_;
  std::string buffer_;
  std::size_t start_ = 0;
  std::size_t scanned_ = 0;  ///< bytes after start_ known to hold no "\n"
  bool tooLong_ = false;
};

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
