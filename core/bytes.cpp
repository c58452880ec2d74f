// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bytes.hpp: Explicit-offset, explicit-byte-order field access and hex text.
#include "core/bytes.hpp"

namespace director::bytes {
namespace {
constexpr char kDigits[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::string toHex(ByteSpan b) {
  std::string text;
  text.reserve(b.size() * 3);
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i) text += ' ';
    text += kDigits[b[i] >> 4];
    text += kDigits[b[i] & 0x0F];
  }
  return text;
}

std::optional<Bytes> fromHex(std::string_view text) {
  Bytes out;
  int high = -1;
  for (char c : text) {
    if (c == ' ' || c == ',' || c == ':' || c == '\t' || c == '\n') continue;
    const int v = hexValue(c);
    if (v < 0) return std::nullopt;
    if (high < 0) {
      high = v;
    } else {
      out.push_back(static_cast<std::uint8_t>((high << 4) | v));
      high = -1;
    }
  }
  if (high >= 0) return std::nullopt;
  return out;
}

std::string toPrintable(ByteSpan b) {
  std::string text;
  text.reserve(b.size());
  for (std::uint8_t c : b) text += (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '.';
  return text;
}

}  // namespace director::bytes
