// SPDX-License-Identifier: MIT
/// @file
/// @brief The Body Model Server wire protocol (docs/bms-protocol.md):
///        message types, one table of their sizes, encoders for every
///        message and incremental decoders for both directions.
///
/// Pure: bytes in, typed messages out, and back. Every multi-byte field is
/// big-endian (protocol § 2) and read or written at an explicit offset.
/// Decoders accept any fragment, never throw, and report the first error
/// with a code, a reason and the stream offset; after an error they stay
/// failed (a TCP stream that lost its framing cannot be trusted again).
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

#include "core/body/skeleton.hpp"
#include "core/bytes.hpp"
#include "core/time.hpp"

namespace director::bms {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderSize = 4;   ///< type, reserved, u16 payload length
inline constexpr std::size_t kConfigSize = 12;  ///< § 3.1
inline constexpr std::size_t kMaxErrorReason = 1023;
inline constexpr std::size_t kMaxNameLength = 255;  ///< rig and subject in WELCOME
inline constexpr std::array<std::uint8_t, 4> kClientMagic = {'B', 'M', 'S', 'C'};
inline constexpr std::array<std::uint8_t, 4> kServerMagic = {'B', 'M', 'S', 'S'};

enum class MessageType : std::uint8_t {
  Hello = 0x01,
  Configure = 0x02,
  Poll = 0x03,
  Welcome = 0x81,
  Calibration = 0x82,
  Data = 0x83,
  Error = 0x84,
};

enum class Sender : std::uint8_t { Client, Server };

/// One row of the message table (protocol § 2): who sends it and the
/// payload sizes a receiver accepts before reading the payload. For
/// CALIBRATION and DATA the exact size also depends on the part mask
/// inside; the decoder checks that once the payload is in.
struct MessageSpec {
  MessageType type;
  std::string_view name;
  Sender sender;
  std::size_t minPayload;
  std::size_t maxPayload;
};
[[nodiscard]] std::span<const MessageSpec> messageTable();
[[nodiscard]] const MessageSpec* findMessage(std::uint8_t type);

enum class Mode : std::uint8_t { Stream = 0, Polled = 1 };
enum class Cause : std::uint8_t { Stream = 0, Poll = 1 };
[[nodiscard]] std::string_view modeName(Mode mode);  ///< "stream", "polled"
[[nodiscard]] std::optional<Mode> parseMode(std::string_view name);

/// ERROR codes (protocol § 4.4).
enum class ErrorCode : std::uint8_t {
  Malformed = 1,
  UnknownType = 2,
  BadMagic = 3,
  UnsupportedVersion = 4,
  OutOfRange = 5,
  Unexpected = 6,
  ServerFull = 7,
  HandshakeTimeout = 8,
  ShuttingDown = 9,
  PartUnavailable = 10,
  TooManyRequests = 11,
};
[[nodiscard]] std::string_view errorCodeName(ErrorCode code);  ///< "out-of-range"

/// The configuration block of HELLO, CONFIGURE and CALIBRATION (§ 3.1).
struct SessionConfig {
  body::PartMask mask = 0;
  std::uint32_t rateMilliHz = 0;
  Mode mode = Mode::Stream;
  friend bool operator==(const SessionConfig&, const SessionConfig&) = default;
};

/// Hertz to the wire's millihertz, rounded to nearest; negative or NaN → 0.
[[nodiscard]] std::uint32_t toMilliHz(double hz);
[[nodiscard]] constexpr double toHz(std::uint32_t milliHz) {
  return milliHz / 1000.0;
}

struct Hello {
  std::uint8_t version = kProtocolVersion;
  SessionConfig config;
  friend bool operator==(const Hello&, const Hello&) = default;
};
struct Configure {
  SessionConfig config;
  friend bool operator==(const Configure&, const Configure&) = default;
};
struct Poll {
  friend bool operator==(const Poll&, const Poll&) = default;
};

/// WELCOME flags (§ 4.1).
inline constexpr std::uint8_t kWelcomeReplayTimeline =
    0x01;  ///< model instants are not the steady clock
inline constexpr std::uint8_t kWelcomeFlagsKnown = kWelcomeReplayTimeline;

struct Welcome {
  std::uint8_t version = kProtocolVersion;
  std::uint8_t flags = 0;  ///< kWelcomeReplayTimeline
  std::uint32_t sessionId = 0;
  std::uint32_t maxRateMilliHz = 0;
  std::uint32_t modelRateMilliHz = 0;  ///< 0: unknown
  body::PartMask available = body::kMaskAll;
  Instant midnightAt{};  ///< time-stamps count from here (§ 6)
  std::string rig;       ///< at most kMaxNameLength bytes (longer is cut)
  std::string subject;
  friend bool operator==(const Welcome&, const Welcome&) = default;
};

/// A calibration limit pair, quantised like the values (§ 4.2).
struct Limit {
  std::int16_t min = 0;
  std::int16_t max = 0;
  friend bool operator==(const Limit&, const Limit&) = default;
};

struct Calibration {
  std::uint32_t configSequence = 1;
  SessionConfig config;
  std::vector<Limit> limits;  ///< one per value of config.mask, data order
  friend bool operator==(const Calibration&, const Calibration&) = default;
};

struct DataRecord {
  std::uint32_t timestamp = 0;       ///< hundredths of a second since midnight
  std::uint32_t frameSequence = 0;   ///< model update (low 32 bits)
  std::uint32_t recordSequence = 0;  ///< this session's DATA counter, from 1
  body::PartMask mask = 0;
  body::PartMask stale = 0;
  Cause cause = Cause::Stream;
  Instant modelUpdatedAt{};
  Instant sentAt{};
  std::vector<std::int16_t> values;  ///< one per value of mask, data order
  friend bool operator==(const DataRecord&, const DataRecord&) = default;
};

struct ErrorMessage {
  ErrorCode code = ErrorCode::Malformed;
  std::string reason;  ///< at most kMaxErrorReason bytes (longer is cut)
  friend bool operator==(const ErrorMessage&, const ErrorMessage&) = default;
};

using ClientMessage = std::variant<Hello, Configure, Poll>;
using ServerMessage = std::variant<Welcome, Calibration, DataRecord, ErrorMessage>;

/// Byte offsets inside the DATA payload (§ 4.3); exposed because the
/// server stamps `sent` into an encoded record just before writing it.
namespace data_offset {
inline constexpr std::size_t kTimestamp = 0;
inline constexpr std::size_t kFrameSequence = 4;
inline constexpr std::size_t kRecordSequence = 8;
inline constexpr std::size_t kMask = 12;
inline constexpr std::size_t kStale = 13;
inline constexpr std::size_t kCause = 14;
inline constexpr std::size_t kModelUpdated = 16;
inline constexpr std::size_t kSent = 24;
inline constexpr std::size_t kValues = 32;
}  // namespace data_offset

// Encoders: append one whole message (header + payload) to `out`. The
// caller keeps values and limits consistent with the mask (their count is
// fieldCount(mask)); names and reasons longer than the wire allows are cut.
void encode(bytes::Bytes& out, const Hello& m);
void encode(bytes::Bytes& out, const Configure& m);
void encode(bytes::Bytes& out, const Poll& m);
void encode(bytes::Bytes& out, const Welcome& m);
void encode(bytes::Bytes& out, const Calibration& m);
void encode(bytes::Bytes& out, const DataRecord& m);
void encode(bytes::Bytes& out, const ErrorMessage& m);
void encode(bytes::Bytes& out, const ClientMessage& m);
void encode(bytes::Bytes& out, const ServerMessage& m);

template <typename M>
[[nodiscard]] bytes::Bytes encode(const M& m) {
  bytes::Bytes out;
  encode(out, m);
  return out;
}

/// Overwrites the `sent` instant of one encoded DATA message (header
/// included). Returns false if `message` is not a DATA message.
bool stampSent(std::span<std::uint8_t> message, Instant sentAt);

/// Why a byte stream is not a valid message sequence.
struct DecodeError {
  ErrorCode code = ErrorCode::Malformed;
  std::string reason;
  std::size_t offset = 0;  ///< stream offset of the offending message's first byte
};

/// Semantic checks of a configuration block (§ 3.1) against a server's
/// limits: the reason names the field and the value. nullopt: valid.
[[nodiscard]] std::optional<DecodeError> validateConfig(const SessionConfig& config,
                                                        std::uint32_t maxRateMilliHz,
                                                        body::PartMask available);

/// Incremental decoder of one direction of the stream. `M` is
/// ClientMessage (the server's decoder) or ServerMessage (the client's).
template <typename M>
class Decoder {
 public:
  enum class Step { NeedMore, Message, Error };

  /// Appends bytes; any fragmentation is fine.
  void feed(bytes::ByteSpan data);
  /// The next complete message, or NeedMore, or Error (sticky: see error()).
  Step next(M& out);

  [[nodiscard]] const std::optional<DecodeError>& error() const { return error_; }
  [[nodiscard]] std::uint64_t messages() const { return messages_; }
  [[nodiscard]] std::uint64_t bytesConsumed() const { return consumed_; }
  /// Bytes fed but not yet part of a returned message.
  [[nodiscard]] std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  Step fail(ErrorCode code, std::string reason);

  bytes::Bytes buffer_;
  std::size_t start_ = 0;
  std::uint64_t consumed_ = 0;
  std::uint64_t messages_ = 0;
  std::optional<DecodeError> error_;
};

using ServerSideDecoder = Decoder<ClientMessage>;  ///< reads what clients send
using ClientSideDecoder = Decoder<ServerMessage>;  ///< reads what servers send

/// Decodes exactly one whole message (header + payload) of the given
/// direction, e.g. a recording entry. Errors as in Decoder.
[[nodiscard]] std::variant<ClientMessage, DecodeError> decodeClientMessage(bytes::ByteSpan message);
[[nodiscard]] std::variant<ServerMessage, DecodeError> decodeServerMessage(bytes::ByteSpan message);

}  // namespace director::bms
