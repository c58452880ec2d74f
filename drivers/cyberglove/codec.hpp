// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove codec, both directions: host commands (binary and
///        ASCII forms), device replies and records, the host-side reply and
///        record decoder, and the device-side command decoder.
///
/// The driver encodes commands and decodes replies and records; the device
/// model (emulators/cyberglove/) decodes commands and encodes replies and
/// records with the same functions and the same record layout table.
/// Everything is pure: bytes and instants in, bytes and events out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/bytes.hpp"
#include "core/time.hpp"
#include "drivers/cyberglove/protocol.hpp"

namespace director::glove {

using bytes::Bytes;
using bytes::ByteSpan;

// --- §4.1 record layout -------------------------------------------------------------

/// §4.1 header byte.
enum class RecordKind : std::uint8_t { Poll = 'G', Stream = 'S' };

/// What the device's state (N, D, U) makes a record look like (§4.1, §9.5).
struct RecordFormat {
  std::uint8_t sensors = 18;  ///< N = min(`N` setting, popcount(M & K))
  bool timestamp = false;     ///< `D 1`
  bool status = false;        ///< `U 1`
  friend bool operator==(const RecordFormat&, const RecordFormat&) = default;
};

enum class RecordField : std::uint8_t { Header, Sensors, Timestamp, Status, ErrorTail, Terminator };

/// One field of a record at an explicit offset; length 0 when absent.
struct FieldSpan {
  RecordField field;
  std::size_t offset;
  std::size_t length;
};

/// §4.1 as a table: header, N sensor bytes, 5-byte timestamp (D), status
/// byte (U), 2k error bytes, NUL. Encoder, decoder and tests all use it.
[[nodiscard]] std::array<FieldSpan, 6> recordLayout(const RecordFormat& format, int errorPairs = 0);
/// Bytes before the error tail: 1 + N + 5·D + U (§10 step 6).
[[nodiscard]] std::size_t fixedLength(const RecordFormat& format);
[[nodiscard]] std::size_t recordLength(const RecordFormat& format, ErrorSet errors = {});

/// One decoded (or to-be-encoded) record.
struct Record {
  RecordKind kind = RecordKind::Stream;
  std::uint8_t count = 0;                        ///< sensor values carried
  std::array<std::uint8_t, kMaskBits> values{};  ///< in record order (§5.1 / §5.2)
  std::optional<std::uint32_t> timestamp;        ///< §4.3 counter, when D = 1
  std::optional<std::uint8_t> statusByte;        ///< §4.4, when U = 1
  ErrorSet errors;                               ///< §4.5 tail

  [[nodiscard]] std::span<const std::uint8_t> sensorValues() const {
    return {values.data(), count};
  }
  [[nodiscard]] RecordFormat format() const {
    return {count, timestamp.has_value(), statusByte.has_value()};
  }
  friend bool operator==(const Record&, const Record&) = default;
};

/// Appends the record's bytes. Sensor values are written as given (the
/// device model clamps them first, §4.2); errors in ErrorSet::ordered().
void encodeRecord(const Record& record, Bytes& out);
[[nodiscard]] Bytes encodeRecord(const Record& record);

/// §4.2 / §11: the device sends sensor bytes in 1..254 so every parser
/// (including SHADOW's "[1;254]") accepts them.
[[nodiscard]] constexpr std::uint8_t clampSensorValue(int raw) {
  return static_cast<std::uint8_t>(raw < 1 ? 1 : raw > 254 ? 254 : raw);
}

// --- host → device -------------------------------------------------------------------

[[nodiscard]] Bytes encodePoll();                      ///< `G` (§3.1)
[[nodiscard]] Bytes encodeStream();                    ///< `S` (§3.1)
[[nodiscard]] Bytes encodeControl(std::uint8_t ctl);   ///< 0x03, 0x09, 0x12 (§2.1)
[[nodiscard]] Bytes encodeQuery(std::uint8_t letter);  ///< `? X` (§2)
/// `X args...`; the argument bytes are taken as given (they may contain 0x00,
/// §9.1). Prefer the typed helpers below.
[[nodiscard]] Bytes encodeSet(std::uint8_t letter, ByteSpan args);
[[nodiscard]] Bytes encodeSetBool(std::uint8_t letter, bool on);
[[nodiscard]] Bytes encodeSetMask(std::uint32_t mask);     ///< `M b0 b1 b2` (§5)
[[nodiscard]] Bytes encodeSetCount(std::uint8_t n);        ///< `N n`
[[nodiscard]] Bytes encodeSetPeriod(SamplePeriod period);  ///< `T w1 w2` big-endian (§6.1)
[[nodiscard]] Bytes encodeSetFlags(std::uint32_t flags);   ///< `P b0 b1 b2` (§3.3)
/// §2 ASCII form: lower-case letter, decimal arguments separated by spaces,
/// CR: `t 1152 1\r`. `letter` is the binary letter; its ASCII form is used.
[[nodiscard]] Bytes encodeAsciiSet(std::uint8_t letter, std::span<const long> args);
/// §2 ASCII query form `l ?\r`.
[[nodiscard]] Bytes encodeAsciiQuery(std::uint8_t letter);

// --- device → host --------------------------------------------------------------------

[[nodiscard]] Bytes encodeSetAck(std::uint8_t letter);  ///< `X 00` (§2)
/// A set command refused: `X e c 00` (the error inside the reply before the
/// NUL, §2). The host decoder also accepts `e c 00`.
[[nodiscard]] Bytes encodeSetError(std::uint8_t letter, ErrorCode code);
/// An unknown command or query: `e ? 00` (§11; the exact form is UNCERTAIN,
/// §2: FREEVR expects the reply to start with `e`).
[[nodiscard]] Bytes encodeUnknownCommand();
[[nodiscard]] Bytes encodeError(ErrorCode code);  ///< `e c 00`
/// `? X payload 00` (§2); `payload` may contain 0x00 (§3.5).
[[nodiscard]] Bytes encodeQueryReply(std::uint8_t letter, ByteSpan payload);
/// §2.1: `03 00` for stop; `12 0D 0A 00` for reset; `09 0D 0A 00` for
/// re-initialise (UNCERTAIN, by analogy with ^R).
[[nodiscard]] Bytes encodeControlReply(std::uint8_t ctl);
/// §2.1 caret form `^ L 0D 0A 00` (ASR's expectation).
[[nodiscard]] Bytes encodeCaretReply(std::uint8_t letter);
/// §2.1: the letters of the caret form (`^R`, `^I`, `^C`, either case).
[[nodiscard]] constexpr bool isCaretLetter(std::uint8_t b) {
  return b == 'R' || b == 'r' || b == 'I' || b == 'i' || b == 'C' || b == 'c';
}

// --- §4.6 ASCII records and §2 ASCII dialect -----------------------------------------

/// §4.6 (LIKELY in outline, line end UNCERTAIN): the header letter (`g`/`s`),
/// then each sensor value in decimal preceded by a space; then the
/// timestamp count (D) and the status byte (U) in decimal the same way
/// (our choice, nothing documents them); each error as ` e<c>`; then CR LF
/// NUL (FREEVR reads `%d` up to the CR, so CR LF works for it).
[[nodiscard]] Bytes encodeAsciiRecord(const Record& record);
/// Parses what encodeAsciiRecord writes (and the SO sample: `g 1 76 ...`),
/// given the record's format; nullopt if the text does not fit it.
[[nodiscard]] std::optional<Record> parseAsciiRecord(std::string_view text,
                                                     const RecordFormat& format);

/// One ASCII command line (the characters before the CR), e.g. `t 1152 1`,
/// `u 1`, `l ?`, `m 63 187 123`, `c o 3 120`.
struct AsciiCommand {
  std::uint8_t letter = 0;  ///< the lower-case letter as typed
  bool query = false;       ///< `x ?`
  std::uint8_t sub = 0;     ///< `c o|g|a` sub-command letter (upper-cased), 0 otherwise
  std::vector<long> args;   ///< decimal arguments
};

/// Splits a line into letter, `?`, sub-command and decimal arguments.
/// ErrorCode::BadNumber for anything that is not a decimal number in
/// 0..65535 or more than 48 numbers; nullopt code means ok.
struct AsciiParse {
  std::optional<AsciiCommand> command;
  std::optional<ErrorCode> error;
};
[[nodiscard]] AsciiParse parseAsciiLine(std::string_view line);

/// Decimal values separated by spaces, then CR LF NUL: the ASCII reply to a
/// query (§2 "replies come back as text"; approximate, §11).
[[nodiscard]] Bytes encodeAsciiValues(std::span<const long> values);

// --- host-side decoder ---------------------------------------------------------------

/// What the host waits for after sending a command; records are decoded
/// whenever a record format is set, whatever is expected.
struct Expectation {
  enum class Kind : std::uint8_t { None, SetAck, Query, QueryText, Control, Ascii };
  Kind kind = Kind::None;
  std::uint8_t letter = 0;       ///< SetAck/Query: the letter; Control: the control byte
  std::size_t payloadBytes = 0;  ///< Query: fixed payload length

  static Expectation none() { return {}; }
  static Expectation setAck(std::uint8_t letter) { return {Kind::SetAck, letter, 0}; }
  static Expectation query(std::uint8_t letter, std::size_t payload) {
    return {Kind::Query, letter, payload};
  }
  static Expectation queryText(std::uint8_t letter) { return {Kind::QueryText, letter, 0}; }
  static Expectation control(std::uint8_t ctl) { return {Kind::Control, ctl, 0}; }
  static Expectation ascii() { return {Kind::Ascii, 0, 0}; }
};

enum class ReplyKind : std::uint8_t { SetAck, Query, Control, Ascii };

/// A reply other than a record.
struct Reply {
  ReplyKind kind = ReplyKind::SetAck;
  /// SetAck/Query: the letter (0 when the reply was the bare `e c 00` form);
  /// Control: the control byte, or the caret letter when `caret`.
  std::uint8_t letter = 0;
  bool caret = false;
  bool solicited = true;  ///< false: a control reply nobody asked for (a device reset banner)
  Bytes payload;          ///< Query: the payload; Ascii: the text before the NUL
  ErrorSet errors;
  Instant firstByte{};
  Instant lastByte{};
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

struct RecordEvent {
  Record record;
  Instant firstByte{};
  Instant lastByte{};
};

using DecoderEvent = std::variant<RecordEvent, Reply>;

/// Everything the decoder has seen. Invariant (tested): bytesIn ==
/// bytesInFrames + bytesDiscarded + bytes held in the frame being parsed.
struct DecoderCounters {
  std::uint64_t bytesIn = 0;
  std::uint64_t bytesInFrames = 0;   ///< bytes of complete records and replies
  std::uint64_t bytesDiscarded = 0;  ///< bytes that belonged to no valid frame
  std::uint64_t records = 0;
  std::uint64_t recordsWithErrors = 0;  ///< records carrying an `e` tail
  std::uint64_t replies = 0;
  std::uint64_t unsolicited = 0;  ///< control replies nobody expected
  std::uint64_t resyncs = 0;      ///< frames abandoned part-way (then rescanned)
};

/// Host-side incremental decoder. Feed it any fragment; it yields records
/// and replies and resynchronises after garbage, lost or extra bytes.
///
/// Framing (§4.1, §4.2, §9.6): a record is the header `G`/`S`, exactly N
/// non-zero sensor bytes, the optional timestamp (flag byte of any value,
/// four non-zero bytes) and status byte (non-zero), then `00` or `e c`
/// pairs and `00`. Because sensor values are never 0 (§4.2), a lost byte
/// puts the NUL into a sensor slot and an extra byte puts a data byte where
/// the NUL belongs; either way the frame fails. On failure the bytes after
/// the failed header are scanned again for the next header, so the record
/// after a damaged one is not lost (VT's "skip to the next NUL" would lose it
/// when the damage ate the NUL). A record of just header, `e c` pairs and
/// NUL (`G e g 00`, the §12.3 variant of an unplugged glove) is accepted
/// with no sensor values. Replies are parsed by explicit length
/// (§3.5: payloads may contain 0x00), never by scanning for NUL.
class HostDecoder {
 public:
  /// Records are decoded while a format is set (after configuration).
  void setRecordFormat(std::optional<RecordFormat> format);
  [[nodiscard]] const std::optional<RecordFormat>& recordFormat() const { return format_; }
  /// The reply to the command just sent; replaces any earlier expectation.
  /// Cleared when the reply arrives.
  void expect(Expectation e) { expect_ = e; }
  [[nodiscard]] const Expectation& expectation() const { return expect_; }

  /// Decodes bytes that arrived at `at`; appends what completed to `out`.
  void feed(ByteSpan data, Instant at, std::vector<DecoderEvent>& out);
  /// Call when the line has been quiet for longer than a reply takes: a
  /// pending `? X e c 00` (ambiguous with a longer payload while more bytes
  /// could follow) is taken as the error reply; any other partial frame is
  /// discarded.
  void expire(std::vector<DecoderEvent>& out);
  /// Drops any partial frame (counted as discarded) and the expectation.
  void reset();

  [[nodiscard]] const DecoderCounters& counters() const { return counters_; }
  [[nodiscard]] bool midFrame() const { return frame_ != Frame::None; }

 private:
  enum class Frame : std::uint8_t {
    None,
    Record,
    SetAck,
    ErrorOnly,
    Query,
    QueryText,
    Control,
    Ascii
  };
  enum class Step : std::uint8_t { More, Done, Invalid };

  void push(std::uint8_t b, Instant at, std::vector<DecoderEvent>& out);
  bool begin(std::uint8_t b);
  Step step(std::uint8_t b);
  Step stepTail(std::uint8_t b, std::size_t tailStart);
  void complete(std::vector<DecoderEvent>& out);
  void fail(std::vector<DecoderEvent>& out);
  void emitQueryError(std::vector<DecoderEvent>& out);
  void clearFrame();

  std::optional<RecordFormat> format_;
  std::array<RecordField, 32> fieldAt_{};  ///< record field at each fixed offset
  std::size_t fixed_ = 0;
  Expectation expect_;
  DecoderCounters counters_;

  Frame frame_ = Frame::None;
  Bytes buf_;                ///< bytes of the frame being parsed
  std::vector<Instant> at_;  ///< their arrival instants
  ErrorSet tailErrors_;
  bool queryErrorCandidate_ = false;
  bool bareErrorRecord_ = false;  ///< `G e g 00`: no sensor bytes (§12.3 variant)
  std::vector<std::pair<std::uint8_t, Instant>> replay_;  ///< bytes to rescan after a failure
};

// --- device-side command decoder ---------------------------------------------------

/// One thing the host sent, as the device sees it.
struct HostCommand {
  enum class Kind : std::uint8_t {
    Poll,         ///< `G`
    Stream,       ///< `S`
    Set,          ///< binary set: `letter` + `args`
    Query,        ///< `? letter`
    Control,      ///< 0x03 / 0x09 / 0x12 (`letter` holds the byte)
    Caret,        ///< `^` + letter (§2.1 caret form; `letter` as received)
    Echo,         ///< an ASCII-mode character to echo at once (`letter`)
    AsciiPoll,    ///< `g` (§4.6)
    AsciiStream,  ///< `s`
    AsciiLine,    ///< a lower-case command line ended by CR (`line`)
    LineTooLong,  ///< an ASCII line over the limit was dropped
    Unknown,      ///< a byte that starts no command (`letter`)
  };
  Kind kind = Kind::Unknown;
  std::uint8_t letter = 0;
  Bytes args;
  std::string line;
  const CommandSpec* spec = nullptr;  ///< Set/Query: the table row, when known
};

/// Device-side incremental command decoder (§2, §3, §11 "byte-level
/// parser"). Binary argument bytes are data, whatever their value (§1: the
/// line is raw, so 0x03 inside `T`'s words is an argument, not Ctrl-C).
class CommandDecoder {
 public:
  static constexpr std::size_t kMaxAsciiLine = 64;

  explicit CommandDecoder(std::size_t sensors = 18) : sensors_(sensors) {}
  /// `C A` takes 2 × sensors argument bytes (§3.4).
  void setSensorCount(std::size_t sensors) { sensors_ = sensors; }
  void feed(std::uint8_t b, std::vector<HostCommand>& out);
  void reset();
  [[nodiscard]] bool idle() const { return state_ == State::Idle; }

 private:
  enum class State : std::uint8_t { Idle, Args, QueryLetter, CaretLetter, AsciiLine };
  void finishArgsIfComplete(std::vector<HostCommand>& out);

  std::size_t sensors_;
  State state_ = State::Idle;
  HostCommand pending_;
  std::size_t argsWanted_ = 0;
};

}  // namespace director::glove
