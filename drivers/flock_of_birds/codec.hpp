// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock of Birds codec, both directions: records (device
///        encodes, host decodes) and commands (host encodes, device
///        decodes). Sans-I/O: bytes in, typed values out.
///
/// The tables of protocol.hpp drive every function here: a record is
/// encoded and decoded by walking its layout's word list, a command by its
/// row in the command and parameter tables.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/bytes.hpp"
#include "core/time.hpp"
#include "drivers/flock_of_birds/orientation.hpp"
#include "drivers/flock_of_birds/protocol.hpp"

namespace director::fob {

// --- §4.1 words with the phasing bit ------------------------------------------------

struct PackedWord {
  std::uint8_t ls = 0;
  std::uint8_t ms = 0;
};

/// §4.1 encode: LS = ((w >> 2) & 0x7F) | (first ? 0x80 : 0), MS = (w >> 9) & 0x7F.
[[nodiscard]] constexpr PackedWord packWord(std::uint16_t w, bool first) {
  return {static_cast<std::uint8_t>(((w >> 2) & 0x7F) | (first ? 0x80 : 0)),
          static_cast<std::uint8_t>((w >> 9) & 0x7F)};
}
/// §4.1 decode: w = int16(((MS & 0x7F) << 9) | ((LS & 0x7F) << 2)).
[[nodiscard]] constexpr std::int16_t unpackWord(std::uint8_t ls, std::uint8_t ms) {
  return static_cast<std::int16_t>(
      static_cast<std::uint16_t>(((ms & 0x7F) << 9) | ((ls & 0x7F) << 2)));
}

/// §6.1: CHANGE/EXAMINE words and the data of J/H/q/r/K are plain
/// two's-complement words, LS byte first, not shifted, no phasing bit.
inline void putPlainWord(bytes::Bytes& out, std::int16_t w) {
  bytes::putU16LE(out, static_cast<std::uint16_t>(w));
}
[[nodiscard]] inline std::int16_t getPlainWord(bytes::ByteSpan b, std::size_t at) {
  return static_cast<std::int16_t>(bytes::getU16LE(b, at));
}

// --- §5 scaling ------------------------------------------------------------------

/// Nearest count for `value` (saturating: +full scale is 0x7FFF, §5.3).
[[nodiscard]] std::int16_t toCount(double value, Quantity q, double positionFullScaleIn);
[[nodiscard]] double fromCount(std::int16_t count, Quantity q, double positionFullScaleIn);

/// A record's values in the bird's conventions (§5): what one record says.
struct RecordValues {
  std::array<double, 3> positionIn{};  ///< X, Y, Z, inches, transmitter frame
  Angles angles;                       ///< azimuth, elevation, roll
  Matrix3 matrix = identityMatrix();   ///< M as sent (row i = sensor axis i, §5.3)
  Quaternion quaternion;               ///< q0..q3 as sent (§5.4)
};

/// The slot of `values` a word field fills.
[[nodiscard]] double& slotOf(RecordValues& values, const WordField& field);
[[nodiscard]] double slotOf(const RecordValues& values, const WordField& field);

/// The words of one record, in transmission order.
struct RecordWords {
  std::array<std::int16_t, kMaxRecordWords> w{};
  std::uint8_t count = 0;
  friend bool operator==(const RecordWords&, const RecordWords&) = default;
};

[[nodiscard]] RecordWords quantise(const RecordLayout& layout, const RecordValues& values,
                                   double positionFullScaleIn);
/// Fills the fields `layout` carries; the others keep their defaults.
[[nodiscard]] RecordValues scale(const RecordLayout& layout, const RecordWords& words,
                                 double positionFullScaleIn);

/// The trailing bytes of §4.3 (only those the shape carries are sent).
struct RecordTrailer {
  std::uint8_t button = 0;   ///< 0x00 / 0x10 / 0x30 / 0x70
  std::uint8_t metal = 0;    ///< 0..127
  std::uint8_t address = 0;  ///< group-mode FBB address
};

/// Appends one record: the words with the phasing bit on byte 0 (§4.1),
/// then button, metal, address (§4.3; metal before address is UNCERTAIN:
/// the address is "the last byte" of each bird's record, p.128).
void encodeRecord(const RecordShape& shape, const RecordWords& words, const RecordTrailer& trailer,
                  bytes::Bytes& out);

// --- host side: the record decoder ----------------------------------------------

/// One record the host expects: its shape and the FBB address it comes
/// from (in group mode the address byte must match, §9 pitfall 17).
struct ExpectedRecord {
  RecordShape shape;
  std::uint8_t address = 0;
  friend bool operator==(const ExpectedRecord&, const ExpectedRecord&) = default;
};

struct DecodedRecord {
  std::size_t expectedIndex = 0;  ///< which ExpectedRecord it matched
  std::uint8_t address = 0;       ///< from the address byte in group mode, else the expected one
  RecordShape shape;
  RecordWords words;
  std::optional<std::uint8_t> button;
  std::optional<std::uint8_t> metal;
  Instant firstByte{};  ///< arrival of the phasing byte
  Instant lastByte{};
};

/// Why bytes were thrown away.
enum class DiscardReason : std::uint8_t {
  NoPhase,     ///< bytes outside any record (before a phasing bit)
  Truncated,   ///< a record cut short by the next phasing bit (§9 pitfall 1)
  BadTrailer,  ///< the trailing bytes matched no expected record (wrong address, bad button value)
};
[[nodiscard]] std::string_view discardReasonName(DiscardReason reason);

struct DecodeEvent {
  enum class Kind : std::uint8_t { Record, Reply, Discard };
  Kind kind = Kind::Record;
  DecodedRecord record;        ///< Kind::Record
  bytes::Bytes reply;          ///< Kind::Reply: the raw bytes (no phasing logic, §4.1)
  std::uint32_t replyTag = 0;  ///< Kind::Reply: the tag given to expectReply
  std::size_t discarded = 0;   ///< Kind::Discard: how many bytes
  /// Kind::Discard: the stream offset of the first byte thrown away (bytes
  /// fed to this decoder before it, from 0).
  std::uint64_t offset = 0;
  DiscardReason reason = DiscardReason::NoPhase;
  Instant at{};  ///< last byte of the record / reply / discarded run
};

struct DecoderCounters {
  std::uint64_t bytesIn = 0;
  std::uint64_t records = 0;
  std::uint64_t replies = 0;
  std::uint64_t bytesDiscarded = 0;
  std::uint64_t resyncs = 0;           ///< records found again after discarded bytes
  std::uint64_t truncatedRecords = 0;  ///< partial records cut by a phasing bit
  std::uint64_t badTrailers = 0;       ///< complete-length records whose trailer did not fit
  std::uint64_t outOfOrder = 0;        ///< group records that came from an unexpected bird
};

/// Turns the bytes a bird sends into records and replies.
///
/// - Accepts any fragment: state persists between feed() calls.
/// - Records start at a byte with bit 7 set (§4.1) and end at their
///   shape's length; anything else is discarded and counted, and the
///   decoder resynchronises on the next phasing bit (§9 pitfall 1).
/// - In group mode each record must end with an expected bird's address
///   (§4.4); records are expected in the set's order, but after a loss the
///   decoder accepts whichever expected bird's record fits.
/// - After expectReply(n) the next n bytes are an EXAMINE (or BUTTON READ,
///   METAL ERROR, SYNC) reply: raw, never phase-checked (§4.1, §9 pitfall 5).
class RecordDecoder {
 public:
  /// The record set one request (or one stream cycle) produces, in order.
  void setExpected(std::vector<ExpectedRecord> expected);
  [[nodiscard]] const std::vector<ExpectedRecord>& expected() const { return expected_; }

  /// The next `length` bytes are a raw reply, reported with `tag`. A
  /// partial record in progress is discarded.
  void expectReply(std::size_t length, std::uint32_t tag = 0);
  /// Gives up on an expected reply (a timeout); bytes received for it are
  /// discarded and counted.
  void cancelReply();
  [[nodiscard]] bool awaitingReply() const { return replyLength_ > 0; }

  /// Forgets a partial record or reply without counting it (after a flush).
  void reset();

  /// Decodes `bytes`, all arrived by `at`. The returned events are valid
  /// until the next call.
  std::span<const DecodeEvent> feed(bytes::ByteSpan bytes, Instant at);

  [[nodiscard]] const DecoderCounters& counters() const { return counters_; }
  void resetCounters() { counters_ = {}; }

 private:
  void pushByte(std::uint8_t b, Instant at);
  void tryComplete(Instant at);
  bool fits(const ExpectedRecord& e) const;
  void emitRecord(std::size_t index, Instant at);
  void discard(std::size_t n, DiscardReason reason, Instant at, std::uint64_t offset);
  DecodeEvent& nextEvent(DecodeEvent::Kind kind);

  std::vector<ExpectedRecord> expected_;
  std::size_t maxLength_ = 0;
  std::size_t nextIndex_ = 0;
  bool synced_ = false;
  bool lostSinceRecord_ = false;

  std::array<std::uint8_t, kMaxRecordBytes> buf_{};
  std::size_t len_ = 0;
  bool inRecord_ = false;
  std::uint64_t position_ = 0;     ///< stream offset of the byte being pushed
  std::uint64_t recordStart_ = 0;  ///< stream offset of buf_[0]
  Instant firstByte_{};

  std::size_t replyLength_ = 0;
  std::uint32_t replyTag_ = 0;
  bytes::Bytes replyBuf_;

  std::vector<DecodeEvent> events_;
  std::size_t eventCount_ = 0;
  DecoderCounters counters_;
};

// --- commands (host encodes, device decodes) --------------------------------------

/// One command as it travels: an optional RS232 TO FBB prefix (§2.2), the
/// command byte and its data bytes.
struct Command {
  std::optional<std::uint8_t> address;  ///< prefix target; nullopt: the unit on the cable
  std::uint8_t code = 0;
  std::uint8_t length = 0;  ///< data bytes used
  std::array<std::uint8_t, 16> data{};

  friend bool operator==(const Command&, const Command&) = default;
  [[nodiscard]] std::span<const std::uint8_t> payload() const { return {data.data(), length}; }
  /// The same command prefixed for `fbbAddress` (§2.2).
  [[nodiscard]] Command to(std::uint8_t fbbAddress) const {
    Command c = *this;
    c.address = fbbAddress;
    return c;
  }
  /// "F2 POSITION/ANGLES", "EXAMINE VALUE 36", ...
  [[nodiscard]] std::string describe() const;
};

/// Builders for every command of §3, host side.
namespace cmd {
[[nodiscard]] Command make(std::uint8_t code, std::span<const std::uint8_t> data = {});
[[nodiscard]] Command point();
[[nodiscard]] Command stream();
[[nodiscard]] Command streamStop();
[[nodiscard]] Command run();
[[nodiscard]] Command sleep();
[[nodiscard]] Command format(Format f);
/// Q/R/S/T for divisors 1/2/8/32 (§3), CHANGE 29 for any other 1..127.
[[nodiscard]] Command reportRate(int divisor);
[[nodiscard]] Command examine(std::uint8_t parameter);
[[nodiscard]] Command change(std::uint8_t parameter, std::span<const std::uint8_t> data);
[[nodiscard]] Command changeByte(std::uint8_t parameter, std::uint8_t value);
[[nodiscard]] Command changeWord(std::uint8_t parameter, std::int16_t value);
/// CHANGE 7: round(hz * 256) (§6.3).
[[nodiscard]] Command setMeasurementRate(double hz);
/// CHANGE 50 with the number of units (§6.3).
[[nodiscard]] Command autoConfig(std::uint8_t units);
[[nodiscard]] Command groupMode(bool on);
[[nodiscard]] Command hemisphere(Hemisphere h);
[[nodiscard]] Command buttonMode(bool on);
[[nodiscard]] Command buttonRead();
/// J: sin/cos of each angle as words at 0x7FFF = +0.99996 (§3).
[[nodiscard]] Command angleAlign1(const Angles& a);
[[nodiscard]] Command angleAlign2(const Angles& a);
[[nodiscard]] Command referenceFrame1(const Angles& a);
[[nodiscard]] Command referenceFrame2(const Angles& a);
[[nodiscard]] Command boresight();
[[nodiscard]] Command boresightRemove();
/// K: offsets in inches at the given position full scale (§3).
[[nodiscard]] Command offset(const std::array<double, 3>& offsetIn, double positionFullScaleIn);
[[nodiscard]] Command metal(std::uint8_t flag, std::uint8_t data);
[[nodiscard]] Command metalError();
/// `0` with (addr << 4) | transmitter (§3, §9 pitfall 9).
[[nodiscard]] Command nextTransmitter(std::uint8_t fbbAddress, std::uint8_t transmitter);
[[nodiscard]] Command fbbReset();
[[nodiscard]] Command sync(std::uint8_t type);
[[nodiscard]] Command xon();
[[nodiscard]] Command xoff();
}  // namespace cmd

/// §2.2: the RS232 TO FBB prefix for `fbbAddress`.
void encodePrefix(AddressingMode mode, std::uint8_t fbbAddress, bytes::Bytes& out);
/// Appends prefix (if any), command byte and data.
void encodeCommand(const Command& command, AddressingMode mode, bytes::Bytes& out);
[[nodiscard]] bytes::Bytes encodeCommand(const Command& command,
                                         AddressingMode mode = AddressingMode::Normal);

/// The reply length a command draws from a unit (§3, §6.2): 0 for none;
/// `recordBytes` for a data request; nullopt when unknown (an unknown
/// parameter).
[[nodiscard]] std::optional<std::size_t> replyLength(const Command& command, AddressingMode mode,
                                                     std::size_t recordBytes);

/// The device-side command parser: bytes from the host into commands.
///
/// Reads a command byte, then exactly the data bytes §3 and §6.2 specify;
/// accepts the RS232 TO FBB prefixes of the addressing mode (§2.2); XON
/// and XOFF count only at command position (§1.4). A command missing its
/// data simply waits for it (§2.1, §11.3).
class CommandParser {
 public:
  enum class Issue : std::uint8_t {
    None,
    UndefinedCommand,   ///< not a command byte of §3 (error 6)
    UnknownParameter,   ///< CHANGE/EXAMINE of a parameter §6.2 does not list (error 6)
    ReadOnlyParameter,  ///< CHANGE of a read-only parameter (error 6; CBIRD's data skipped)
  };
  struct Item {
    Command command;  ///< complete command (for issues: what was read)
    Issue issue = Issue::None;
  };

  explicit CommandParser(AddressingMode mode = AddressingMode::Normal) : mode_(mode) {}
  void setAddressingMode(AddressingMode mode) { mode_ = mode; }
  [[nodiscard]] AddressingMode addressingMode() const { return mode_; }

  /// Parses `bytes`; the items are valid until the next call.
  std::span<const Item> feed(bytes::ByteSpan bytes);
  /// Forgets a partial command (a device reset).
  void reset();
  [[nodiscard]] bool midCommand() const { return state_ != State::Idle; }

 private:
  enum class State : std::uint8_t { Idle, SuperPrefix, Data };
  void push(std::uint8_t b);
  void finish(Issue issue);

  AddressingMode mode_;
  State state_ = State::Idle;
  Command current_;
  std::size_t need_ = 0;  ///< data bytes still to read
  bool examineOrChange_ = false;
  bool refused_ = false;  ///< CHANGE of a read-only parameter: refuse when complete
  std::vector<Item> items_;
};

}  // namespace director::fob
