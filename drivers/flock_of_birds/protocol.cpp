// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements protocol.hpp: The Flock of Birds RS-232 protocol as tables.
#include "drivers/flock_of_birds/protocol.hpp"

#include <algorithm>
#include <cmath>

namespace director::fob {
namespace {

// §4.2 word orders. Matrix words go column by column (§5.3): M11, M21, M31,
// M12, ... where Mrc has index (r - 1) * 3 + (c - 1).
constexpr WordField kPositionWords[] = {
    {Quantity::Position, 0, "X"}, {Quantity::Position, 1, "Y"}, {Quantity::Position, 2, "Z"}};
constexpr WordField kAngleWords[] = {{Quantity::Angle, 0, "azimuth"},
                                     {Quantity::Angle, 1, "elevation"},
                                     {Quantity::Angle, 2, "roll"}};
constexpr WordField kMatrixWords[] = {
    {Quantity::MatrixElement, 0, "M11"}, {Quantity::MatrixElement, 3, "M21"},
    {Quantity::MatrixElement, 6, "M31"}, {Quantity::MatrixElement, 1, "M12"},
    {Quantity::MatrixElement, 4, "M22"}, {Quantity::MatrixElement, 7, "M32"},
    {Quantity::MatrixElement, 2, "M13"}, {Quantity::MatrixElement, 5, "M23"},
    {Quantity::MatrixElement, 8, "M33"}};
constexpr WordField kQuaternionWords[] = {{Quantity::QuaternionElement, 0, "q0"},
                                          {Quantity::QuaternionElement, 1, "q1"},
                                          {Quantity::QuaternionElement, 2, "q2"},
                                          {Quantity::QuaternionElement, 3, "q3"}};

// Position-plus-orientation formats: the position words, then the
// orientation words, exactly as the single formats send them.
template <std::size_t N>
constexpr std::array<WordField, 3 + N> withPosition(const WordField (&orientation)[N]) {
  std::array<WordField, 3 + N> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = kPositionWords[i];
  for (std::size_t i = 0; i < N; ++i) out[3 + i] = orientation[i];
  return out;
}
constexpr auto kPositionAngleWords = withPosition(kAngleWords);
constexpr auto kPositionMatrixWords = withPosition(kMatrixWords);
constexpr auto kPositionQuaternionWords = withPosition(kQuaternionWords);

constexpr RecordLayout kLayouts[] = {
    {Format::Position, code::kPosition, "POSITION", "position", true, OrientationKind::None,
     kPositionWords},
    {Format::Angles, code::kAngles, "ANGLES", "angles", false, OrientationKind::Angles,
     kAngleWords},
    {Format::Matrix, code::kMatrix, "MATRIX", "matrix", false, OrientationKind::Matrix,
     kMatrixWords},
    {Format::PositionAngles, code::kPositionAngles, "POSITION/ANGLES", "position-angles", true,
     OrientationKind::Angles, kPositionAngleWords},
    {Format::PositionMatrix, code::kPositionMatrix, "POSITION/MATRIX", "position-matrix", true,
     OrientationKind::Matrix, kPositionMatrixWords},
    {Format::Quaternion, code::kQuaternion, "QUATERNION", "quaternion", false,
     OrientationKind::Quaternion, kQuaternionWords},
    {Format::PositionQuaternion, code::kPositionQuaternion, "POSITION/QUATERNION",
     "position-quaternion", true, OrientationKind::Quaternion, kPositionQuaternionWords},
};

constexpr CommandInfo kCommands[] = {
    {code::kStream, "STREAM", 0, ReplyKind::Record, Target::MasterInGroup},
    {code::kStreamStop, "STREAM STOP", 0, ReplyKind::None, Target::MasterInGroup},
    {code::kPoint, "POINT", 0, ReplyKind::Record, Target::MasterInGroup},
    {code::kRun, "RUN", 0, ReplyKind::None, Target::MasterOnly},
    {code::kSleep, "SLEEP", 0, ReplyKind::None, Target::MasterOnly},
    {code::kPosition, "POSITION", 0, ReplyKind::None, Target::Sensor},
    {code::kAngles, "ANGLES", 0, ReplyKind::None, Target::Sensor},
    {code::kMatrix, "MATRIX", 0, ReplyKind::None, Target::Sensor},
    {code::kPositionAngles, "POSITION/ANGLES", 0, ReplyKind::None, Target::Sensor},
    {code::kPositionMatrix, "POSITION/MATRIX", 0, ReplyKind::None, Target::Sensor},
    {code::kQuaternion, "QUATERNION", 0, ReplyKind::None, Target::Sensor},
    {code::kPositionQuaternion, "POSITION/QUATERNION", 0, ReplyKind::None, Target::Sensor},
    {code::kReportRate1, "REPORT RATE 1", 0, ReplyKind::None, Target::MasterInGroup},
    {code::kReportRate2, "REPORT RATE 2", 0, ReplyKind::None, Target::MasterInGroup},
    {code::kReportRate8, "REPORT RATE 8", 0, ReplyKind::None, Target::MasterInGroup},
    {code::kReportRate32, "REPORT RATE 32", 0, ReplyKind::None, Target::MasterInGroup},
    {code::kExamine, "EXAMINE VALUE", 1, ReplyKind::Parameter, Target::Any},
    {code::kChange, "CHANGE VALUE", 1, ReplyKind::None, Target::Any},
    {code::kHemisphere, "HEMISPHERE", 2, ReplyKind::None, Target::Sensor},
    {code::kButtonMode, "BUTTON MODE", 1, ReplyKind::None, Target::Sensor},
    {code::kButtonRead, "BUTTON READ", 0, ReplyKind::OneByte, Target::Sensor},
    {code::kAngleAlign1, "ANGLE ALIGN1", 12, ReplyKind::None, Target::Sensor},
    {code::kAngleAlign2, "ANGLE ALIGN2", 6, ReplyKind::None, Target::Sensor},
    {code::kReferenceFrame1, "REFERENCE FRAME1", 12, ReplyKind::None, Target::MasterOnly},
    {code::kReferenceFrame2, "REFERENCE FRAME2", 6, ReplyKind::None, Target::MasterOnly},
    {code::kBoresight, "BORESIGHT", 0, ReplyKind::None, Target::Sensor},
    {code::kBoresightRemove, "BORESIGHT REMOVE", 0, ReplyKind::None, Target::Sensor},
    {code::kOffset, "OFFSET", 6, ReplyKind::None, Target::Sensor},
    {code::kMetal, "METAL", 2, ReplyKind::None, Target::Sensor},
    {code::kMetalError, "METAL ERROR", 0, ReplyKind::OneByte, Target::Sensor},
    {code::kNextTransmitter, "NEXT TRANSMITTER", 1, ReplyKind::None, Target::MasterOnly},
    {code::kFbbReset, "FBB RESET", 0, ReplyKind::None, Target::MasterOnly},
    {code::kSync, "SYNC", 1, ReplyKind::Sync, Target::MasterOnly},
    {code::kXoff, "XOFF", 0, ReplyKind::None, Target::MasterOnly},
    {code::kXon, "XON", 0, ReplyKind::None, Target::MasterOnly},
};

constexpr std::optional<std::uint8_t> kRo{};
constexpr std::optional<std::uint8_t> n(std::uint8_t v) {
  return v;
}
constexpr std::array<std::uint8_t, 3> same(std::uint8_t v) {
  return {v, v, v};
}

// §6.2, with §2.3 for the target column. Param 7 follows param 6 (master:
// the flock has one measurement cycle), 24 follows REFERENCE FRAME (master),
// 29 follows REPORT RATE (master in group mode) and 28 follows METAL
// (sensor); the manual's lists do not name them.
// The last two numbers: the firmware revision that has the parameter
// (§6.2 notes). IGSTK: params 17 and up need 3.45, 18 needs 3.66, 25
// needs 3.67, 26-27 need 3.71, group mode (35) 3.33; VR Juggler and VESS:
// 19 and 21 need 3.67. Params 0-16 exist on every revision.
constexpr ParamInfo kParams[] = {
    {param::kBirdStatus, "bird status", kRo, kRo, same(2), Target::Any},
    {param::kSoftwareRevision, "software revision", kRo, kRo, same(2), Target::Any},
    {param::kCrystalSpeed, "crystal speed", kRo, kRo, same(2), Target::Any},
    {param::kPositionScaling, "position scaling", n(2), kRo, same(2), Target::Sensor},
    {param::kFilterOnOff, "filter on/off", n(2), kRo, same(2), Target::Sensor},
    {param::kAlphaMin, "DC filter ALPHA_MIN", n(14), kRo, same(14), Target::Sensor},
    {param::kMeasurementRateCount, "measurement rate count", n(2), kRo, same(2),
     Target::MasterOnly},
    {param::kMeasurementRate, "measurement rate", n(2), kRo, same(2), Target::MasterOnly},
    {param::kDataReadyOutput, "data ready output", n(1), kRo, same(1), Target::MasterOnly},
    {param::kDataReadyCharacter, "data ready character", n(1), kRo, same(1), Target::MasterOnly},
    {param::kErrorCode, "error code", kRo, kRo, same(1), Target::Any},
    {param::kErrorDetectMask, "error detect mask", n(1), kRo, same(1), Target::Any},
    {param::kDcFilterVm, "DC filter Vm", n(14), kRo, same(14), Target::Sensor},
    {param::kAlphaMax, "DC filter ALPHA_MAX", n(14), kRo, same(14), Target::Sensor},
    {param::kSuddenOutputLock, "sudden output change lock", n(1), kRo, same(1), Target::Sensor},
    {param::kSystemModelId, "system model id", kRo, kRo, same(10), Target::Any},
    {param::kExpandedErrorCode, "expanded error code", kRo, kRo, same(2), Target::MasterOnly},
    {param::kXyzReferenceFrame, "XYZ reference frame", n(1), kRo, same(1), Target::Sensor, 3, 45},
    {param::kTransmitterMode, "transmitter operation mode", n(1), kRo, same(1), Target::MasterOnly,
     3, 66},
    {param::kAddressingMode, "FBB addressing mode", kRo, n(1), same(1), Target::Any, 3, 67},
    {param::kLineFrequency, "filter line frequency", n(1), kRo, same(1), Target::Sensor, 3, 45},
    {param::kFbbAddress, "FBB address", kRo, n(1), same(1), Target::Any, 3, 67},
    {param::kHemisphere, "hemisphere", n(2), kRo, same(2), Target::Sensor, 3, 45},
    {param::kAngleAlign2, "angle align2", n(6), kRo, same(6), Target::Sensor, 3, 45},
    {param::kReferenceFrame2, "reference frame2", n(6), kRo, same(6), Target::MasterOnly, 3, 45},
    {param::kBirdSerial, "bird serial number", kRo, n(2), same(2), Target::Any, 3, 67},
    {param::kSensorSerial, "sensor serial number", kRo, n(2), same(2), Target::Any, 3, 71},
    {param::kTransmitterSerial, "transmitter serial number", kRo, n(2), same(2), Target::Any,
     3, 71},
    {param::kMetalDetection, "metal detection", n(10), kRo, same(10), Target::Sensor, 3, 45},
    // §6.2 note: the manual's "Chg 1" for param 29 is taken as a typo for 3
    // ('P', 29, one value byte), UNCERTAIN.
    {param::kReportRate, "report rate", n(1), kRo, same(1), Target::MasterInGroup, 3, 45},
    {param::kHostResponseDelay, "FBB host response delay", n(2), kRo, same(2), Target::Any, 3, 45},
    {param::kGroupMode, "group mode", n(1), kRo, same(1), Target::MasterOnly, 3, 33},
    {param::kSystemStatus, "flock system status", kRo, kRo, {14, 30, 126}, Target::MasterOnly,
     3, 45},
    {param::kAutoConfig, "FBB auto-configuration", n(1), kRo, {5, 7, 19}, Target::MasterOnly, 3, 45},
};

constexpr ErrorInfo kErrors[] = {
    {0, "No error", ErrorType::None},
    {1, "System RAM failure", ErrorType::Fatal},
    {2, "Non-volatile storage write failure", ErrorType::Fatal},
    {3, "PCB EEPROM configuration corrupt", ErrorType::Warning1},
    {4, "Transmitter configuration data corrupt or transmitter not connected", ErrorType::Warning1},
    {5, "Sensor configuration data corrupt or sensor not connected", ErrorType::Warning1},
    {6, "Invalid RS-232 command", ErrorType::Warning2},
    {7, "Not an FBB master", ErrorType::Warning2},
    {8, "No birds accessible in device list", ErrorType::Warning2},
    {9, "Bird not initialised (needs FBB auto-configuration)", ErrorType::Warning2},
    {10, "FBB receive error, intra-bird bus", ErrorType::Warning1},
    {11, "RS-232 receive overrun or framing error", ErrorType::Warning1},
    {12, "FBB receive error, FBB host bus", ErrorType::Warning1},
    {13, "No FBB command response", ErrorType::Warning1},
    {14, "Invalid FBB host command", ErrorType::Warning1},
    {15, "FBB run-time error", ErrorType::Fatal},
    {16, "Invalid CPU speed", ErrorType::Fatal},
    {17, "No (slave) data", ErrorType::Warning1},
    {18, "Illegal baud rate (DIP switch setting)", ErrorType::Warning1},
    {19, "Slave acknowledge error", ErrorType::Warning1},
    {20, "CPU overflow exception", ErrorType::Fatal},
    {21, "CPU array bounds exception", ErrorType::Fatal},
    {22, "CPU unused opcode exception", ErrorType::Fatal},
    {23, "CPU escape opcode exception", ErrorType::Fatal},
    {24, "CPU reserved interrupt 9", ErrorType::Fatal},
    {25, "CPU reserved interrupt 10", ErrorType::Fatal},
    {26, "CPU reserved interrupt 11", ErrorType::Fatal},
    {27, "CPU numeric exception", ErrorType::Fatal},
    {28, "CRT synchronisation lost", ErrorType::Warning1},
    {29, "Transmitter not accessible", ErrorType::Warning1},
    // §7: the summary says WARNING2, the detail pages WARNING1; we follow
    // the detail pages (the more specific text), UNCERTAIN.
    {30, "Extended range transmitter not attached", ErrorType::Warning1},
    {31, "CPU time overflow", ErrorType::Warning2},
    {32, "Sensor saturated at power-up", ErrorType::Warning1},
    {33, "Slave configuration error (slave has no sensor)", ErrorType::Warning1},
    {34, "ERC watchdog timer", ErrorType::Warning1},
    {35, "ERC over-temperature", ErrorType::Warning1},
};

// §5.5. HEMI_AXIS 0x00 is X, 0x06 is Y, 0x0C is Z; Z points down.
constexpr HemisphereInfo kHemispheres[] = {
    {Hemisphere::Forward, "forward", 0x00, 0x00, 0, +1},
    {Hemisphere::Aft, "aft", 0x00, 0x01, 0, -1},
    {Hemisphere::Upper, "upper", 0x0C, 0x01, 2, -1},
    {Hemisphere::Lower, "lower", 0x0C, 0x00, 2, +1},
    {Hemisphere::Left, "left", 0x06, 0x01, 1, -1},
    {Hemisphere::Right, "right", 0x06, 0x00, 1, +1},
};

// §1.3 normal mode, switches 1 2 3 read as a 3-bit number (switch 1 = MSB).
constexpr std::uint32_t kNormalBauds[8] = {0, 2400, 4800, 9600, 19200, 38400, 57600, 115200};
// §1.3 expanded mode, switches 1 2 as a 2-bit number (switch 1 = MSB).
constexpr std::uint32_t kExpandedBauds[4] = {9600, 19200, 38400, 115200};

}  // namespace

std::string_view addressingModeName(AddressingMode m) {
  switch (m) {
    case AddressingMode::Normal:
      return "normal";
    case AddressingMode::Expanded:
      return "expanded";
    case AddressingMode::SuperExpanded:
      return "super-expanded";
  }
  return "?";
}

DipDecoded decodeDipSwitches(AddressingMode mode, DipSwitches dip) {
  DipDecoded out;
  out.testMode = dip.on(8);
  auto bitsOf = [&](int first, int last) {  // first switch is the MSB
    int v = 0;
    for (int s = first; s <= last; ++s) v = (v << 1) | (dip.on(s) ? 1 : 0);
    return v;
  };
  switch (mode) {
    case AddressingMode::Normal:
      out.baud = kNormalBauds[bitsOf(1, 3)];
      out.address = bitsOf(4, 7);  // switch 4 is the MSB
      break;
    case AddressingMode::Expanded:
      out.baud = kExpandedBauds[bitsOf(1, 2)];
      out.address = bitsOf(3, 7);
      break;
    case AddressingMode::SuperExpanded:
      out.baud = 115200;                                                           // fixed
      for (int s = 1; s <= 7; ++s) out.address |= (dip.on(s) ? 1 : 0) << (s - 1);  // switch 1 = LSB
      break;
  }
  return out;
}

std::optional<DipSwitches> encodeDipSwitches(AddressingMode mode, std::uint32_t baud, int address) {
  if (address < 0 || address > maxUnitAddress(mode)) return std::nullopt;
  auto setBits = [](std::uint8_t& bits, int first, int last, int value) {
    for (int s = last; s >= first; --s, value >>= 1) {
      if (value & 1) bits |= static_cast<std::uint8_t>(1U << (s - 1));
    }
  };
  DipSwitches dip;
  switch (mode) {
    case AddressingMode::Normal: {
      const auto* it = std::find(std::begin(kNormalBauds) + 1, std::end(kNormalBauds), baud);
      if (it == std::end(kNormalBauds)) return std::nullopt;
      setBits(dip.bits, 1, 3, static_cast<int>(it - std::begin(kNormalBauds)));
      setBits(dip.bits, 4, 7, address);
      break;
    }
    case AddressingMode::Expanded: {
      const auto* it = std::find(std::begin(kExpandedBauds), std::end(kExpandedBauds), baud);
      if (it == std::end(kExpandedBauds)) return std::nullopt;
      setBits(dip.bits, 1, 2, static_cast<int>(it - std::begin(kExpandedBauds)));
      setBits(dip.bits, 3, 7, address);
      break;
    }
    case AddressingMode::SuperExpanded:
      if (baud != 115200) return std::nullopt;
      dip.bits = static_cast<std::uint8_t>(address & 0x7F);
      break;
  }
  return dip;
}

std::span<const RecordLayout> recordLayouts() {
  return kLayouts;
}

const RecordLayout& layoutOf(Format format) {
  for (const RecordLayout& l : kLayouts) {
    if (l.format == format) return l;
  }
  return kLayouts[3];  // unreachable for a valid enumerator
}

const RecordLayout* layoutForCommand(std::uint8_t command) {
  for (const RecordLayout& l : kLayouts) {
    if (l.command == command) return &l;
  }
  return nullptr;
}

const RecordLayout* layoutForCode(std::uint8_t statusCode) {
  for (const RecordLayout& l : kLayouts) {
    if (static_cast<std::uint8_t>(l.format) == statusCode) return &l;
  }
  return nullptr;
}

std::optional<Format> parseFormat(std::string_view key) {
  for (const RecordLayout& l : kLayouts) {
    if (l.key == key || l.name == key) return l.format;
  }
  return std::nullopt;
}

std::span<const CommandInfo> commands() {
  return kCommands;
}

const CommandInfo* commandInfo(std::uint8_t c) {
  for (const CommandInfo& info : kCommands) {
    if (info.code == c) return &info;
  }
  return nullptr;
}

std::optional<std::uint8_t> reportRateCommand(int divisor) {
  switch (divisor) {
    case 1:
      return code::kReportRate1;
    case 2:
      return code::kReportRate2;
    case 8:
      return code::kReportRate8;
    case 32:
      return code::kReportRate32;
    default:
      return std::nullopt;
  }
}

std::optional<int> reportRateDivisor(std::uint8_t command) {
  switch (command) {
    case code::kReportRate1:
      return 1;
    case code::kReportRate2:
      return 2;
    case code::kReportRate8:
      return 8;
    case code::kReportRate32:
      return 32;
    default:
      return std::nullopt;
  }
}

std::size_t ParamInfo::replyLength(AddressingMode mode) const {
  switch (mode) {
    case AddressingMode::Normal:
      return examineBytes[0];
    case AddressingMode::Expanded:
      return examineBytes[1];
    case AddressingMode::SuperExpanded:
      return examineBytes[2];
  }
  return examineBytes[0];
}

std::span<const ParamInfo> parameters() {
  return kParams;
}

const ParamInfo* paramInfo(std::uint8_t number) {
  for (const ParamInfo& p : kParams) {
    if (p.number == number) return &p;
  }
  return nullptr;
}

std::string describeBirdStatus(std::uint16_t w) {
  std::string s;
  auto add = [&](std::string_view part) {
    if (!s.empty()) s += ", ";
    s += part;
  };
  add((w & status::kMaster) ? "master" : "slave");
  if (w & status::kInitialised) add("initialised");
  if (w & status::kError) add("error detected");
  add((w & status::kRunning) ? "running" : "not running");
  if (w & status::kHostSync) add("host sync");
  if (w & status::kExpandedAddressing) add("expanded addressing");
  if (w & status::kCrtSync) add("CRT sync");
  if (w & status::kFactoryTest) add("factory test");
  if (w & status::kXoff) add("XOFF");
  if (w & status::kSleep) add("sleep");
  const auto fmt = static_cast<std::uint8_t>((w & status::kFormatMask) >> status::kFormatShift);
  const RecordLayout* layout = layoutForCode(fmt);
  add(layout ? layout->name : "format ?");
  add((w & status::kStream) ? "STREAM" : "POINT");
  return s;
}

std::string describeSystemStatus(std::uint8_t b) {
  if (b == 0) return "absent";
  std::string s;
  auto add = [&](std::string_view part) {
    if (!s.empty()) s += ' ';
    s += part;
  };
  if (b & system_status::kAccessible) add("accessible");
  if (b & system_status::kRunning) add("running");
  if (b & system_status::kHasSensor) add("sensor");
  if (b & system_status::kErt) add("ERT");
  for (int t = 0; t < 4; ++t) {
    if (b & (1U << t)) add("xmtr" + std::to_string(t));
  }
  return s;
}

double measurementRateHz(std::uint32_t count, std::uint32_t crystalMHz) {
  const auto numerator = measurementPeriodNumeratorNs(count, crystalMHz);
  return 1e9 * static_cast<double>(crystalMHz) / static_cast<double>(numerator);
}

std::uint16_t measurementCountFor(double hz, std::uint32_t crystalMHz) {
  const double periodNs = 1e9 / hz;
  const double count = (periodNs - 300000.0) * crystalMHz / 32000.0;
  return static_cast<std::uint16_t>(std::clamp(std::llround(count), 1LL, 65535LL));
}

std::span<const HemisphereInfo> hemispheres() {
  return kHemispheres;
}

const HemisphereInfo& hemisphereInfo(Hemisphere h) {
  for (const HemisphereInfo& info : kHemispheres) {
    if (info.hemisphere == h) return info;
  }
  return kHemispheres[0];
}

const HemisphereInfo* hemisphereFromBytes(std::uint8_t axis, std::uint8_t sign) {
  for (const HemisphereInfo& info : kHemispheres) {
    if (info.axis == axis && info.sign == sign) return &info;
  }
  return nullptr;
}

std::optional<Hemisphere> parseHemisphere(std::string_view name) {
  for (const HemisphereInfo& info : kHemispheres) {
    if (info.name == name) return info.hemisphere;
  }
  if (name == "rear") return Hemisphere::Aft;
  return std::nullopt;
}

std::span<const ErrorInfo> errorCodes() {
  return kErrors;
}

const ErrorInfo* errorInfo(std::uint8_t c) {
  for (const ErrorInfo& e : kErrors) {
    if (e.code == c) return &e;
  }
  return nullptr;
}

std::string_view errorTypeName(ErrorType type) {
  switch (type) {
    case ErrorType::None:
      return "none";
    case ErrorType::Fatal:
      return "FATAL";
    case ErrorType::Warning1:
      return "WARNING1";
    case ErrorType::Warning2:
      return "WARNING2";
  }
  return "?";
}

std::string describeError(std::uint8_t c, std::optional<std::uint8_t> extra) {
  std::string s = "error " + std::to_string(c) + ": ";
  if (const ErrorInfo* e = errorInfo(c)) {
    s += e->meaning;
    if (e->type != ErrorType::None) {
      s += " (";
      s += errorTypeName(e->type);
      s += ')';
    }
  } else {
    s += "unknown error code";
  }
  if (extra && *extra != 0) {
    s += c == error::kNoFbbResponse ? ", slave address " : ", extra ";
    s += std::to_string(*extra);
  }
  return s;
}

}  // namespace director::fob
