// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock of Birds RS-232 protocol as tables: output formats and
///        their record layouts, commands, CHANGE/EXAMINE parameters, error
///        codes, hemispheres, addressing modes and DIP switches.
///
/// Source: ../shared/specs/flock_of_birds.md (section numbers below are its
/// sections). Every encoder, decoder, device model and test in Director
/// reads these tables; no other file repeats a byte value, a length or a
/// scale factor.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace director::fob {

// --- §1.3 / §2.2 addressing ---------------------------------------------------

/// FBB addressing mode; the values are what EXAMINE 19 returns (§6.2).
enum class AddressingMode : std::uint8_t { Normal = 0, Expanded = 1, SuperExpanded = 3 };

/// Highest unit address (14 / 30 / 126); the next one is the broadcast
/// address, which is never a unit (§1.3).
[[nodiscard]] constexpr int maxUnitAddress(AddressingMode m) {
  return m == AddressingMode::Normal ? 14 : m == AddressingMode::Expanded ? 30 : 126;
}
[[nodiscard]] constexpr int broadcastAddress(AddressingMode m) {
  return maxUnitAddress(m) + 1;
}
[[nodiscard]] std::string_view addressingModeName(AddressingMode m);

// --- §1.3 DIP switches ----------------------------------------------------------

/// The eight DIP switches of one unit; bit i is switch i + 1, 1 = ON (down).
struct DipSwitches {
  std::uint8_t bits = 0;
  [[nodiscard]] bool on(int switchNumber) const { return (bits >> (switchNumber - 1)) & 1U; }
};

struct DipDecoded {
  std::uint32_t baud = 0;  ///< 0: the illegal setting (error 18, §7)
  int address = 0;
  bool testMode = false;  ///< switch 8 ON
};

/// §1.3: the baud and FBB address a unit reads from its switches.
[[nodiscard]] DipDecoded decodeDipSwitches(AddressingMode mode, DipSwitches dip);
/// The switch setting for `baud` and `address` (FLY mode); nullopt if the
/// mode cannot select that baud or address.
[[nodiscard]] std::optional<DipSwitches> encodeDipSwitches(AddressingMode mode, std::uint32_t baud,
                                                           int address);

// --- §4.2 output formats and §4.2/§5 record layouts ----------------------------

/// Output format; the value is the status format code of param 0 B4..B1.
enum class Format : std::uint8_t {
  Position = 1,
  Angles = 2,
  Matrix = 3,
  PositionAngles = 4,
  PositionMatrix = 5,
  Quaternion = 7,
  PositionQuaternion = 8,
};

/// What one 16-bit word of a record measures, and so how it is scaled (§5).
enum class Quantity : std::uint8_t {
  Position,           ///< inches = w * FS / 32768 (§5.1)
  Angle,              ///< degrees = w * 180 / 32768 (§5.2)
  MatrixElement,      ///< w / 32768 (§5.3)
  QuaternionElement,  ///< w / 32768 (§5.4)
};

/// One word of a record: its quantity and which element of that quantity.
/// For Position and Angle the index is 0..2 (X Y Z; azimuth elevation
/// roll); for MatrixElement it is row * 3 + column of M (§5.3: row i of M
/// is sensor axis i in transmitter axes); for QuaternionElement 0..3
/// (q0 is the scalar).
struct WordField {
  Quantity quantity;
  std::uint8_t index;
  std::string_view name;
};

enum class OrientationKind : std::uint8_t { None, Angles, Matrix, Quaternion };

/// One output format's record: the words in transmission order (§4.2).
struct RecordLayout {
  Format format;
  std::uint8_t command;   ///< the format command byte, 0x55 + code (§4.2)
  std::string_view name;  ///< the manual's name, "POSITION/ANGLES"
  std::string_view key;   ///< for command lines and files, "position-angles"
  bool hasPosition;       ///< the first three words are X, Y, Z
  OrientationKind orientation;
  std::span<const WordField> fields;

  [[nodiscard]] std::size_t words() const { return fields.size(); }
  [[nodiscard]] std::size_t dataBytes() const { return 2 * fields.size(); }
};

/// Words in the longest record (POSITION/MATRIX).
inline constexpr std::size_t kMaxRecordWords = 12;

/// The seven formats in status-code order (§4.2; code 6 is factory-only).
[[nodiscard]] std::span<const RecordLayout> recordLayouts();
[[nodiscard]] const RecordLayout& layoutOf(Format format);
[[nodiscard]] const RecordLayout* layoutForCommand(std::uint8_t command);
[[nodiscard]] const RecordLayout* layoutForCode(std::uint8_t statusCode);
[[nodiscard]] std::optional<Format> parseFormat(std::string_view key);

/// A record as it appears on the line: the format plus the trailing bytes
/// of §4.3 in their order (data, button, metal, group address).
struct RecordShape {
  Format format = Format::PositionAngles;
  bool button = false;        ///< BUTTON MODE 1 (§4.3 item 1)
  bool metal = false;         ///< METAL flag >= 1 (§4.3 item 2)
  bool groupAddress = false;  ///< GROUP MODE 1 (§4.3 item 3, §4.4)

  friend bool operator==(const RecordShape&, const RecordShape&) = default;
  [[nodiscard]] const RecordLayout& layout() const { return layoutOf(format); }
  [[nodiscard]] std::size_t length() const {
    return layout().dataBytes() + (button ? 1 : 0) + (metal ? 1 : 0) + (groupAddress ? 1 : 0);
  }
};

/// Longest possible record: POSITION/MATRIX with all three trailing bytes.
inline constexpr std::size_t kMaxRecordBytes = 2 * kMaxRecordWords + 3;

// --- §5 scaling ---------------------------------------------------------------

/// §5.1: position full scale in inches.
inline constexpr double kFullScaleStandardIn = 36.0;
inline constexpr double kFullScaleStandard72In = 72.0;
inline constexpr double kFullScaleErtIn = 144.0;
inline constexpr double kWordScale = 32768.0;  ///< §9 pitfall 7: 32768, never 32767
inline constexpr double kCmPerInch = 2.54;

/// The size of one unit of word `w` for this quantity: inches, degrees, or
/// a pure number.
[[nodiscard]] constexpr double unitsPerCount(Quantity q, double positionFullScaleIn) {
  switch (q) {
    case Quantity::Position:
      return positionFullScaleIn / kWordScale;
    case Quantity::Angle:
      return 180.0 / kWordScale;
    case Quantity::MatrixElement:
    case Quantity::QuaternionElement:
      return 1.0 / kWordScale;
  }
  return 0.0;
}

// --- §4.3 button byte -----------------------------------------------------------

/// §4.3: the button byte's only values.
inline constexpr std::array<std::uint8_t, 4> kButtonValues{0x00, 0x10, 0x30, 0x70};
[[nodiscard]] constexpr bool isButtonValue(std::uint8_t b) {
  return b == 0x00 || b == 0x10 || b == 0x30 || b == 0x70;
}

// --- §3 commands -----------------------------------------------------------------

/// Command bytes (§3).
namespace code {
inline constexpr std::uint8_t kStream = 0x40;
inline constexpr std::uint8_t kStreamStop = 0x3F;
inline constexpr std::uint8_t kPoint = 0x42;
inline constexpr std::uint8_t kRun = 0x46;
inline constexpr std::uint8_t kSleep = 0x47;
inline constexpr std::uint8_t kPosition = 0x56;
inline constexpr std::uint8_t kAngles = 0x57;
inline constexpr std::uint8_t kMatrix = 0x58;
inline constexpr std::uint8_t kPositionAngles = 0x59;
inline constexpr std::uint8_t kPositionMatrix = 0x5A;
inline constexpr std::uint8_t kFactoryFormat = 0x5B;
inline constexpr std::uint8_t kQuaternion = 0x5C;
inline constexpr std::uint8_t kPositionQuaternion = 0x5D;
inline constexpr std::uint8_t kReportRate1 = 0x51;
inline constexpr std::uint8_t kReportRate2 = 0x52;
inline constexpr std::uint8_t kReportRate8 = 0x53;
inline constexpr std::uint8_t kReportRate32 = 0x54;
inline constexpr std::uint8_t kExamine = 0x4F;
inline constexpr std::uint8_t kChange = 0x50;
inline constexpr std::uint8_t kHemisphere = 0x4C;
inline constexpr std::uint8_t kButtonMode = 0x4D;
inline constexpr std::uint8_t kButtonRead = 0x4E;
inline constexpr std::uint8_t kAngleAlign1 = 0x4A;
inline constexpr std::uint8_t kAngleAlign2 = 0x71;
inline constexpr std::uint8_t kReferenceFrame1 = 0x48;
inline constexpr std::uint8_t kReferenceFrame2 = 0x72;
inline constexpr std::uint8_t kBoresight = 0x75;
inline constexpr std::uint8_t kBoresightRemove = 0x76;
inline constexpr std::uint8_t kOffset = 0x4B;
inline constexpr std::uint8_t kMetal = 0x73;
inline constexpr std::uint8_t kMetalError = 0x74;
inline constexpr std::uint8_t kNextTransmitter = 0x30;
inline constexpr std::uint8_t kFbbReset = 0x2F;
inline constexpr std::uint8_t kSync = 0x41;
inline constexpr std::uint8_t kXoff = 0x13;
inline constexpr std::uint8_t kXon = 0x11;
inline constexpr std::uint8_t kFactoryTest = 0x7A;
}  // namespace code

/// What a command sends back (§3 "Reply").
enum class ReplyKind : std::uint8_t {
  None,
  Record,     ///< one record, or one record per running sensor in group mode
  OneByte,    ///< BUTTON READ, METAL ERROR
  Parameter,  ///< EXAMINE VALUE: the parameter's fixed length (§6.2)
  Sync,       ///< SYNC: 4 bytes only for type 255
};

/// §2.3: which unit takes a command.
enum class Target : std::uint8_t {
  Any,            ///< every unit answers for itself
  MasterOnly,     ///< error 7 when sent to a slave
  Sensor,         ///< per sensor: prefix each bird (§2.2)
  MasterInGroup,  ///< master only while group mode is on (POINT, STREAM, ...)
};

struct CommandInfo {
  std::uint8_t code;
  std::string_view name;
  std::uint8_t dataBytes;  ///< fixed data length; CHANGE VALUE adds its parameter's (§6.2)
  ReplyKind reply;
  Target target;
};

/// Every defined command of §3 (the prefixes of §2.2 are not commands).
/// FACTORY TEST `z` and the factory format `[` are not listed: a device
/// treats them as undefined (error 6), since the manual says "do not use"
/// and gives no data length.
[[nodiscard]] std::span<const CommandInfo> commands();
[[nodiscard]] const CommandInfo* commandInfo(std::uint8_t code);

/// §3 report-rate commands and their divisors (param 29 takes 1..127).
[[nodiscard]] std::optional<std::uint8_t> reportRateCommand(int divisor);
[[nodiscard]] std::optional<int> reportRateDivisor(std::uint8_t command);

// --- §6.2 parameters ----------------------------------------------------------------

namespace param {
inline constexpr std::uint8_t kBirdStatus = 0;
inline constexpr std::uint8_t kSoftwareRevision = 1;
inline constexpr std::uint8_t kCrystalSpeed = 2;
inline constexpr std::uint8_t kPositionScaling = 3;
inline constexpr std::uint8_t kFilterOnOff = 4;
inline constexpr std::uint8_t kAlphaMin = 5;
inline constexpr std::uint8_t kMeasurementRateCount = 6;
inline constexpr std::uint8_t kMeasurementRate = 7;
inline constexpr std::uint8_t kDataReadyOutput = 8;
inline constexpr std::uint8_t kDataReadyCharacter = 9;
inline constexpr std::uint8_t kErrorCode = 10;
inline constexpr std::uint8_t kErrorDetectMask = 11;
inline constexpr std::uint8_t kDcFilterVm = 12;
inline constexpr std::uint8_t kAlphaMax = 13;
inline constexpr std::uint8_t kSuddenOutputLock = 14;
inline constexpr std::uint8_t kSystemModelId = 15;
inline constexpr std::uint8_t kExpandedErrorCode = 16;
inline constexpr std::uint8_t kXyzReferenceFrame = 17;
inline constexpr std::uint8_t kTransmitterMode = 18;
inline constexpr std::uint8_t kAddressingMode = 19;
inline constexpr std::uint8_t kLineFrequency = 20;
inline constexpr std::uint8_t kFbbAddress = 21;
inline constexpr std::uint8_t kHemisphere = 22;
inline constexpr std::uint8_t kAngleAlign2 = 23;
inline constexpr std::uint8_t kReferenceFrame2 = 24;
inline constexpr std::uint8_t kBirdSerial = 25;
inline constexpr std::uint8_t kSensorSerial = 26;
inline constexpr std::uint8_t kTransmitterSerial = 27;
inline constexpr std::uint8_t kMetalDetection = 28;
inline constexpr std::uint8_t kReportRate = 29;
inline constexpr std::uint8_t kHostResponseDelay = 32;
inline constexpr std::uint8_t kGroupMode = 35;
inline constexpr std::uint8_t kSystemStatus = 36;
inline constexpr std::uint8_t kAutoConfig = 50;
}  // namespace param

struct ParamInfo {
  std::uint8_t number;
  std::string_view name;
  /// Data bytes after 'P' and the parameter number (the manual's "Chg"
  /// minus 2); nullopt for a read-only parameter.
  std::optional<std::uint8_t> changeData;
  /// For read-only parameters the 1996 CBIRD code nevertheless changes
  /// (§6.2 notes): how many data bytes it sends, so a device can skip them.
  std::optional<std::uint8_t> cbirdChangeData;
  /// EXAMINE reply length in normal, expanded and super-expanded addressing
  /// (differs only for params 36 and 50, §9 pitfall 5).
  std::array<std::uint8_t, 3> examineBytes;
  Target target;
  /// The firmware revision that has the parameter (§6.2 notes: IGSTK, VR
  /// Juggler, VESS); 0.0 for every revision. Host and emulator both read it.
  std::uint8_t sinceMajor = 0;
  std::uint8_t sinceMinor = 0;

  [[nodiscard]] std::size_t replyLength(AddressingMode mode) const;
  /// The parameter exists on firmware `major`.`minor` (param 1's reply).
  [[nodiscard]] bool availableOn(int major, int minor) const {
    return major > sinceMajor || (major == sinceMajor && minor >= sinceMinor);
  }
};

/// The whole parameter table of §6.2, in parameter order.
[[nodiscard]] std::span<const ParamInfo> parameters();
[[nodiscard]] const ParamInfo* paramInfo(std::uint8_t number);

/// §6.3 bird status word (param 0) bits.
namespace status {
inline constexpr std::uint16_t kMaster = 1U << 15;
inline constexpr std::uint16_t kInitialised = 1U << 14;
inline constexpr std::uint16_t kError = 1U << 13;
inline constexpr std::uint16_t kRunning = 1U << 12;
inline constexpr std::uint16_t kHostSync = 1U << 11;
inline constexpr std::uint16_t kExpandedAddressing = 1U << 10;
inline constexpr std::uint16_t kCrtSync = 1U << 9;
inline constexpr std::uint16_t kNoSync = 1U << 8;
inline constexpr std::uint16_t kFactoryTest = 1U << 7;
inline constexpr std::uint16_t kXoff = 1U << 6;
inline constexpr std::uint16_t kSleep = 1U << 5;
inline constexpr std::uint16_t kFormatMask = 0x1E;  ///< B4..B1: format code
inline constexpr int kFormatShift = 1;
inline constexpr std::uint16_t kStream = 1U << 0;
}  // namespace status

/// §6.3 flock system status (param 36), one byte per address.
namespace system_status {
inline constexpr std::uint8_t kAccessible = 1U << 7;
inline constexpr std::uint8_t kRunning = 1U << 6;
inline constexpr std::uint8_t kHasSensor = 1U << 5;
inline constexpr std::uint8_t kErt = 1U << 4;
inline constexpr std::uint8_t kTransmitterMask =
    0x0F;  ///< bit n: ERT #n (or the standard transmitter, n = 0)
}  // namespace system_status

/// "running, master, POSITION/ANGLES, POINT" for a status word.
[[nodiscard]] std::string describeBirdStatus(std::uint16_t word);
/// "accessible running sensor xmtr0" for a param 36 byte.
[[nodiscard]] std::string describeSystemStatus(std::uint8_t byte);

// --- §6.3 measurement rate --------------------------------------------------------

/// §6.3: one measurement cycle for XMTR_TIME_CNT `count` on a `crystalMHz`
/// crystal, as an exact rational: period = numerator / crystalMHz ns,
/// numerator = 32000 * count + 300000 * crystalMHz
/// (Hz = 1000 / (4 * count * 8 / MHz / 1000 + 0.3)).
[[nodiscard]] constexpr std::int64_t measurementPeriodNumeratorNs(std::uint32_t count,
                                                                  std::uint32_t crystalMHz) {
  return 32000LL * count + 300000LL * crystalMHz;
}
[[nodiscard]] double measurementRateHz(std::uint32_t count, std::uint32_t crystalMHz);
/// The count whose rate is nearest `hz`, clamped to 1..65535.
[[nodiscard]] std::uint16_t measurementCountFor(double hz, std::uint32_t crystalMHz);

/// §6.3: the measurement-rate range a device accepts through CHANGE 6/7
/// (manual: 20..144 Hz).
inline constexpr double kMinMeasurementRateHz = 20.0;
inline constexpr double kMaxMeasurementRateHz = 144.0;

// --- §5.5 hemispheres -----------------------------------------------------------

enum class Hemisphere : std::uint8_t { Forward, Aft, Upper, Lower, Left, Right };

struct HemisphereInfo {
  Hemisphere hemisphere;
  std::string_view name;  ///< "forward"
  std::uint8_t axis;      ///< HEMI_AXIS
  std::uint8_t sign;      ///< HEMI_SIGN
  int coordinate;         ///< 0 X, 1 Y, 2 Z: the axis whose sign is forced
  int forcedSign;         ///< +1 or -1
};

[[nodiscard]] std::span<const HemisphereInfo> hemispheres();
[[nodiscard]] const HemisphereInfo& hemisphereInfo(Hemisphere h);
[[nodiscard]] const HemisphereInfo* hemisphereFromBytes(std::uint8_t axis, std::uint8_t sign);
[[nodiscard]] std::optional<Hemisphere> parseHemisphere(std::string_view name);

// --- §7 error codes ---------------------------------------------------------------

enum class ErrorType : std::uint8_t { None, Fatal, Warning1, Warning2 };

struct ErrorInfo {
  std::uint8_t code;
  std::string_view meaning;
  ErrorType type;
};

/// Codes 0..35 (§7); 20..27 are listed one by one.
[[nodiscard]] std::span<const ErrorInfo> errorCodes();
[[nodiscard]] const ErrorInfo* errorInfo(std::uint8_t code);
[[nodiscard]] std::string_view errorTypeName(ErrorType type);
/// "error 6: Invalid RS-232 command (WARNING2)"; `extra` is the second
/// byte of EXAMINE 16 (for error 13, the slave address).
[[nodiscard]] std::string describeError(std::uint8_t code, std::optional<std::uint8_t> extra = {});

namespace error {
inline constexpr std::uint8_t kNone = 0;
inline constexpr std::uint8_t kInvalidCommand = 6;
inline constexpr std::uint8_t kNotMaster = 7;
inline constexpr std::uint8_t kNoBirdsAccessible = 8;
inline constexpr std::uint8_t kNotInitialised = 9;
inline constexpr std::uint8_t kRs232Overrun = 11;
inline constexpr std::uint8_t kNoFbbResponse = 13;
inline constexpr std::uint8_t kIllegalBaud = 18;
inline constexpr std::uint8_t kTransmitterNotAccessible = 29;
inline constexpr std::uint8_t kSensorSaturated = 32;
}  // namespace error

// --- model ids (§6.2 param 15) -------------------------------------------------------

inline constexpr std::string_view kModelBird = "6DFOB     ";
inline constexpr std::string_view kModelErc = "6DERC     ";

}  // namespace director::fob
