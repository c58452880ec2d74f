// SPDX-License-Identifier: MIT
/// @file
/// @brief Append-only framed records: length + payload + CRC-32.
///
/// Captures and body-data recordings are sequences of frames, so a writer
/// killed mid-write loses at most the frame it was writing, and a reader
/// stops cleanly at a torn tail and says so.
///
/// Frame layout: u32 LE payload length, payload, u32 LE CRC-32 (IEEE 802.3,
/// the zlib polynomial) of the payload.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/bytes.hpp"

namespace director::framing {

inline constexpr std::size_t kFrameOverhead = 8;
/// Larger lengths are treated as corruption, not as a huge frame.
inline constexpr std::uint32_t kMaxPayload = 16U * 1024U * 1024U;

[[nodiscard]] std::uint32_t crc32(bytes::ByteSpan data, std::uint32_t crc = 0);

void appendFrame(bytes::Bytes& out, bytes::ByteSpan payload);

/// A self-describing file header: UTF-8 "key: value\n" lines, in key order.
/// Captures and body-data recordings put one in their first frame.
using TextHeader = std::map<std::string, std::string>;
[[nodiscard]] bytes::Bytes encodeTextHeader(const TextHeader& header);
/// Parses "key: value" lines; lines without ": " are ignored (a later
/// writer may add free text).
[[nodiscard]] TextHeader parseTextHeader(bytes::ByteSpan text);

/// Reads frames one at a time out of a byte buffer that may end in a torn
/// (partially written) frame.
class FrameReader {
 public:
  /// A length above `maxPayload` is corruption (a file format whose frames
  /// are smaller says so, bounding what a reader buffers).
  explicit FrameReader(bytes::ByteSpan data, std::uint32_t maxPayload = kMaxPayload)
      : data_(data), maxPayload_(maxPayload) {}

  enum class Result { Frame, End, TornTail, Corrupt };

  /// The next frame's payload, or why there is none. TornTail: the buffer
  /// ends inside a frame (a writer was killed). Corrupt: a length or CRC is
  /// wrong in the middle of the data.
  Result next(bytes::ByteSpan& payload);

  [[nodiscard]] std::size_t offset() const { return offset_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - offset_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  bytes::ByteSpan data_;
  std::uint32_t maxPayload_;
  std::size_t offset_ = 0;
  std::string problem_;
};

}  // namespace director::framing
