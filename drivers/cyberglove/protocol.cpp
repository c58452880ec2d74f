// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements protocol.hpp: The CyberGlove (CGIU) RS-232 protocol as data.
#include "drivers/cyberglove/protocol.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace director::glove {

std::optional<ErrorCode> errorCodeFromByte(std::uint8_t b) {
  switch (b) {
    case '?':
      return ErrorCode::UnknownCommand;
    case 'n':
      return ErrorCode::BadNumber;
    case 'g':
      return ErrorCode::GloveNotPlugged;
    case 's':
      return ErrorCode::SamplingTooFast;
    case 'y':
      return ErrorCode::SyncTooFast;
    default:
      return std::nullopt;
  }
}

std::string_view errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::UnknownCommand:
      return "unknown command (e?)";
    case ErrorCode::BadNumber:
      return "bad numeric entry (en)";
    case ErrorCode::GloveNotPlugged:
      return "glove not plugged in (eg)";
    case ErrorCode::SamplingTooFast:
      return "sampling rate too fast (es)";
    case ErrorCode::SyncTooFast:
      return "external-sync rate too fast (ey)";
  }
  return "?";
}

int ErrorSet::count() const {
  return std::popcount(bits_);
}

std::array<std::optional<ErrorCode>, 5> ErrorSet::ordered() const {
  std::array<std::optional<ErrorCode>, 5> out{};
  std::size_t n = 0;
  for (ErrorCode c :
       {ErrorCode::SamplingTooFast, ErrorCode::SyncTooFast, ErrorCode::GloveNotPlugged,
        ErrorCode::UnknownCommand, ErrorCode::BadNumber}) {
    if (has(c)) out[n++] = c;
  }
  return out;
}

// --- command table ------------------------------------------------------------

namespace {

constexpr auto Poll = CommandRole::Poll;
constexpr auto Stream = CommandRole::Stream;
constexpr auto Set = CommandRole::Set;
constexpr auto QueryOnly = CommandRole::QueryOnly;
constexpr auto NoArgs = ArgShape::None;
constexpr auto Args = ArgShape::Fixed;
constexpr auto Calibration = ArgShape::Calibration;
constexpr auto Actuators = ArgShape::Actuators;
constexpr auto Binary = PayloadShape::Fixed;  // a fixed-size binary reply
constexpr auto PerSensorPair = PayloadShape::PerSensorPair;
constexpr auto Text = PayloadShape::Text;

// letter, name, role, args, argBytes, boolean, reply, replyBytes, ascii, asciiArgs, section
constexpr std::array kCommands{
    CommandSpec{'?', "command summary", QueryOnly, NoArgs, 0, false, Text, 0, 0, 0, "§3.5"},
    CommandSpec{'A', "CyberTouch actuators", Set, Actuators, 0, false, Binary, 6, 0, 0, "§3.2"},
    CommandSpec{'B', "baud-divide code", Set, Args, 1, false, Binary, 1, 'b', 1, "§1.1"},
    CommandSpec{'C', "hardware offset/gain", Set, Calibration, 0, false, PerSensorPair, 0, 'c', 0,
                "§3.4"},
    CommandSpec{'D', "timestamp in records", Set, Args, 1, true, Binary, 1, 'd', 1, "§3.2, §4.3"},
    CommandSpec{'F', "digital filter", Set, Args, 1, true, Binary, 1, 'f', 1, "§3.2"},
    CommandSpec{'G', "poll one record / glove OK", Poll, NoArgs, 0, false, Binary, 1, 'g', 0,
                "§3.1, §3.5"},
    CommandSpec{'J', "wrist switch controls light", Set, Args, 1, true, Binary, 1, 'j', 1, "§3.2"},
    CommandSpec{'K', "hardware sensor mask", QueryOnly, NoArgs, 0, false, Binary, 3, 0, 0, "§3.5"},
    CommandSpec{'L', "wrist light", Set, Args, 1, true, Binary, 1, 'l', 1, "§3.2"},
    CommandSpec{'M', "software sensor mask", Set, Args, 3, false, Binary, 3, 'm', 3, "§3.2, §5"},
    CommandSpec{'N', "values per record", Set, Args, 1, false, Binary, 1, 'n', 1, "§3.2, §4.1"},
    CommandSpec{'P', "parameter flags", Set, Args, 3, false, Binary, 3, 'p', 3, "§3.3"},
    CommandSpec{'Q', "quantized values", Set, Args, 1, true, Binary, 1, 'q', 1, "§3.2"},
    CommandSpec{'R', "right hand", QueryOnly, NoArgs, 0, false, Binary, 1, 0, 0, "§3.5"},
    CommandSpec{'S', "stream records / sensor count", Stream, NoArgs, 0, false, Binary, 1, 's', 0,
                "§3.1, §3.5"},
    CommandSpec{'T', "sample period", Set, Args, 4, false, Binary, 4, 't', 2, "§3.2, §6.1"},
    CommandSpec{'U', "status byte in records", Set, Args, 1, true, Binary, 1, 'u', 1, "§3.2, §4.4"},
    CommandSpec{'V', "version", QueryOnly, NoArgs, 0, false, Binary, 4, 0, 0, "§3.5"},
    CommandSpec{'W', "wrist switch", Set, Args, 1, true, Binary, 1, 'w', 1, "§3.2"},
    CommandSpec{'Y', "external sync, binary records", Set, Args, 1, true, Binary, 1, 0, 0, "§3.2"},
    CommandSpec{'i', "information text", QueryOnly, NoArgs, 0, false, Text, 0, 0, 0, "§3.5"},
    CommandSpec{'y', "external sync, ASCII records", Set, Args, 1, true, Binary, 1, 0, 0, "§3.2"},
};

constexpr std::array<SensorInfo, kMaskBits> kSensors{{
    {Sensor::ThumbRotation, "thumb_rotation", "THUMB MCP", "thumb rotation / TMJ"},
    {Sensor::ThumbMcp, "thumb_mcp", "THUMB PIP", "thumb MCPJ (inner joint)"},
    {Sensor::ThumbIp, "thumb_ip", "THUMB DIP", "thumb IPJ (outer joint)"},
    {Sensor::ThumbAbduction, "thumb_abduction", "THUMB ABDUCT", "thumb abduction (thumb-index)"},
    {Sensor::IndexMcp, "index_mcp", "INDEX MCP", "index MCPJ"},
    {Sensor::IndexPip, "index_pip", "INDEX PIP", "index PIPJ"},
    {Sensor::IndexDip, "index_dip", "INDEX DIP", "index DIPJ"},
    {Sensor::IndexAbduction, "index_abduction", "INDEX ABDUCT",
     "index absolute abduction (not implemented)"},
    {Sensor::MiddleMcp, "middle_mcp", "MIDDLE MCP", "middle MCPJ"},
    {Sensor::MiddlePip, "middle_pip", "MIDDLE PIP", "middle PIPJ"},
    {Sensor::MiddleDip, "middle_dip", "MIDDLE DIP", "middle DIPJ"},
    {Sensor::MiddleIndexAbduction, "middle_index_abduction", "MIDDLE ABDUCT",
     "middle-index abduction"},
    {Sensor::RingMcp, "ring_mcp", "RING MCP", "ring MCPJ"},
    {Sensor::RingPip, "ring_pip", "RING PIP", "ring PIPJ"},
    {Sensor::RingDip, "ring_dip", "RING DIP", "ring DIPJ"},
    {Sensor::RingMiddleAbduction, "ring_middle_abduction", "RING ABDUCT", "ring-middle abduction"},
    {Sensor::PinkyMcp, "pinky_mcp", "PINKY MCP", "pinkie MCPJ"},
    {Sensor::PinkyPip, "pinky_pip", "PINKY PIP", "pinkie PIPJ"},
    {Sensor::PinkyDip, "pinky_dip", "PINKY DIP", "pinkie DIPJ"},
    {Sensor::PinkyRingAbduction, "pinky_ring_abduction", "PINKY ABDUCT", "pinkie-ring abduction"},
    {Sensor::PalmArch, "palm_arch", "CARPUS 0", "palm arch"},
    {Sensor::WristPitch, "wrist_pitch", "CARPUS 1", "wrist pitch (flexion/extension)"},
    {Sensor::WristYaw, "wrist_yaw", "CARPUS 2", "wrist yaw (abduction/adduction)"},
    {Sensor::Unused, "unused", "-", "not used"},
}};

constexpr std::array<std::uint32_t, 6> kListedBauds{115200, 57600, 38400, 28800, 19200, 9600};

}  // namespace

std::span<const CommandSpec> commandTable() {
  return kCommands;
}

const CommandSpec* findCommand(std::uint8_t letter) {
  for (const CommandSpec& c : kCommands) {
    if (c.letter == letter) return &c;
  }
  return nullptr;
}

const CommandSpec* findAsciiCommand(std::uint8_t letter) {
  if (letter == 0) return nullptr;
  for (const CommandSpec& c : kCommands) {
    if (c.ascii == letter) return &c;
  }
  return nullptr;
}

std::optional<std::size_t> queryPayloadBytes(const CommandSpec& spec, std::size_t sensors) {
  switch (spec.reply) {
    case PayloadShape::Fixed:
      return spec.replyBytes;
    case PayloadShape::PerSensorPair:
      return 2 * sensors;
    case PayloadShape::None:
    case PayloadShape::Text:
      return std::nullopt;
  }
  return std::nullopt;
}

// --- sensors ----------------------------------------------------------------------

std::span<const SensorInfo, kMaskBits> sensorTable() {
  return kSensors;
}

const SensorInfo& sensorInfo(Sensor s) {
  return kSensors[static_cast<std::size_t>(s)];
}

std::optional<Sensor> sensorFromId(std::string_view id) {
  for (const SensorInfo& s : kSensors) {
    if (s.id == id) return s.sensor;
  }
  return std::nullopt;
}

std::optional<std::uint32_t> hardwareMaskFor(std::size_t sensors) {
  if (sensors == 18) return kMask18;
  if (sensors == 22) return kMask22;
  return std::nullopt;
}

int popcount24(std::uint32_t mask) {
  return std::popcount(mask & kMaskAll);
}

std::size_t recordOrder(std::uint32_t mask, std::size_t count, std::span<Sensor> out) {
  std::size_t n = 0;
  for (std::size_t bit = 0; bit < kMaskBits && n < count && n < out.size(); ++bit) {
    if ((mask >> bit) & 1u) out[n++] = static_cast<Sensor>(bit);
  }
  return n;
}

std::array<std::uint8_t, 3> maskToBytes(std::uint32_t mask) {
  return {static_cast<std::uint8_t>(mask), static_cast<std::uint8_t>(mask >> 8),
          static_cast<std::uint8_t>(mask >> 16)};
}

std::uint32_t maskFromBytes(bytes::ByteSpan b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16);
}

std::string_view handName(Hand h) {
  return h == Hand::Left ? "left" : "right";
}

std::optional<Hand> parseHand(std::string_view text) {
  if (text == "left") return Hand::Left;
  if (text == "right") return Hand::Right;
  return std::nullopt;
}

// --- status ---------------------------------------------------------------------------

std::uint8_t encodeStatusByte(GloveStatus s) {
  return static_cast<std::uint8_t>(0x80 | (s.plugged ? 0x01 : 0) | (s.switchOn ? 0x02 : 0) |
                                   (s.lightOn ? 0x04 : 0));
}

GloveStatus decodeStatusByte(std::uint8_t b) {
  return {(b & 0x01) != 0, (b & 0x02) != 0, (b & 0x04) != 0};
}

// --- timestamp ------------------------------------------------------------------------

std::array<std::uint8_t, kTimestampBytes> encodeTimestamp(std::uint32_t count) {
  std::array<std::uint8_t, kTimestampBytes> out{};
  std::uint8_t flags = 0x80;  // §4.3 manual `1xxxDCBA`
  for (std::size_t i = 0; i < 4; ++i) {
    const auto b = static_cast<std::uint8_t>(count >> (8 * i));
    if (b == 0) {
      out[i + 1] = 0x01;  // §4.3 stand-in implied by VT's XOR
      flags = static_cast<std::uint8_t>(flags | (1u << i));
    } else {
      out[i + 1] = b;
    }
  }
  out[0] = flags;
  return out;
}

std::uint32_t decodeTimestamp(bytes::ByteSpan b, std::size_t at) {
  const std::uint8_t flags = b[at];
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::uint32_t v = (flags & (1u << i)) ? 0u : b[at + 1 + i];
    count |= v << (8 * i);
  }
  return count;
}

std::uint32_t timerCount(Instant epoch, Instant t, std::uint32_t startCount) {
  const std::int64_t ns = (t - epoch).count();
  const Int128 ticks = static_cast<Int128>(ns < 0 ? 0 : ns) * kTimerHz / 1'000'000'000LL;
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(ticks) + startCount);
}

Duration ticksToDuration(std::int64_t ticks) {
  return Duration{
      static_cast<std::int64_t>(static_cast<Int128>(ticks) * 1'000'000'000LL / kTimerHz)};
}

// --- sample period --------------------------------------------------------------------

Duration SamplePeriod::period() const {
  return Duration{periodNumeratorNs() / periodDenominator()};
}

double SamplePeriod::rateHz() const {
  return fastest() ? 0.0 : static_cast<double>(kTimerHz) / static_cast<double>(ticks());
}

std::optional<SamplePeriod> SamplePeriod::nearestTo(double hz) {
  if (!(hz > 0.0)) return std::nullopt;
  const double exact = static_cast<double>(kTimerHz) / hz;
  if (exact < 1.0 || exact > 65535.0 * 65535.0) return std::nullopt;
  const auto w2 = static_cast<std::int64_t>(std::ceil(exact / 65535.0));
  const auto w1 = static_cast<std::int64_t>(std::llround(exact / static_cast<double>(w2)));
  if (w1 < 1 || w1 > 65535) return std::nullopt;
  return SamplePeriod{static_cast<std::uint16_t>(w1), static_cast<std::uint16_t>(w2)};
}

std::array<std::uint8_t, 4> SamplePeriod::toBytes() const {
  return {static_cast<std::uint8_t>(w1 >> 8), static_cast<std::uint8_t>(w1),
          static_cast<std::uint8_t>(w2 >> 8), static_cast<std::uint8_t>(w2)};
}

SamplePeriod SamplePeriod::fromBytes(bytes::ByteSpan b, std::size_t at) {
  return {bytes::getU16BE(b, at), bytes::getU16BE(b, at + 2)};
}

Duration acquisitionTime(std::size_t sensorsPerRecord, bool filter) {
  const auto n = static_cast<std::int64_t>(sensorsPerRecord);
  return n * kDigitisePerSensor + (filter ? n * kFilterPerSensor : Duration::zero());
}

// --- baud code ----------------------------------------------------------------------------

std::optional<std::uint32_t> baudFromCode(std::uint8_t code) {
  if ((code & ~0x37u) != 0) return std::nullopt;
  static constexpr std::array<std::uint32_t, 4> kPrescale{1, 3, 4, 13};  // SCP1:0
  const std::uint32_t prescale = kPrescale[(code >> 4) & 0x03];
  const std::uint32_t shift = code & 0x07u;
  return static_cast<std::uint32_t>(kTimerHz) / (prescale << shift);
}

std::optional<std::uint8_t> codeForBaud(std::uint32_t baud) {
  // Smallest power of two first, so 28800 is 0x20 (÷4 prescaler) as in the
  // §1.1 table rather than the equivalent 0x02.
  static constexpr std::array<std::uint32_t, 4> kPrescale{1, 3, 4, 13};
  for (std::uint8_t shift = 0; shift < 8; ++shift) {
    for (std::uint8_t pre = 0; pre < 4; ++pre) {
      const auto code = static_cast<std::uint8_t>((pre << 4) | shift);
      const std::uint32_t divisor = kPrescale[pre] << shift;
      if (static_cast<std::uint32_t>(kTimerHz) % divisor == 0 &&
          static_cast<std::uint32_t>(kTimerHz) / divisor == baud) {
        return code;
      }
    }
  }
  return std::nullopt;
}

std::span<const std::uint32_t> listedBauds() {
  return kListedBauds;
}

}  // namespace director::glove
