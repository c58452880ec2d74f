// SPDX-License-Identifier: MIT
/// @file
/// @brief Body-data recordings (docs/bodydata-format.md): the magic line,
///        a "key: value" header frame, then entries — each one BMS
///        message as it was on the wire, with the instant it was received —
///        framed with length and CRC-32 (core/framing.hpp).
///
/// Pure: the encoder produces the bytes to append, the decoder takes the
/// file's bytes in any fragments. A file cut anywhere (a recorder killed
/// mid-write) yields every complete entry, then a clean end with the torn
/// tail reported.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <vector>

#include "core/bms/wire.hpp"
#include "core/body/skeleton.hpp"
#include "core/bytes.hpp"
#include "core/framing.hpp"
#include "core/status.hpp"

namespace director::bms {

inline constexpr std::string_view kRecordingMagic = "DIRECTOR-BODYDATA 1\n";
inline constexpr std::size_t kEntryPrefix = 8;  ///< i64 LE received instant
/// The largest entry frame: the prefix and one BMS message (a u16 payload
/// length). A longer frame length is damage, so a reader buffers at most this.
inline constexpr std::uint32_t kMaxEntryPayload = kEntryPrefix + kHeaderSize + 0xFFFF;
/// The largest header frame ("key: value" lines).
inline constexpr std::uint32_t kMaxHeaderPayload = 64U * 1024U;

/// The magic line and the header frame: the start of every recording.
[[nodiscard]] bytes::Bytes encodeRecordingStart(const framing::TextHeader& header);
/// Appends one entry frame: `message` is one whole encoded server message.
void appendEntry(bytes::Bytes& out, Instant receivedAt, bytes::ByteSpan message);
[[nodiscard]] inline bytes::Bytes encodeEntry(Instant receivedAt, bytes::ByteSpan message) {
  bytes::Bytes out;
  appendEntry(out, receivedAt, message);
  return out;
}

struct RecordingEntry {
  Instant receivedAt{};
  ServerMessage message;
};

/// Reads a recording from bytes fed in any fragments.
class RecordingDecoder {
 public:
  enum class Step {
    NeedMore,  ///< feed more bytes, or finish()
    Entry,     ///< an entry was returned
    End,       ///< no more entries: clean end, or a torn tail (see problem())
    Error,     ///< not a recording, or damaged before its end (see problem())
  };

  void feed(bytes::ByteSpan data);
  /// No more bytes will come (end of file): a partial frame is a torn tail.
  void finish() { finished_ = true; }
  Step next(RecordingEntry& entry);

  /// The header, once the first next() got past it.
  [[nodiscard]] const std::optional<framing::TextHeader>& header() const { return header_; }
  /// Why reading stopped early: a torn tail (Step::End) or damage (Step::Error).
  [[nodiscard]] const std::optional<std::string>& problem() const { return problem_; }
  [[nodiscard]] bool tornTail() const { return torn_; }
  [[nodiscard]] std::uint64_t entries() const { return entries_; }
  /// File offset just past the last complete frame.
  [[nodiscard]] std::uint64_t offset() const { return offset_; }

 private:
  Step stop(Step step, std::string why);

  bytes::Bytes buffer_;
  std::size_t start_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t entries_ = 0;
  bool magicSeen_ = false;
  bool finished_ = false;
  bool torn_ = false;
  std::optional<Step> stopped_;
  std::optional<framing::TextHeader> header_;
  std::optional<std::string> problem_;
};

/// A recording's body model updates as frames, in order: what a recording
/// is when it is used as motion (docs/bodydata-format.md § As motion).
struct RecordedFrames {
  std::vector<body::BodyFrame> frames;  ///< updatedAt = the model instant recorded
  body::PartMask parts = 0;             ///< every part any DATA carried
  /// Why reading stopped early (a torn tail: every complete record is in
  /// `frames`); unset at a clean end.
  std::optional<std::string> problem;
};

/// The body model frame a DATA record carries: its parts' values, NaN
/// elsewhere; sequence, updatedAt and stale from the record.
[[nodiscard]] body::BodyFrame frameOf(const DataRecord& record);

/// Every distinct model update of a whole recording (repeated POLL answers
/// of one update are kept once; a server ERROR ends it). InvalidArgument
/// if the bytes are not a recording, are damaged before their end, or hold
/// no body data.
[[nodiscard]] RecordedFrames framesFromRecording(bytes::ByteSpan file, Status& status);

}  // namespace director::bms
