// SPDX-License-Identifier: MIT
/// @file
/// @brief ASL Eye-Trac "Serial Out" streaming records (spec eyetracker.md
///        §3): the 12-byte record's field table, the 7-bit packing with
///        collector bytes, and an incremental decoder that resynchronises.
///
/// §3.2: wire byte 0 is 0x80, the only byte with bit 7 set. The logical
/// record (header + 9 data bytes, 16-bit items big-endian) is sent as
/// groups of up to seven bytes, each followed by a collector byte whose
/// bit j holds the top bit of the group's j-th byte. The 10 logical bytes
/// become 12 wire bytes (§3.3).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/bytes.hpp"
#include "core/time.hpp"
#include "drivers/eyetracker/resync.hpp"

namespace director::eye {

inline constexpr std::uint8_t kAslSyncByte = 0x80;
/// §3.3: L0 (header) .. L9.
inline constexpr std::size_t kAslLogicalLength = 10;
/// §3.3: 10 logical bytes + 2 collectors.
inline constexpr std::size_t kAslRecordLength = 12;
/// §3.2: a collector follows each group of up to seven logical bytes.
inline constexpr std::size_t kAslGroupSize = 7;

/// §3.3: the items of the 12-byte record, as decoded by `asl.c`.
struct AslRecord {
  std::uint16_t frame = 0;  ///< frame number, wraps at 65535 (§3.3)
  std::int16_t pupil = 0;   ///< pupil diameter, ASL units [UNCERTAIN §3.3]
  /// Logical byte 5, "blank" in asl.c; meaning unknown, possibly status or
  /// a mark value [UNCERTAIN §3.3, §8 q3]. Passed through, never judged.
  std::uint8_t item5 = 0;
  std::int16_t horz = 0;  ///< horizontal gaze, eyetrac units [UNCERTAIN §3.3]
  std::int16_t vert = 0;  ///< vertical gaze, eyetrac units, y up [UNCERTAIN §3.3]
  friend bool operator==(const AslRecord&, const AslRecord&) = default;
};

/// One row of the record table: where an item sits in the logical record.
struct AslFieldInfo {
  std::string_view name;
  std::size_t logicalOffset;  ///< index of its first (high) byte, L1..L9
  std::size_t size;           ///< 1 or 2 bytes, big-endian (§3.2)
  bool isSigned;              ///< §3.3: pupil, horz, vert signed; frame unsigned
  std::int32_t (*get)(const AslRecord&);
  void (*set)(AslRecord&, std::int32_t);
};

/// §3.3, in logical order. Encode, decode and the tests walk this table.
inline constexpr std::array<AslFieldInfo, 5> kAslFields{{
    {"frame", 1, 2, false, [](const AslRecord& r) -> std::int32_t { return r.frame; },
     [](AslRecord& r, std::int32_t v) { r.frame = static_cast<std::uint16_t>(v); }},
    {"pupil", 3, 2, true, [](const AslRecord& r) -> std::int32_t { return r.pupil; },
     [](AslRecord& r, std::int32_t v) { r.pupil = static_cast<std::int16_t>(v); }},
    {"item5", 5, 1, false, [](const AslRecord& r) -> std::int32_t { return r.item5; },
     [](AslRecord& r, std::int32_t v) { r.item5 = static_cast<std::uint8_t>(v); }},
    {"horz", 6, 2, true, [](const AslRecord& r) -> std::int32_t { return r.horz; },
     [](AslRecord& r, std::int32_t v) { r.horz = static_cast<std::int16_t>(v); }},
    {"vert", 8, 2, true, [](const AslRecord& r) -> std::int32_t { return r.vert; },
     [](AslRecord& r, std::int32_t v) { r.vert = static_cast<std::int16_t>(v); }},
}};

/// §3.2: wire length of a logical record of `logicalLength` bytes.
[[nodiscard]] constexpr std::size_t aslWireLength(std::size_t logicalLength) {
  return logicalLength + (logicalLength + kAslGroupSize - 1) / kAslGroupSize;
}
static_assert(aslWireLength(kAslLogicalLength) == kAslRecordLength);

/// §3.2 packing: `logical[0]` is the header (sent as is, its collector bit
/// 0 left clear); every other byte goes out as its low seven bits and its
/// top bit moves to the group's collector.
void aslPack(bytes::ByteSpan logical, bytes::Bytes& out);
/// The reverse. False if the wire bytes are not a well-formed record: the
/// header is not 0x80, a data or collector byte has bit 7 set, or a
/// collector has a bit set that no byte of its group owns (§3.3 sanity
/// rules `(b7 & 0x81) == 0`, `b11 < 0x08`).
[[nodiscard]] bool aslUnpack(bytes::ByteSpan wire, std::span<std::uint8_t> logical);

[[nodiscard]] bytes::Bytes encodeAslRecord(const AslRecord& record);
void encodeAslRecord(const AslRecord& record, bytes::Bytes& out);
/// nullopt unless `wire` is exactly one well-formed 12-byte record.
[[nodiscard]] std::optional<AslRecord> decodeAslRecord(bytes::ByteSpan wire);

struct AslFrame {
  AslRecord record;
  Instant firstByte{};  ///< arrival of the 0x80 header
  Instant lastByte{};
};

struct AslDecoderOptions {
  /// §3.5 step 3 for every record, as asl.c does: deliver a record only
  /// when the next 0x80 follows it, one record period late (and the last
  /// record before the stream stops is never delivered: §6 pitfall 12).
  /// Off by default: once locked, a record is delivered when complete; the
  /// following header is still checked.
  bool confirmEveryRecord = false;
};

/// Incremental decoder (§3.5): hunt for 0x80; any later byte with bit 7
/// set ends the candidate there (it is the next header, or garbage); check
/// the collectors; while hunting, require the next 0x80 exactly 12 bytes
/// later before accepting the first record. Values are never judged:
/// unlike asl.c (§6 pitfall 11) a pupil >= 256, a non-zero byte 5 or a
/// negative gaze value is a valid record. feed(), reset(), locked(),
/// pending() and counters() come from detail::ResyncDecoder (resync.hpp).
class AslDecoder : public detail::ResyncDecoder<AslDecoder, AslFrame, kAslRecordLength + 1> {
 public:
  explicit AslDecoder(AslDecoderOptions options = {}) : options_(options) {}

 private:
  friend class detail::ResyncDecoder<AslDecoder, AslFrame, kAslRecordLength + 1>;
  void process(std::vector<AslFrame>& out, std::size_t& appended);
  void onReset() {}
  void emit(std::vector<AslFrame>& out);

  AslDecoderOptions options_;
  AslRecord candidate_;  ///< the window's first 12 bytes, decoded
};

}  // namespace director::eye
