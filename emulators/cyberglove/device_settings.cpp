// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated CGIU's settings and queries: every set command, the
///        `?` replies and the ASCII dialect (device.hpp, §3, §11).
#include "emulators/cyberglove/device.hpp"

#include <algorithm>

namespace director::glove {
namespace {

std::optional<bool> boolArg(ByteSpan args) {
  if (args.size() != 1 || args[0] > 1) return std::nullopt;  // §3: booleans are 0 or 1
  return args[0] == 1;
}

}  // namespace

// --- set and query -----------------------------------------------------------------------

std::optional<ErrorCode> GloveDevice::applySet(std::uint8_t letter, ByteSpan args) {
  switch (letter) {
    case 'B': {
      if (args.size() != 1 || !baudFromCode(args[0])) return ErrorCode::BadNumber;
      state_.baudCode = args[0];
      return std::nullopt;
    }
    case 'C': {
      // §3.4: `C A` offsets[N] gains[N]; `C O idx val`; `C G idx val`.
      if (args.empty()) return ErrorCode::BadNumber;
      const std::uint8_t sub = args[0];
      if (sub == 'A') {
        if (args.size() != 1 + 2 * std::size_t{config_.sensors}) return ErrorCode::BadNumber;
        std::copy_n(args.begin() + 1, config_.sensors, state_.offsets.begin());
        std::copy_n(args.begin() + 1 + config_.sensors, config_.sensors, state_.gains.begin());
        return std::nullopt;
      }
      if (sub == 'O' || sub == 'G') {
        if (args.size() != 3 || args[1] >= config_.sensors) return ErrorCode::BadNumber;
        (sub == 'O' ? state_.offsets : state_.gains)[args[1]] = args[2];
        return std::nullopt;
      }
      return ErrorCode::UnknownCommand;
    }
    case 'D':
    case 'F':
    case 'J':
    case 'L':
    case 'Q':
    case 'U':
    case 'W':
    case 'Y':
    case 'y': {
      const auto v = boolArg(args);
      if (!v) return ErrorCode::BadNumber;
      switch (letter) {
        case 'D':
          state_.timestamp = *v;
          break;
        case 'F':
          state_.filter = *v;
          break;
        case 'J':
          state_.switchLight = *v;
          break;
        case 'L':
          state_.light = *v;
          break;
        case 'Q':
          state_.quantized = *v;
          break;
        case 'U':
          state_.statusByte = *v;
          break;
        case 'W':
          state_.switchOn = *v;
          break;
        case 'Y':
          state_.binarySync = *v;
          break;
        default:
          state_.asciiSync = *v;
          break;
      }
      return std::nullopt;
    }
    case 'M':
      // §3.2: the software mask is stored as sent and ANDed with K when used.
      if (args.size() != 3) return ErrorCode::BadNumber;
      state_.mask = maskFromBytes(args);
      return std::nullopt;
    case 'N':
      // Our choice: N is 1..sensors; anything else is a bad number.
      if (args.size() != 1 || args[0] == 0 || args[0] > config_.sensors)
        return ErrorCode::BadNumber;
      state_.valuesPerRecord = args[0];
      return std::nullopt;
    case 'P': {
      // §3.3: all flags at once; read-only bits are ignored.
      if (args.size() != 3) return ErrorCode::BadNumber;
      const std::uint32_t f = maskFromBytes(args);
      state_.switchOn = f & flag::kSwitch;
      state_.light = f & flag::kLight;
      state_.binarySync = f & flag::kBinarySync;
      state_.asciiSync = f & flag::kAsciiSync;
      state_.statusByte = f & flag::kStatusByte;
      state_.switchLight = f & flag::kSwitchLight;
      state_.filter = f & flag::kFilter;
      state_.timestamp = f & flag::kTimestamp;
      state_.quantized = f & flag::kQuantized;
      return std::nullopt;
    }
    case 'T':
      // §6.1: any words; 0 means no wait.
      if (args.size() != 4) return ErrorCode::BadNumber;
      state_.period = SamplePeriod::fromBytes(args);
      return std::nullopt;
    case 'A': {
      // §3.2 CyberTouch: n × (index, value) with index 0..5, or 255 + 6 values.
      if (args.empty()) return ErrorCode::BadNumber;
      const std::uint8_t n = args[0];
      if (n == 255) {
        if (args.size() != 7) return ErrorCode::BadNumber;
        std::copy_n(args.begin() + 1, 6, state_.actuators.begin());
        return std::nullopt;
      }
      if (n > 6 || args.size() != 1 + 2 * std::size_t{n}) return ErrorCode::BadNumber;
      for (std::size_t i = 0; i < n; ++i) {
        if (args[1 + 2 * i] > 5) return ErrorCode::BadNumber;
      }
      for (std::size_t i = 0; i < n; ++i) state_.actuators[args[1 + 2 * i]] = args[2 + 2 * i];
      return std::nullopt;
    }
    default:
      return ErrorCode::UnknownCommand;
  }
}

void GloveDevice::refreshInputs(const SensorFrame& frame) {
  plugged_ = frame.plugged && !faultUnplugged_;
  if (frame.switchPressed && !lastPressed_) {
    state_.switchOn = !state_.switchOn;
    // §11: when J = 1, toggling the switch toggles the light.
    if (state_.switchLight) state_.light = !state_.light;
  }
  lastPressed_ = frame.switchPressed;
}

std::uint32_t GloveDevice::flags() {
  refreshInputs(source_->read(executor_.now()));
  // §3.3 bit layout.
  std::uint32_t f = flag::kAlwaysOn | flag::kValid;
  if (plugged_) f |= flag::kPlugged;
  if (state_.switchOn) f |= flag::kSwitch;
  if (state_.light) f |= flag::kLight;
  if (state_.binarySync) f |= flag::kBinarySync;
  if (state_.asciiSync) f |= flag::kAsciiSync;
  if (state_.statusByte) f |= flag::kStatusByte;
  if (state_.switchLight) f |= flag::kSwitchLight;
  if (state_.filter) f |= flag::kFilter;
  if (state_.timestamp) f |= flag::kTimestamp;
  if (config_.hand == Hand::Right) f |= flag::kRightHand;
  if (state_.quantized) f |= flag::kQuantized;
  if (config_.cyberTouch) f |= flag::kCyberTouch;
  return f;
}

std::optional<Bytes> GloveDevice::queryPayload(std::uint8_t letter) {
  auto one = [](bool v) { return Bytes{static_cast<std::uint8_t>(v ? 1 : 0)}; };
  auto three = [](std::uint32_t v) {
    const auto b = maskToBytes(v);
    return Bytes(b.begin(), b.end());
  };
  switch (letter) {
    case 'G': {
      // §3.5: bit0 initialised properly, bit1 plugged; §4.5: 1 when unplugged.
      refreshInputs(source_->read(executor_.now()));
      return Bytes{static_cast<std::uint8_t>(kGloveValid | (plugged_ ? kGlovePlugged : 0))};
    }
    case 'S':
      return Bytes{config_.sensors};
    case 'K':
      return three(hardwareMask_);
    case 'R':
      return one(config_.hand == Hand::Right);
    case 'V': {
      if (!config_.variants.knowsVersion) return std::nullopt;
      Bytes v;
      bytes::putU16BE(v, config_.firmwareVersion);
      bytes::putU16BE(v, config_.formatVersion);
      return v;
    }
    case 'i': {
      const std::string t = infoText();
      return Bytes(t.begin(), t.end());
    }
    case '?': {
      const std::string t = summaryText();
      return Bytes(t.begin(), t.end());
    }
    case 'B':
      return Bytes{state_.baudCode};
    case 'C': {
      Bytes v(state_.offsets.begin(), state_.offsets.begin() + config_.sensors);
      v.insert(v.end(), state_.gains.begin(), state_.gains.begin() + config_.sensors);
      return v;
    }
    case 'D':
      return one(state_.timestamp);
    case 'F':
      return one(state_.filter);
    case 'J':
      return one(state_.switchLight);
    case 'L':
      return one(state_.light);
    case 'M':
      return three(state_.mask);
    case 'N':
      return Bytes{state_.valuesPerRecord};
    case 'P':
      return three(flags());
    case 'Q':
      return one(state_.quantized);
    case 'T': {
      const auto b = state_.period.toBytes();
      return Bytes(b.begin(), b.end());
    }
    case 'U':
      return one(state_.statusByte);
    case 'W':
      refreshInputs(source_->read(executor_.now()));
      return one(state_.switchOn);
    case 'Y':
      return one(state_.binarySync);
    case 'y':
      return one(state_.asciiSync);
    case 'A':
      return Bytes(state_.actuators.begin(), state_.actuators.end());
    default:
      return std::nullopt;
  }
}

std::string GloveDevice::infoText() const {
  if (!config_.infoText.empty()) return config_.infoText;
  // §3.5: multi-line text containing "CyberGlove" (VISTA checks for it).
  return "CyberGlove Interface Unit (Director emulator)\r\n" + std::to_string(config_.sensors) +
         "-sensor " + std::string(handName(config_.hand)) + "-hand CyberGlove\r\nFirmware " +
         std::to_string(config_.firmwareVersion >> 8) + "." +
         std::to_string(config_.firmwareVersion & 0xFF) + "\r\n";
}

std::string GloveDevice::summaryText() const {
  // `??` (UNCERTAIN, §3.5): a command list, generated from the command table.
  std::string t;
  for (const CommandSpec& c : commandTable()) {
    t += static_cast<char>(c.letter);
    t += ' ';
    t += c.name;
    t += "\r\n";
  }
  return t;
}

void GloveDevice::handleAsciiLine(const std::string& line) {
  // §2 ASCII dialect (LIKELY, exact framing UNCERTAIN): the characters were
  // echoed as typed (CR as CR LF); then a set answers NUL, a query answers
  // its values in decimal + CR LF NUL, and an error `e c` NUL (PYSER reads
  // the echo first, then the error).
  const AsciiParse p = parseAsciiLine(line);
  if (p.error) {
    ++counters_.badNumbers;
    send(encodeError(*p.error));
    return;
  }
  const AsciiCommand& c = *p.command;
  const CommandSpec* spec = findAsciiCommand(c.letter);
  if (!spec || spec->role != CommandRole::Set) {
    ++counters_.unknownCommands;
    send(encodeUnknownCommand());
    return;
  }
  if (c.query) {
    if (spec->letter == 'C') {
      // FREEVR: "3 lines of 22 integers"; PYSER: indices, offsets, gains.
      Bytes out;
      for (int row = 0; row < 3; ++row) {
        std::vector<long> v;
        for (std::size_t i = 0; i < config_.sensors; ++i) {
          v.push_back(row == 0   ? static_cast<long>(i)
                      : row == 1 ? state_.offsets[i]
                                 : state_.gains[i]);
        }
        Bytes text = encodeAsciiValues(v);
        text.pop_back();  // one NUL at the very end
        out.insert(out.end(), text.begin(), text.end());
      }
      out.push_back(kNul);
      send(out);
      return;
    }
    const auto payload = queryPayload(spec->letter);
    std::vector<long> values;
    if (spec->letter == 'T') {
      values = {state_.period.w1, state_.period.w2};
    } else {
      values.assign(payload->begin(), payload->end());
    }
    send(encodeAsciiValues(values));
    return;
  }
  // A set: the decimal arguments become the binary arguments, and the same
  // rules apply.
  Bytes args;
  auto bad = [&] {
    ++counters_.badNumbers;
    send(encodeError(ErrorCode::BadNumber));
  };
  auto allBytes = [&](std::size_t from) {
    return std::all_of(c.args.begin() + static_cast<std::ptrdiff_t>(from), c.args.end(),
                       [](long v) { return v <= 255; });
  };
  switch (spec->letter) {
    case 'T':
      if (c.args.size() != 2) return bad();
      bytes::putU16BE(args, static_cast<std::uint16_t>(c.args[0]));
      bytes::putU16BE(args, static_cast<std::uint16_t>(c.args[1]));
      break;
    case 'C':
      if (c.sub == 0) {
        ++counters_.unknownCommands;
        send(encodeUnknownCommand());
        return;
      }
      if (!allBytes(0)) return bad();
      args.push_back(c.sub);
      for (long v : c.args) args.push_back(static_cast<std::uint8_t>(v));
      break;
    default:
      if (c.args.size() != spec->asciiArgs || !allBytes(0)) return bad();
      for (long v : c.args) args.push_back(static_cast<std::uint8_t>(v));
      break;
  }
  const auto error = applySet(spec->letter, args);
  if (error) {
    ++(*error == ErrorCode::UnknownCommand ? counters_.unknownCommands : counters_.badNumbers);
    send(encodeError(*error));
    return;
  }
  send(Bytes{kNul});
  if (spec->letter == 'B') {
    const std::uint32_t baud = *baudFromCode(state_.baudCode);
    baudTimer_.armAt(std::max(executor_.now(), device_.transmitIdleAt()),
                     [this, baud] { device_.setLineSettings(link::serial8N1(baud)); });
  }
}

}  // namespace director::glove
