// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements framing.hpp: Append-only framed records.
#include "core/framing.hpp"

#include <array>

namespace director::framing {
namespace {

constexpr std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kTable = makeTable();

}  // namespace

std::uint32_t crc32(bytes::ByteSpan data, std::uint32_t crc) {
  crc = ~crc;
  for (std::uint8_t b : data) crc = kTable[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

void appendFrame(bytes::Bytes& out, bytes::ByteSpan payload) {
  bytes::putU32LE(out, static_cast<std::uint32_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  bytes::putU32LE(out, crc32(payload));
}

bytes::Bytes encodeTextHeader(const TextHeader& header) {
  std::string text;
  for (const auto& [key, value] : header) text += key + ": " + value + "\n";
  return {text.begin(), text.end()};
}

TextHeader parseTextHeader(bytes::ByteSpan data) {
  const std::string text(data.begin(), data.end());
  TextHeader header;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (const auto colon = line.find(": "); colon != std::string::npos) {
      header[line.substr(0, colon)] = line.substr(colon + 2);
    }
    start = end + 1;
  }
  return header;
}

FrameReader::Result FrameReader::next(bytes::ByteSpan& payload) {
  const std::size_t left = remaining();
  if (left == 0) return Result::End;
  if (left < 4) {
    problem_ = "torn tail: " + std::to_string(left) + " bytes at offset " + std::to_string(offset_);
    return Result::TornTail;
  }
  const std::uint32_t length = bytes::getU32LE(data_, offset_);
  if (length > maxPayload_) {
    problem_ = "corrupt frame length " + std::to_string(length) + " at offset " + std::to_string(offset_);
    return Result::Corrupt;
  }
  if (left < kFrameOverhead + length) {
    problem_ = "torn tail: the frame at offset " + std::to_string(offset_) + " needs " +
               std::to_string(kFrameOverhead + length) + " bytes (a " + std::to_string(length) +
               "-byte payload, its length and CRC) and the file has only " + std::to_string(left) +
               " left";
    return Result::TornTail;
  }
  const bytes::ByteSpan body = data_.subspan(offset_ + 4, length);
  const std::uint32_t stored = bytes::getU32LE(data_, offset_ + 4 + length);
  if (crc32(body) != stored) {
    // A bad CRC on the very last frame is a torn write; elsewhere it is damage.
    const bool last = left == kFrameOverhead + length;
    problem_ = std::string(last ? "torn tail" : "corrupt frame") + ": CRC mismatch at offset " +
               std::to_string(offset_);
    return last ? Result::TornTail : Result::Corrupt;
  }
  payload = body;
  offset_ += kFrameOverhead + length;
  return Result::Frame;
}

}  // namespace director::framing
