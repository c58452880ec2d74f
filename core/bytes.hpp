// SPDX-License-Identifier: MIT
/// @file
/// @brief Explicit-offset, explicit-byte-order field access and hex text.
///
/// Wire fields are read and written one by one at explicit offsets, never by
/// copying structs, so the wire format does not depend on the host.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace director::bytes {

using Bytes = std::vector<std::uint8_t>;
using ByteSpan = std::span<const std::uint8_t>;

[[nodiscard]] constexpr std::uint16_t getU16LE(ByteSpan b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
[[nodiscard]] constexpr std::uint16_t getU16BE(ByteSpan b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
[[nodiscard]] constexpr std::uint32_t getU32LE(ByteSpan b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) | (static_cast<std::uint32_t>(b[at + 3]) << 24);
}
[[nodiscard]] constexpr std::uint32_t getU32BE(ByteSpan b, std::size_t at) {
  return (static_cast<std::uint32_t>(b[at]) << 24) | (static_cast<std::uint32_t>(b[at + 1]) << 16) |
         (static_cast<std::uint32_t>(b[at + 2]) << 8) | static_cast<std::uint32_t>(b[at + 3]);
}
[[nodiscard]] constexpr std::uint64_t getU64LE(ByteSpan b, std::size_t at) {
  return static_cast<std::uint64_t>(getU32LE(b, at)) |
         (static_cast<std::uint64_t>(getU32LE(b, at + 4)) << 32);
}
[[nodiscard]] constexpr std::uint64_t getU64BE(ByteSpan b, std::size_t at) {
  return (static_cast<std::uint64_t>(getU32BE(b, at)) << 32) |
         static_cast<std::uint64_t>(getU32BE(b, at + 4));
}

inline void putU16LE(Bytes& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
inline void putU16BE(Bytes& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}
inline void putU32LE(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void putU32BE(Bytes& out, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void putU64LE(Bytes& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void putU64BE(Bytes& out, std::uint64_t v) {
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

/// "E3 11 0E" (upper case, single spaces).
[[nodiscard]] std::string toHex(ByteSpan b);
/// Parses "E3 11 0e", "e3110e", "E3,11" (separators: space, comma, colon).
/// nullopt on an odd digit count or a non-hex character.
[[nodiscard]] std::optional<Bytes> fromHex(std::string_view text);
/// Printable ASCII as is, everything else as '.', for dumps.
[[nodiscard]] std::string toPrintable(ByteSpan b);

}  // namespace director::bytes
