// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove (CGIU) RS-232 protocol as data: control bytes,
///        error codes, the command table, sensor masks and index tables,
///        parameter flags, the status byte, the timestamp and the sample
///        period. Section numbers (§) refer to specs/cyberglove.md.
///
/// Everything here is role-agnostic: the host codec (codec.hpp), the host
/// session (session.hpp) and the device model (emulators/cyberglove/) all
/// read the same tables, so a rule lives in exactly one place.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "core/bytes.hpp"
#include "core/time.hpp"

namespace director::glove {

// --- §2 framing and §2.1 control characters --------------------------------

inline constexpr std::uint8_t kNul = 0x00;       ///< §2: every reply ends with NUL
inline constexpr std::uint8_t kStop = 0x03;      ///< §2.1 Ctrl-C: stop streaming, reply `03 00`
inline constexpr std::uint8_t kReinit = 0x09;    ///< §2.1 Ctrl-I: re-initialise glove information
inline constexpr std::uint8_t kReset = 0x12;     ///< §2.1 Ctrl-R: restart the CGIU firmware
inline constexpr std::uint8_t kQuery = '?';      ///< §2: `?` + letter
inline constexpr std::uint8_t kCaret = '^';      ///< §2.1 caret form (`^R`, `^I`, `^c`)
inline constexpr std::uint8_t kErrorLead = 'e';  ///< §2: `e` + code inside a reply
inline constexpr std::uint8_t kCr = 0x0D;
inline constexpr std::uint8_t kLf = 0x0A;

/// §2.1: the restart takes about 1.75 s (manual p. 45 via VISTA); the
/// `12 0D 0A 00` reply is sent only after it.
inline constexpr Duration kResetDuration = 1750ms;

/// §2 error codes (the character after `e`).
enum class ErrorCode : std::uint8_t {
  UnknownCommand = '?',   ///< `e?`
  BadNumber = 'n',        ///< `en`: bad numeric entry / too many numbers
  GloveNotPlugged = 'g',  ///< `eg`
  SamplingTooFast = 's',  ///< `es`
  SyncTooFast = 'y',      ///< `ey`: external-sync input rate too fast
};

[[nodiscard]] std::optional<ErrorCode> errorCodeFromByte(std::uint8_t b);
[[nodiscard]] std::string_view errorCodeName(ErrorCode code);

/// A set of error codes, as found in one reply or record tail (§4.5).
class ErrorSet {
 public:
  constexpr ErrorSet() = default;
  constexpr void add(ErrorCode c) { bits_ |= bit(c); }
  [[nodiscard]] constexpr bool has(ErrorCode c) const { return (bits_ & bit(c)) != 0; }
  [[nodiscard]] constexpr bool empty() const { return bits_ == 0; }
  [[nodiscard]] int count() const;
  /// The codes in the order the device model writes them: s, y, g (VT's
  /// tail checker lists `e s e g 00`, §4.5), then ?, n.
  [[nodiscard]] std::array<std::optional<ErrorCode>, 5> ordered() const;
  friend constexpr bool operator==(ErrorSet, ErrorSet) = default;

 private:
  static constexpr std::uint8_t bit(ErrorCode c) {
    switch (c) {
      case ErrorCode::SamplingTooFast:
        return 0x01;
      case ErrorCode::SyncTooFast:
        return 0x02;
      case ErrorCode::GloveNotPlugged:
        return 0x04;
      case ErrorCode::UnknownCommand:
        return 0x08;
      case ErrorCode::BadNumber:
        return 0x10;
    }
    return 0;
  }
  std::uint8_t bits_ = 0;
};

// --- §3 the command table -----------------------------------------------------

/// What follows the letter of a binary set command (§3.2, §11).
enum class ArgShape : std::uint8_t {
  None,         ///< `G`, `S` and query-only letters
  Fixed,        ///< `argBytes` bytes
  Calibration,  ///< `C`: a sub-command letter, then A: 2N bytes, O/G: index, value (§3.4)
  Actuators,    ///< `A`: a count n then n × (index, value), or 255 then 6 values (§3.2)
};

/// What a `?X` query returns between `? X` and the NUL (§3.2, §3.5).
enum class PayloadShape : std::uint8_t {
  None,           ///< not queryable
  Fixed,          ///< `replyBytes` bytes (may contain 0x00, §3.5 / §9.1)
  PerSensorPair,  ///< `?C`: N offsets then N gains
  Text,           ///< `?i`, `??`: text up to the NUL
};

enum class CommandRole : std::uint8_t {
  Poll,       ///< `G`: one record (§3.1); `?G` is the glove-OK query
  Stream,     ///< `S`: records every period (§3.1); `?S` is the sensor count
  Set,        ///< settable parameter: `X args` → `X 00`; `?X` reads it back
  QueryOnly,  ///< only `?X` exists
};

/// One row of the command table. This table drives host encoding, device
/// decoding and the tests that check every command's reply.
struct CommandSpec {
  std::uint8_t letter;  ///< the binary letter, also the letter after `?`
  std::string_view name;
  CommandRole role;
  ArgShape args;
  std::uint8_t argBytes;  ///< for ArgShape::Fixed
  bool boolean;           ///< the one argument byte must be 0 or 1
  PayloadShape reply;
  std::uint8_t replyBytes;   ///< for PayloadShape::Fixed
  std::uint8_t ascii;        ///< lower-case ASCII form (§2), 0 when none
  std::uint8_t asciiArgs;    ///< decimal arguments of the ASCII set form
  std::string_view section;  ///< where the spec defines it
};

/// The whole table, in letter order.
[[nodiscard]] std::span<const CommandSpec> commandTable();
/// The row whose binary letter is `letter` (case-sensitive: `Y` and `y` are
/// different commands, §3.2); nullptr if there is none.
[[nodiscard]] const CommandSpec* findCommand(std::uint8_t letter);
/// The row whose ASCII (lower-case) form is `letter`; nullptr if none.
[[nodiscard]] const CommandSpec* findAsciiCommand(std::uint8_t letter);

/// The number of payload bytes of `?X` on a glove sending `sensors` values,
/// or nullopt for text replies and letters that are not queryable.
[[nodiscard]] std::optional<std::size_t> queryPayloadBytes(const CommandSpec& spec,
                                                           std::size_t sensors);

// --- §5 sensors, masks and index tables ----------------------------------------

inline constexpr std::size_t kMaskBits = 24;        ///< 6 groups × 4 joints (§5)
inline constexpr std::size_t kMaxSensors = 22;      ///< bits actually populated on any glove
inline constexpr std::uint32_t kMask18 = 0x7BBB3F;  ///< §5 `CG_MASK18`, sent `3F BB 7B`
inline constexpr std::uint32_t kMask22 = 0x7FFF7F;  ///< §5 `CG_MASK22`, sent `7F FF 7F`
inline constexpr std::uint32_t kMaskAll = 0xFFFFFF;

/// A sensor named by its mask bit (§5 table; bit = 4 × group + joint).
enum class Sensor : std::uint8_t {
  ThumbRotation = 0,   ///< VT THUMB MCP; manual "rotation / TMJ"
  ThumbMcp = 1,        ///< VT THUMB PIP; manual thumb MCPJ ("MPJ", inner)
  ThumbIp = 2,         ///< VT THUMB DIP; manual thumb IPJ ("IJ", outer)
  ThumbAbduction = 3,  ///< thumb–index angle
  IndexMcp = 4,
  IndexPip = 5,
  IndexDip = 6,        ///< 22-sensor only
  IndexAbduction = 7,  ///< absolute; "not yet implemented", never populated
  MiddleMcp = 8,
  MiddlePip = 9,
  MiddleDip = 10,             ///< 22-sensor only
  MiddleIndexAbduction = 11,  ///< what application code calls "index abduction"
  RingMcp = 12,
  RingPip = 13,
  RingDip = 14,  ///< 22-sensor only
  RingMiddleAbduction = 15,
  PinkyMcp = 16,
  PinkyPip = 17,
  PinkyDip = 18,  ///< 22-sensor only
  PinkyRingAbduction = 19,
  PalmArch = 20,    ///< CARPUS 0
  WristPitch = 21,  ///< CARPUS 1, flexion/extension
  WristYaw = 22,    ///< CARPUS 2, abduction/adduction
  Unused = 23,
};

struct SensorInfo {
  Sensor sensor;
  std::string_view id;      ///< "thumb_rotation": stable identifier for files and logs
  std::string_view vtName;  ///< "THUMB MCP": the VT group/joint name
  std::string_view manual;  ///< the manual's wording (§5 table)
};

/// Indexed by mask bit, 0..23.
[[nodiscard]] std::span<const SensorInfo, kMaskBits> sensorTable();
[[nodiscard]] const SensorInfo& sensorInfo(Sensor s);
[[nodiscard]] std::optional<Sensor> sensorFromId(std::string_view id);

/// The hardware mask (`?K`) of a glove with `sensors` sensors: kMask18 or
/// kMask22; nullopt for other counts.
[[nodiscard]] std::optional<std::uint32_t> hardwareMaskFor(std::size_t sensors);
[[nodiscard]] int popcount24(std::uint32_t mask);

/// The sensors a record carries, in record order (§4.1): ascending bits of
/// `mask`, at most `count` of them. `out` must have room for 24.
/// Returns how many were written. This is the §5.1 / §5.2 index table.
std::size_t recordOrder(std::uint32_t mask, std::size_t count, std::span<Sensor> out);

/// 24-bit masks travel as 3 bytes, byte0 (bits 0–7) first (§5).
[[nodiscard]] std::array<std::uint8_t, 3> maskToBytes(std::uint32_t mask);
[[nodiscard]] std::uint32_t maskFromBytes(bytes::ByteSpan b, std::size_t at = 0);

enum class Hand : std::uint8_t { Left, Right };
[[nodiscard]] std::string_view handName(Hand h);  // "left" / "right"
[[nodiscard]] std::optional<Hand> parseHand(std::string_view text);

// --- §3.3 parameter flags and §4.4 status byte ---------------------------------

/// §3.3: the 24-bit parameter word of `P` / `?P`, byte0 first on the wire.
namespace flag {
inline constexpr std::uint32_t kPlugged = 0x000001;      ///< read-only
inline constexpr std::uint32_t kSwitch = 0x000002;       ///< `W`
inline constexpr std::uint32_t kLight = 0x000004;        ///< `L`
inline constexpr std::uint32_t kAlwaysOn = 0x000080;     ///< VT CG_ALWAYS_ON_FLAG
inline constexpr std::uint32_t kBinarySync = 0x000100;   ///< `Y`
inline constexpr std::uint32_t kAsciiSync = 0x000200;    ///< `y`
inline constexpr std::uint32_t kStatusByte = 0x000400;   ///< `U`
inline constexpr std::uint32_t kSwitchLight = 0x000800;  ///< `J`
inline constexpr std::uint32_t kFilter = 0x001000;       ///< `F`
inline constexpr std::uint32_t kTimestamp = 0x002000;    ///< `D`
inline constexpr std::uint32_t kRightHand = 0x004000;    ///< read-only
inline constexpr std::uint32_t kValid = 0x008000;        ///< read-only
inline constexpr std::uint32_t kQuantized = 0x010000;    ///< `Q`
inline constexpr std::uint32_t kCyberTouch = 0x020000;   ///< read-only
/// The bits `P` may change; the rest are read-only and ignored on write.
inline constexpr std::uint32_t kWritable = kSwitch | kLight | kBinarySync | kAsciiSync |
                                           kStatusByte | kSwitchLight | kFilter | kTimestamp |
                                           kQuantized;
}  // namespace flag

/// §4.4: what the glove-status byte (and byte0 of the flags) says.
struct GloveStatus {
  bool plugged = true;
  bool switchOn = false;
  bool lightOn = false;
  friend bool operator==(const GloveStatus&, const GloveStatus&) = default;
};

/// §4.4: 0x80 | plugged | switch << 1 | light << 2 (never 0x00).
[[nodiscard]] std::uint8_t encodeStatusByte(GloveStatus s);
[[nodiscard]] GloveStatus decodeStatusByte(std::uint8_t b);

/// §3.5 `?G`: bit0 initialised properly, bit1 plugged in; 3 = ready.
inline constexpr std::uint8_t kGloveValid = 0x01;
inline constexpr std::uint8_t kGlovePlugged = 0x02;

// --- §4.3 timestamp --------------------------------------------------------------

/// §4.3: the CGIU timer counts at 115200 Hz (one count = 8.68 µs).
inline constexpr std::int64_t kTimerHz = 115200;
inline constexpr std::size_t kTimestampBytes = 5;

/// §4.3: flag byte then the 32-bit count LSB first; a byte that would be 0
/// goes out as the stand-in 0x01 with its flag bit set. The flag byte has
/// bit 7 set (the manual's `1xxxDCBA`). With both, every known decoder (VT's
/// XOR, VISTA's set-to-zero) gets the right count.
[[nodiscard]] std::array<std::uint8_t, kTimestampBytes> encodeTimestamp(std::uint32_t count);
/// Undoes the substitution the way VISTA does (flagged byte := 0), which is
/// right for any stand-in value; accepts a flag byte with or without bit 7
/// (VISTA never saw it set, §4.3). `b` holds the 5 bytes.
[[nodiscard]] std::uint32_t decodeTimestamp(bytes::ByteSpan b, std::size_t at = 0);
/// The count a timer started at `epoch` shows at `t` (wraps at 2^32).
[[nodiscard]] std::uint32_t timerCount(Instant epoch, Instant t, std::uint32_t startCount = 0);
/// Duration of `ticks` timer counts.
[[nodiscard]] Duration ticksToDuration(std::int64_t ticks);

// --- §6.1 sample period ------------------------------------------------------------

/// §6.1: `T w1 w2`: the CGIU counts w1 down w2 times at 115200 Hz between
/// records, so the period is w1 × w2 / 115200 s. w1 or w2 = 0 means no wait
/// (LIKELY). On the wire the words are big-endian (LIKELY, §6.1; the ASCII
/// form `t w1 w2\r` avoids the question).
struct SamplePeriod {
  std::uint16_t w1 = 1152;  ///< §11 emulator default (1152, 1) = 100 Hz (real default unknown)
  std::uint16_t w2 = 1;
  friend bool operator==(const SamplePeriod&, const SamplePeriod&) = default;

  [[nodiscard]] bool fastest() const { return w1 == 0 || w2 == 0; }
  [[nodiscard]] std::int64_t ticks() const { return std::int64_t{w1} * w2; }
  /// Exact period as a rational: ticks() × 1e9 / 115200 ns.
  [[nodiscard]] std::int64_t periodNumeratorNs() const { return ticks() * 1'000'000'000LL; }
  [[nodiscard]] static constexpr std::int64_t periodDenominator() { return kTimerHz; }
  [[nodiscard]] Duration period() const;
  [[nodiscard]] double rateHz() const;  ///< 0 for fastest()
  /// The words whose rate is nearest `hz` (w2 = 1 while w1 fits 16 bits):
  /// 85 Hz → (1355, 1) = 85.018 Hz; 1 Hz → (57600, 2).
  [[nodiscard]] static std::optional<SamplePeriod> nearestTo(double hz);
  [[nodiscard]] std::array<std::uint8_t, 4> toBytes() const;  ///< big-endian words
  [[nodiscard]] static SamplePeriod fromBytes(bytes::ByteSpan b, std::size_t at = 0);
};

// --- §6.2 achievable rate model ------------------------------------------------------

/// §6.2 (PYSER's model, VISTA's filter figure): digitising takes about
/// 0.25 ms per sensor, plus 0.1256 ms per sensor with the digital filter on.
inline constexpr Duration kDigitisePerSensor = 250us;
inline constexpr Duration kFilterPerSensor = 125600ns;

[[nodiscard]] Duration acquisitionTime(std::size_t sensorsPerRecord, bool filter);

// --- §1.1 baud-divide code -----------------------------------------------------------

/// §1.1 (UNCERTAIN): decodes a `B` code with VT's / the 68HC11 SCI layout
/// (prescaler in bits 5:4 dividing by 1/3/4/13, power of two in bits 2:0),
/// which the spec judges more plausible than FREEVR's bits 4:3. Codes with
/// bits outside 0x37 are invalid (nullopt).
[[nodiscard]] std::optional<std::uint32_t> baudFromCode(std::uint8_t code);
/// The code for an exact baud in that layout, or nullopt.
[[nodiscard]] std::optional<std::uint8_t> codeForBaud(std::uint32_t baud);

/// §1 / §6.2: the rates the spec lists for a CGIU.
[[nodiscard]] std::span<const std::uint32_t> listedBauds();

}  // namespace director::glove
