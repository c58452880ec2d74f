// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements text.hpp: Words and numbers of the project's small line-based text formats
///        (the bee's command lines, transcripts, raw device scripts, fault specifications).
#include "core/text.hpp"

#include <cstdint>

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

namespace {
/// The length of the well-formed UTF-8 sequence at `s[i]` encoding a code
/// point from U+00A0 up (not a C1 control, not a surrogate), or 0.
std::size_t printableUtf8(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 2;
    cp = lead & 0x1FU;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 3;
    cp = lead & 0x0FU;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 4;
    cp = lead & 0x07U;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0U) != 0x80U) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3FU);
  }
  const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < least[n] || cp < 0xA0 || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}
}  // namespace

std::string printable(std::string_view text, std::size_t maxBytes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  static constexpr std::string_view kCut = "...";
  std::string out;
  std::size_t lastFit = 0;  ///< output length at the last character that leaves room for "..."
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t used = 1;
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else if (const std::size_t n = printableUtf8(text, i); n > 0) {
      out += text.substr(i, n);
      used = n;
    } else {
      out += {'\\', 'x', kHex[c >> 4], kHex[c & 0x0F]};
    }
    i += used;
    if (maxBytes == 0) continue;
    if (out.size() + kCut.size() <= maxBytes) lastFit = out.size();
    if (out.size() > maxBytes) {
      out.resize(lastFit);
      out += kCut;
      return out;
    }
  }
  return out;
}

void LineSplitter::feed(std::string_view bytes) {
  if (tooLong_) return;
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
    scanned_ = 0;
  }
  buffer_.append(bytes);
}

LineSplitter::Step LineSplitter::next(std::string& line) {
  if (tooLong_) return Step::TooLong;
  const std::size_t end = buffer_.find('\n', start_ + scanned_);
  if (end == std::string::npos) {
    scanned_ = buffer_.size() - start_;
    // Room for maxLine bytes and the "\r" of a "\r\n" still to come.
    if (scanned_ > maxLine_ + 1) {
      tooLong_ = true;
      buffer_.clear();
      start_ = scanned_ = 0;
      return Step::TooLong;
    }
    if (start_ > 0) {  // keep only the partial line
      buffer_.erase(0, start_);
      start_ = 0;
    }
    return Step::NeedMore;
  }
  std::size_t length = end - start_;
  if (length > 0 && buffer_[end - 1] == '\r') --length;
  if (length > maxLine_) {
    tooLong_ = true;
    buffer_.clear();
    start_ = scanned_ = 0;
    return Step::TooLong;
  }
  line.assign(buffer_, start_, length);
  start_ = end + 1;
  scanned_ = 0;
  return Step::Line;
}

void LineSplitter::shrink() {
  buffer_.erase(0, start_);
  start_ = 0;
  buffer_.shrink_to_fit();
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
