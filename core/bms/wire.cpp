// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements wire.hpp: The Body Model Server wire protocol (docs/bms-protocol.md).
#include "core/bms/wire.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "core/bms/values.hpp"
#include "core/body/layout.hpp"

namespace director::bms {
namespace {

using bytes::Bytes;
using bytes::ByteSpan;

// Largest value count of any mask: all seven parts, 133 values (§ 5.1).
const std::size_t kMaxValues = body::fieldCount(body::kMaskAll);

// Payload sizes of § 2. The fixed parts: HELLO 20, CONFIGURE 12, POLL 0,
// WELCOME 34 + names, CALIBRATION 16 + 4 v, DATA 32 + 2 v, ERROR 1 + reason.
constexpr std::size_t kHelloSize = 8 + kConfigSize;
constexpr std::size_t kWelcomeFixed = 34;
constexpr std::size_t kCalibrationFixed = 4 + kConfigSize;
constexpr std::size_t kDataFixed = data_offset::kValues;

const std::array<MessageSpec, 7> kTable = {{
    {MessageType::Hello, "HELLO", Sender::Client, kHelloSize, kHelloSize},
    {MessageType::Configure, "CONFIGURE", Sender::Client, kConfigSize, kConfigSize},
    {MessageType::Poll, "POLL", Sender::Client, 0, 0},
    {MessageType::Welcome, "WELCOME", Sender::Server, kWelcomeFixed,
     kWelcomeFixed + 2 * kMaxNameLength},
    {MessageType::Calibration, "CALIBRATION", Sender::Server, kCalibrationFixed + 4,
     kCalibrationFixed + 4 * kMaxValues},
    {MessageType::Data, "DATA", Sender::Server, kDataFixed + 2, kDataFixed + 2 * kMaxValues},
    {MessageType::Error, "ERROR", Sender::Server, 1, 1 + kMaxErrorReason},
}};

// Big-endian signed fields (two's complement), on top of core/bytes.hpp.
void putI16BE(Bytes& out, std::int16_t v) {
  bytes::putU16BE(out, static_cast<std::uint16_t>(v));
}
std::int16_t getI16BE(ByteSpan b, std::size_t at) {
  return static_cast<std::int16_t>(bytes::getU16BE(b, at));
}
void putInstant(Bytes& out, Instant t) {
  bytes::putU64BE(out, static_cast<std::uint64_t>(t.time_since_epoch().count()));
}
Instant getInstant(ByteSpan b, std::size_t at) {
  return Instant{Duration{static_cast<std::int64_t>(bytes::getU64BE(b, at))}};
}

std::size_t beginMessage(Bytes& out, MessageType type) {
  out.push_back(static_cast<std::uint8_t>(type));
  out.insert(out.end(), {0, 0, 0});
  return out.size();
}
void endMessage(Bytes& out, std::size_t payloadStart) {
  const std::size_t length = out.size() - payloadStart;
  out[payloadStart - 2] = static_cast<std::uint8_t>(length >> 8);
  out[payloadStart - 1] = static_cast<std::uint8_t>(length);
}

void putConfig(Bytes& out, const SessionConfig& c) {
  bytes::putU32BE(out, c.mask);
  bytes::putU32BE(out, c.rateMilliHz);
  out.push_back(static_cast<std::uint8_t>(c.mode));
  out.insert(out.end(), {0, 0, 0});
}

void putName(Bytes& out, const std::string& name) {
  const std::size_t n = std::min(name.size(), kMaxNameLength);
  out.push_back(static_cast<std::uint8_t>(n));
  out.insert(out.end(), name.begin(), name.begin() + static_cast<std::ptrdiff_t>(n));
}

bool zeros(ByteSpan b, std::size_t at, std::size_t n) {
  return std::all_of(b.begin() + static_cast<std::ptrdiff_t>(at),
                     b.begin() + static_cast<std::ptrdiff_t>(at + n),
                     [](std::uint8_t x) { return x == 0; });
}

std::string hex8(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%02X", static_cast<unsigned>(v));
  return text;
}

/// A payload problem: code and reason; the decoder adds the offset.
struct Problem {
  ErrorCode code;
  std::string reason;
};

std::optional<Problem> parseConfig(ByteSpan p, std::size_t at, std::string_view what,
                                   SessionConfig& c) {
  c.mask = bytes::getU32BE(p, at);
  c.rateMilliHz = bytes::getU32BE(p, at + 4);
  const std::uint8_t mode = p[at + 8];
  if (mode > 1) {
    return Problem{ErrorCode::OutOfRange, std::string(what) + " mode " + std::to_string(mode) +
                                              " is neither 0 (stream) nor 1 (polled)"};
  }
  c.mode = static_cast<Mode>(mode);
  if (!zeros(p, at + 9, 3))
    return Problem{ErrorCode::Malformed, std::string(what) + " reserved bytes are not zero"};
  return std::nullopt;
}

std::optional<Problem> checkMask(body::PartMask mask, std::string_view what) {
  if (mask == 0 || (mask & ~body::kMaskAll) != 0) {
    return Problem{ErrorCode::Malformed,
                   std::string(what) + " part mask " + hex8(mask) + " is not a set of parts"};
  }
  return std::nullopt;
}

std::optional<Problem> sizeFor(std::string_view what, std::size_t got, std::size_t expected) {
  if (got == expected) return std::nullopt;
  return Problem{ErrorCode::Malformed, std::string(what) + " payload of " + std::to_string(got) +
                                           " bytes does not match its part mask (" +
                                           std::to_string(expected) + " bytes)"};
}

std::optional<Problem> parse(MessageType type, ByteSpan p, ClientMessage& out) {
  switch (type) {
    case MessageType::Hello: {
      if (!std::equal(kClientMagic.begin(), kClientMagic.end(), p.begin())) {
        return Problem{ErrorCode::BadMagic, "HELLO does not start with \"BMSC\" (" +
                                                bytes::toHex(p.first(4)) +
                                                "): not a Body Model Server client"};
      }
      Hello m;
      m.version = p[4];
      if (m.version == 0)
        return Problem{ErrorCode::UnsupportedVersion,
                       "HELLO asks for protocol version 0; versions start at 1"};
      if (!zeros(p, 5, 3))
        return Problem{ErrorCode::Malformed, "HELLO reserved bytes are not zero"};
      if (auto e = parseConfig(p, 8, "HELLO", m.config)) return e;
      out = m;
      return std::nullopt;
    }
    case MessageType::Configure: {
      Configure m;
      if (auto e = parseConfig(p, 0, "CONFIGURE", m.config)) return e;
      out = m;
      return std::nullopt;
    }
    case MessageType::Poll:
      out = Poll{};
      return std::nullopt;
    default:
      break;
  }
  return Problem{ErrorCode::UnknownType, "not a client message"};
}

std::optional<Problem> parse(MessageType type, ByteSpan p, ServerMessage& out) {
  switch (type) {
    case MessageType::Welcome: {
      if (!std::equal(kServerMagic.begin(), kServerMagic.end(), p.begin())) {
        return Problem{ErrorCode::BadMagic, "WELCOME does not start with \"BMSS\" (" +
                                                bytes::toHex(p.first(4)) +
                                                "): not a Body Model Server"};
      }
      Welcome m;
      m.version = p[4];
      if (m.version == 0)
        return Problem{ErrorCode::UnsupportedVersion, "WELCOME names protocol version 0"};
      m.flags = p[5];
      if ((m.flags & ~kWelcomeFlagsKnown) != 0 || !zeros(p, 6, 2))
        return Problem{ErrorCode::Malformed, "WELCOME reserved bytes are not zero"};
      m.sessionId = bytes::getU32BE(p, 8);
      m.maxRateMilliHz = bytes::getU32BE(p, 12);
      m.modelRateMilliHz = bytes::getU32BE(p, 16);
      m.available = bytes::getU32BE(p, 20);
      m.midnightAt = getInstant(p, 24);
      const std::size_t rigLength = p[32];
      if (p.size() < kWelcomeFixed + rigLength) {
        return Problem{ErrorCode::Malformed, "WELCOME rig name of " + std::to_string(rigLength) +
                                                 " bytes runs past the payload"};
      }
      m.rig.assign(p.begin() + 33, p.begin() + 33 + static_cast<std::ptrdiff_t>(rigLength));
      const std::size_t subjectAt = 33 + rigLength;
      const std::size_t subjectLength = p[subjectAt];
      if (auto e = sizeFor("WELCOME", p.size(), kWelcomeFixed + rigLength + subjectLength))
        return e;
      m.subject.assign(p.begin() + static_cast<std::ptrdiff_t>(subjectAt + 1), p.end());
      out = std::move(m);
      return std::nullopt;
    }
    case MessageType::Calibration: {
      Calibration m;
      m.configSequence = bytes::getU32BE(p, 0);
      if (auto e = parseConfig(p, 4, "CALIBRATION", m.config)) return e;
      if (auto e = checkMask(m.config.mask, "CALIBRATION")) return e;
      const std::size_t n = body::fieldCount(m.config.mask);
      if (auto e = sizeFor("CALIBRATION", p.size(), kCalibrationFixed + 4 * n)) return e;
      m.limits.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        m.limits[i] = {getI16BE(p, kCalibrationFixed + 4 * i),
                       getI16BE(p, kCalibrationFixed + 4 * i + 2)};
      }
      out = std::move(m);
      return std::nullopt;
    }
    case MessageType::Data: {
      using namespace data_offset;
      DataRecord m;
      m.timestamp = bytes::getU32BE(p, kTimestamp);
      m.frameSequence = bytes::getU32BE(p, kFrameSequence);
      m.recordSequence = bytes::getU32BE(p, kRecordSequence);
      m.mask = p[kMask];
      m.stale = p[kStale];
      if (auto e = checkMask(m.mask, "DATA")) return e;
      if ((m.stale & ~m.mask) != 0) {
        return Problem{ErrorCode::Malformed, "DATA stale mask " + hex8(m.stale) +
                                                 " names parts outside its mask " + hex8(m.mask)};
      }
      if (p[kCause] > 1)
        return Problem{ErrorCode::Malformed,
                       "DATA cause " + std::to_string(p[kCause]) + " is neither 0 nor 1"};
      m.cause = static_cast<Cause>(p[kCause]);
      if (p[kCause + 1] != 0)
        return Problem{ErrorCode::Malformed, "DATA reserved byte is not zero"};
      m.modelUpdatedAt = getInstant(p, kModelUpdated);
      m.sentAt = getInstant(p, kSent);
      const std::size_t n = body::fieldCount(m.mask);
      if (auto e = sizeFor("DATA", p.size(), kValues + 2 * n)) return e;
      m.values.resize(n);
      for (std::size_t i = 0; i < n; ++i) m.values[i] = getI16BE(p, kValues + 2 * i);
      out = std::move(m);
      return std::nullopt;
    }
    case MessageType::Error: {
      ErrorMessage m;
      m.code = static_cast<ErrorCode>(p[0]);  // codes a later version adds pass through
      m.reason.assign(p.begin() + 1, p.end());
      out = std::move(m);
      return std::nullopt;
    }
    default:
      break;
  }
  return Problem{ErrorCode::UnknownType, "not a server message"};
}

template <typename Message>
constexpr Sender senderOf() {
  return std::is_same_v<Message, ClientMessage> ? Sender::Client : Sender::Server;
}

/// Checks the 4-byte header at `b` (at least kHeaderSize bytes).
template <typename Message>
std::optional<Problem> checkHeader(ByteSpan b, const MessageSpec*& spec, std::size_t& length) {
  constexpr Sender expected = senderOf<Message>();
  spec = findMessage(b[0]);
  if (spec == nullptr || spec->sender != expected) {
    return Problem{ErrorCode::UnknownType, "message type " + hex8(b[0]) + " is not one a " +
                                               (expected == Sender::Client ? "client" : "server") +
                                               " sends"};
  }
  if (b[1] != 0)
    return Problem{ErrorCode::Malformed,
                   std::string(spec->name) + " header reserved byte is " + hex8(b[1])};
  length = bytes::getU16BE(b, 2);
  if (length < spec->minPayload || length > spec->maxPayload) {
    std::string allowed =
        spec->minPayload == spec->maxPayload
            ? std::to_string(spec->minPayload)
            : std::to_string(spec->minPayload) + ".." + std::to_string(spec->maxPayload);
    return Problem{ErrorCode::Malformed, std::string(spec->name) + " payload length " +
                                             std::to_string(length) + " (must be " + allowed + ")"};
  }
  return std::nullopt;
}

template <typename Message>
std::variant<Message, DecodeError> decodeWhole(ByteSpan b) {
  if (b.size() < kHeaderSize)
    return DecodeError{ErrorCode::Malformed, "message shorter than its 4-byte header", 0};
  const MessageSpec* spec = nullptr;
  std::size_t length = 0;
  if (auto e = checkHeader<Message>(b, spec, length)) return DecodeError{e->code, e->reason, 0};
  if (b.size() != kHeaderSize + length) {
    return DecodeError{ErrorCode::Malformed,
                       std::string(spec->name) + " of " + std::to_string(b.size()) +
                           " bytes, header says " + std::to_string(kHeaderSize + length),
                       0};
  }
  Message m;
  if (auto e = parse(spec->type, b.subspan(kHeaderSize), m))
    return DecodeError{e->code, e->reason, 0};
  return m;
}

}  // namespace

std::span<const MessageSpec> messageTable() {
  return kTable;
}

const MessageSpec* findMessage(std::uint8_t type) {
  for (const MessageSpec& s : kTable) {
    if (static_cast<std::uint8_t>(s.type) == type) return &s;
  }
  return nullptr;
}

std::string_view modeName(Mode mode) {
  return mode == Mode::Stream ? "stream" : "polled";
}

std::optional<Mode> parseMode(std::string_view name) {
  if (name == "stream") return Mode::Stream;
  if (name == "polled" || name == "poll") return Mode::Polled;
  return std::nullopt;
}

std::string_view errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::Malformed:
      return "malformed";
    case ErrorCode::UnknownType:
      return "unknown-type";
    case ErrorCode::BadMagic:
      return "bad-magic";
    case ErrorCode::UnsupportedVersion:
      return "unsupported-version";
    case ErrorCode::OutOfRange:
      return "out-of-range";
    case ErrorCode::Unexpected:
      return "unexpected";
    case ErrorCode::ServerFull:
      return "server-full";
    case ErrorCode::HandshakeTimeout:
      return "handshake-timeout";
    case ErrorCode::ShuttingDown:
      return "shutting-down";
    case ErrorCode::PartUnavailable:
      return "part-unavailable";
    case ErrorCode::TooManyRequests:
      return "too-many-requests";
  }
  return "error";
}

std::uint32_t toMilliHz(double hz) {
  if (!(hz > 0)) return 0;
  const double m = std::round(hz * 1000.0);
  return m >= 4294967295.0 ? 0xFFFFFFFFU : static_cast<std::uint32_t>(m);
}

void encode(Bytes& out, const Hello& m) {
  const std::size_t at = beginMessage(out, MessageType::Hello);
  out.insert(out.end(), kClientMagic.begin(), kClientMagic.end());
  out.insert(out.end(), {m.version, 0, 0, 0});
  putConfig(out, m.config);
  endMessage(out, at);
}

void encode(Bytes& out, const Configure& m) {
  const std::size_t at = beginMessage(out, MessageType::Configure);
  putConfig(out, m.config);
  endMessage(out, at);
}

void encode(Bytes& out, const Poll&) {
  endMessage(out, beginMessage(out, MessageType::Poll));
}

void encode(Bytes& out, const Welcome& m) {
  const std::size_t at = beginMessage(out, MessageType::Welcome);
  out.insert(out.end(), kServerMagic.begin(), kServerMagic.end());
  out.insert(out.end(), {m.version, m.flags, 0, 0});
  bytes::putU32BE(out, m.sessionId);
  bytes::putU32BE(out, m.maxRateMilliHz);
  bytes::putU32BE(out, m.modelRateMilliHz);
  bytes::putU32BE(out, m.available);
  putInstant(out, m.midnightAt);
  putName(out, m.rig);
  putName(out, m.subject);
  endMessage(out, at);
}

void encode(Bytes& out, const Calibration& m) {
  const std::size_t at = beginMessage(out, MessageType::Calibration);
  bytes::putU32BE(out, m.configSequence);
  putConfig(out, m.config);
  for (const Limit& l : m.limits) {
    putI16BE(out, l.min);
    putI16BE(out, l.max);
  }
  endMessage(out, at);
}

void encode(Bytes& out, const DataRecord& m) {
  const std::size_t at = beginMessage(out, MessageType::Data);
  bytes::putU32BE(out, m.timestamp);
  bytes::putU32BE(out, m.frameSequence);
  bytes::putU32BE(out, m.recordSequence);
  out.push_back(static_cast<std::uint8_t>(m.mask));
  out.push_back(static_cast<std::uint8_t>(m.stale));
  out.push_back(static_cast<std::uint8_t>(m.cause));
  out.push_back(0);
  putInstant(out, m.modelUpdatedAt);
  putInstant(out, m.sentAt);
  for (std::int16_t v : m.values) putI16BE(out, v);
  endMessage(out, at);
}

void encode(Bytes& out, const ErrorMessage& m) {
  const std::size_t at = beginMessage(out, MessageType::Error);
  out.push_back(static_cast<std::uint8_t>(m.code));
  const std::size_t n = std::min(m.reason.size(), kMaxErrorReason);
  out.insert(out.end(), m.reason.begin(), m.reason.begin() + static_cast<std::ptrdiff_t>(n));
  endMessage(out, at);
}

void encode(Bytes& out, const ClientMessage& m) {
  std::visit([&out](const auto& x) { encode(out, x); }, m);
}
void encode(Bytes& out, const ServerMessage& m) {
  std::visit([&out](const auto& x) { encode(out, x); }, m);
}

bool stampSent(std::span<std::uint8_t> message, Instant sentAt) {
  constexpr std::size_t at = kHeaderSize + data_offset::kSent;
  if (message.size() < at + 8 || message[0] != static_cast<std::uint8_t>(MessageType::Data))
    return false;
  const auto v = static_cast<std::uint64_t>(sentAt.time_since_epoch().count());
  for (std::size_t i = 0; i < 8; ++i)
    message[at + i] = static_cast<std::uint8_t>(v >> (8 * (7 - i)));
  return true;
}

std::optional<DecodeError> validateConfig(const SessionConfig& c, std::uint32_t maxRateMilliHz,
                                          body::PartMask available) {
  auto rate = [](std::uint32_t mhz) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f Hz", toHz(mhz));
    return std::string(text);
  };
  if (c.mask == 0) return DecodeError{ErrorCode::OutOfRange, "part mask 0x00 names no part", 0};
  if ((c.mask & ~body::kMaskAll) != 0) {
    return DecodeError{ErrorCode::OutOfRange,
                       "part mask " + hex8(c.mask) +
                           " has bits above TOR (0x40): valid parts are LA,LH,RA,RH,EYE,HED,TOR",
                       0};
  }
  if ((c.mask & ~available) != 0) {
    return DecodeError{ErrorCode::PartUnavailable,
                       "parts " + partList(c.mask & ~available) +
                           " are not available from this server (it has " + partList(available) +
                           ")",
                       0};
  }
  if (c.mode == Mode::Stream && c.rateMilliHz == 0) {
    return DecodeError{ErrorCode::OutOfRange, "stream mode needs a rate above 0 Hz", 0};
  }
  if (c.rateMilliHz > maxRateMilliHz) {
    return DecodeError{ErrorCode::OutOfRange,
                       "rate " + rate(c.rateMilliHz) + " is above this server's maximum of " +
                           rate(maxRateMilliHz),
                       0};
  }
  return std::nullopt;
}

template <typename M>
void Decoder<M>::feed(ByteSpan data) {
  if (error_) return;
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), data.begin(), data.end());
}

template <typename M>
typename Decoder<M>::Step Decoder<M>::fail(ErrorCode code, std::string reason) {
  error_ = DecodeError{code, std::move(reason), static_cast<std::size_t>(consumed_)};
  buffer_.clear();
  start_ = 0;
  return Step::Error;
}

template <typename M>
typename Decoder<M>::Step Decoder<M>::next(M& out) {
  if (error_) return Step::Error;
  // Waiting for more: move the partial message to the front, so the buffer
  // never holds more than one partial message plus the latest fragment.
  auto needMore = [this] {
    if (start_ > 0) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
      start_ = 0;
    }
    return Step::NeedMore;
  };
  const ByteSpan pending = ByteSpan(buffer_).subspan(start_);
  if (pending.size() < kHeaderSize) return needMore();
  const MessageSpec* spec = nullptr;
  std::size_t length = 0;
  if (auto e = checkHeader<M>(pending, spec, length)) return fail(e->code, std::move(e->reason));
  if (pending.size() < kHeaderSize + length) return needMore();
  if (auto e = parse(spec->type, pending.subspan(kHeaderSize, length), out))
    return fail(e->code, std::move(e->reason));
  start_ += kHeaderSize + length;
  consumed_ += kHeaderSize + length;
  ++messages_;
  return Step::Message;
}

template class Decoder<ClientMessage>;
template class Decoder<ServerMessage>;

std::variant<ClientMessage, DecodeError> decodeClientMessage(ByteSpan message) {
  return decodeWhole<ClientMessage>(message);
}
std::variant<ServerMessage, DecodeError> decodeServerMessage(ByteSpan message) {
  return decodeWhole<ServerMessage>(message);
}

}  // namespace director::bms
