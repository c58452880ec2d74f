// SPDX-License-Identifier: MIT
#include "emulators/cyberglove/device.hpp"

#include "emulators/cyberglove/faults.hpp"

#include <algorithm>

namespace director::glove {
namespace {

constexpr std::size_t kSampledAtLimit = 4096;

std::optional<bool> boolArg(ByteSpan args) {
  if (args.size() != 1 || args[0] > 1) return std::nullopt;  // §3: booleans are 0 or 1
  return args[0] == 1;
}

}  // namespace

GloveDevice::GloveDevice(Executor& executor, link::DeviceEnd& device, SensorSource& source,
                         DeviceConfig config)
    : executor_(executor),
      device_(device),
      source_(&source),
      config_(std::move(config)),
      hardwareMask_(0),
      decoder_(config_.sensors),
      rng_(config_.seed),
      acquireTimer_(executor),
      sendTimer_(executor),
      pollTimer_(executor),
      restartTimer_(executor),
      baudTimer_(executor),
      replugTimer_(executor) {
  if (!hardwareMaskFor(config_.sensors)) config_.sensors = 18;  // only 18 and 22 exist (§5)
  hardwareMask_ = *hardwareMaskFor(config_.sensors);
  decoder_.setSensorCount(config_.sensors);
  lastValues_.fill(1);  // §4.5: an unplugged glove that never sent anything sends 1s
  device_.setLineSettings(link::serial8N1(config_.baud));
  device_.onReceive([this](std::span<const std::uint8_t> data, Instant at) { receive(data, at); });
  powerUpState();
  epoch_ = executor_.now();
}

GloveDevice::~GloveDevice() {
  device_.onReceive({});
}

void GloveDevice::powerUpState() {
  // §11 state with defaults.
  state_ = DeviceState{};
  state_.mask = hardwareMask_;
  state_.valuesPerRecord = config_.sensors;
  state_.period = config_.powerUpPeriod;
  state_.baudCode = codeForBaud(config_.baud).value_or(0);
  // §3.4 "factory" analogue settings: nothing documents them; mid-scale.
  state_.offsets.fill(0x80);
  state_.gains.fill(0x80);
}

RecordFormat GloveDevice::recordFormat() const {
  // §4.1: N = min(N setting, set bits of M AND K).
  const int available = popcount24(state_.mask & hardwareMask_);
  return {static_cast<std::uint8_t>(std::min<int>(state_.valuesPerRecord, available)),
          state_.timestamp, state_.statusByte};
}

Duration GloveDevice::recordCycle(bool withTooFastTail) const {
  const RecordFormat f = recordFormat();
  ErrorSet tail;
  if (withTooFastTail) tail.add(ErrorCode::SamplingTooFast);
  const auto bytes = static_cast<std::int64_t>(recordLength(f, tail));
  return acquisitionTime(f.sensors, state_.filter) +
         (device_.lineSettings().charactersEnd(kTimeZero, bytes) - kTimeZero);
}

// --- input -------------------------------------------------------------------------------

void GloveDevice::receive(std::span<const std::uint8_t> data, Instant at) {
  // Commands act at the instant their last byte arrived (as the link says),
  // not when the executor got round to this task.
  commandAt_ = std::min(at, executor_.now());
  for (std::uint8_t b : data) {
    if (restarting_ || executor_.now() < silentUntil_) {
      ++counters_.bytesIgnored;
      continue;
    }
    if (streaming_) {
      // §2 / §9.4 (LIBGLOVE): while streaming only Ctrl-C (or the caret
      // form `^c`, §2.1) is acted on; everything else is ignored.
      if (b == kStop) {
        ++counters_.commands;
        stopStream();
        if (config_.variants.stopReply) send(encodeControlReply(kStop));
      } else if (caretPending_ && (b == 'c' || b == 'C')) {
        ++counters_.commands;
        stopStream();
        send(encodeCaretReply(b));
      } else {
        ++counters_.bytesIgnored;
      }
      caretPending_ = streaming_ && b == kCaret;
      continue;
    }
    commands_.clear();
    decoder_.feed(b, commands_);
    for (const HostCommand& cmd : commands_) handle(cmd);
  }
}

void GloveDevice::handle(const HostCommand& cmd) {
  using K = HostCommand::Kind;
  switch (cmd.kind) {
    case K::Poll:
      ++counters_.commands;
      poll(false);
      return;
    case K::AsciiPoll:
      ++counters_.commands;
      poll(true);
      return;
    case K::Stream:
      ++counters_.commands;
      startStream(false);
      return;
    case K::AsciiStream:
      ++counters_.commands;
      startStream(true);
      return;
    case K::Set: {
      ++counters_.commands;
      const auto error = applySet(cmd.letter, cmd.args);
      if (error) {
        ++(*error == ErrorCode::UnknownCommand ? counters_.unknownCommands : counters_.badNumbers);
        // §2: the error inside the reply, before the NUL.
        send(config_.variants.setErrorBare ? encodeError(*error)
                                           : encodeSetError(cmd.letter, *error));
        return;
      }
      send(encodeSetAck(cmd.letter));
      if (cmd.letter == 'B') {
        // §1.1 (UNCERTAIN): the `B 00` acknowledgement goes out at the old
        // rate, then the UART switches.
        const std::uint32_t baud = *baudFromCode(state_.baudCode);
        baudTimer_.armAt(std::max(executor_.now(), device_.transmitIdleAt()),
                         [this, baud] { device_.setLineSettings(link::serial8N1(baud)); });
      }
      return;
    }
    case K::Query: {
      const auto payload = cmd.spec && cmd.spec->reply != PayloadShape::None
                               ? queryPayload(cmd.letter)
                               : std::nullopt;
      if (!payload) {
        ++counters_.unknownCommands;
        // §11: `e ? 00` (form UNCERTAIN, §2).
        if (config_.variants.unknownEchoesCommand) {
          send(Bytes{kQuery, cmd.letter, kErrorLead, '?', kNul});
        } else {
          send(encodeUnknownCommand());
        }
        return;
      }
      ++counters_.commands;
      send(encodeQueryReply(cmd.letter, *payload));
      return;
    }
    case K::Control:
      ++counters_.commands;
      if (cmd.letter == kStop) {
        // §2.1: Ctrl-C also aborts the current command: a poll still being
        // digitised is dropped.
        abortPolls();
        if (config_.variants.stopReply) send(encodeControlReply(kStop));
      } else if (cmd.letter == kReset) {
        if (config_.variants.answersReset) restart(kReset, false, true);
      } else {
        // §2.1 Ctrl-I (UNCERTAIN): re-read the glove; reply by analogy with ^R.
        send(encodeControlReply(kReinit));
      }
      return;
    case K::Caret:
      // §2.1 caret form (ASR): act as the control character, echo both bytes.
      ++counters_.commands;
      if (cmd.letter == 'R' || cmd.letter == 'r') {
        restart(cmd.letter, true, true);
      } else {
        if (cmd.letter == 'C' || cmd.letter == 'c') abortPolls();
        send(encodeCaretReply(cmd.letter));
      }
      return;
    case K::Echo:
      send(Bytes{cmd.letter});
      return;
    case K::AsciiLine:
      ++counters_.commands;
      handleAsciiLine(cmd.line);
      return;
    case K::LineTooLong:
      ++counters_.badNumbers;
      send(encodeError(ErrorCode::BadNumber));
      return;
    case K::Unknown:
      ++counters_.unknownCommands;
      if (config_.variants.unknownEchoesCommand) {
        send(Bytes{cmd.letter, kErrorLead, '?', kNul});
      } else {
        send(encodeUnknownCommand());
      }
      return;
  }
}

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

// --- records -----------------------------------------------------------------------------------

Record GloveDevice::buildRecord(RecordKind kind, Instant t) {
  const SensorFrame frame = source_->read(t);
  refreshInputs(frame);
  const RecordFormat f = recordFormat();
  Record r;
  r.kind = kind;
  r.count = f.sensors;
  std::array<Sensor, kMaskBits> order{};
  const std::size_t n = recordOrder(state_.mask & hardwareMask_, f.sensors, order);
  for (std::size_t i = 0; i < n; ++i) {
    const auto slot = static_cast<std::size_t>(order[i]);
    // §4.5 (UNCERTAIN): an unplugged glove still sends N values: the last
    // ones it read (or 1s), followed by `e g`.
    if (plugged_) lastValues_[slot] = clampSensorValue(frame.raw[slot]);
    r.values[i] = lastValues_[slot];
  }
  if (f.timestamp) r.timestamp = timerCount(epoch_, t, config_.timerStart);
  if (f.status) r.statusByte = encodeStatusByte({plugged_, state_.switchOn, state_.light});
  if (!plugged_) r.errors.add(ErrorCode::GloveNotPlugged);
  sampledAt_.push_back(t);
  if (sampledAt_.size() > kSampledAtLimit) {
    sampledAt_.erase(sampledAt_.begin(), sampledAt_.begin() + kSampledAtLimit / 2);
  }
  return r;
}

Bytes GloveDevice::encodeBinaryRecord(Record r) const {
  const DeviceVariants& v = config_.variants;
  if (!v.unpluggedSendsSensors && r.errors.has(ErrorCode::GloveNotPlugged)) {
    r.count = 0;  // §12.3 variant: `G e g 00`
    r.timestamp.reset();
    r.statusByte.reset();
  }
  Bytes b = encodeRecord(r);
  if (r.timestamp && (!v.timestampFlagBit7 || v.timestampStandIn != 0x01)) {
    const std::size_t at = recordLayout(r.format())[2].offset;
    const std::uint8_t flags = b[at];
    if (!v.timestampFlagBit7) b[at] = static_cast<std::uint8_t>(flags & 0x7F);
    for (std::size_t i = 0; i < 4; ++i) {
      if (flags & (1u << i)) b[at + 1 + i] = v.timestampStandIn;
    }
  }
  return b;
}

void GloveDevice::sendRecordBytes(Bytes bytes, ErrorSet errors) {
  if (executor_.now() < silentUntil_) {  // a hung firmware sends nothing
    counters_.bytesSuppressed += bytes.size();
    return;
  }
  if (errors.has(ErrorCode::SamplingTooFast)) ++counters_.recordsTooFast;
  if (errors.has(ErrorCode::GloveNotPlugged)) ++counters_.recordsUnplugged;
  if (loseByte_) {
    const std::size_t at = std::min(*loseByte_, bytes.size() - 1);
    bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at));
    ++counters_.bytesSuppressed;
    loseByte_.reset();
  }
  if (truncateTo_) {
    if (*truncateTo_ < bytes.size()) {
      counters_.bytesSuppressed += bytes.size() - *truncateTo_;
      bytes.resize(*truncateTo_);
    }
    truncateTo_.reset();
  }
  ++counters_.records;
  send(bytes);
}

void GloveDevice::poll(bool ascii) {
  // §3.1 `G`: one record, sampled now, out after the digitising time
  // (§6.2). A poll arriving while one is being digitised is answered after it.
  const Instant start =
      pollQueue_.empty() ? commandAt_ : std::max(commandAt_, pollQueue_.back().at);
  const Record r = buildRecord(RecordKind::Poll, start);
  pollQueue_.push_back({start + acquisitionTime(r.count, state_.filter),
                        ascii ? encodeAsciiRecord(r) : encodeBinaryRecord(r), r.errors});
  if (pollQueue_.size() == 1) armPollTimer();
}

void GloveDevice::armPollTimer() {
  if (pollQueue_.empty()) return;
  pollTimer_.armAt(pollQueue_.front().at, [this] {
    PendingRecord p = std::move(pollQueue_.front());
    pollQueue_.pop_front();
    sendRecordBytes(std::move(p.bytes), p.errors);
    armPollTimer();
  });
}

void GloveDevice::abortPolls() {
  pollTimer_.cancel();
  pollQueue_.clear();
}

void GloveDevice::startStream(bool ascii) {
  streaming_ = true;
  streamAscii_ = ascii;
  streamStart_ = commandAt_;
  streamIndex_ = 0;
  readyAt_ = commandAt_;
  acquiring_ = false;
  syncMissed_ = false;
  caretPending_ = false;
  if (!state_.binarySync && !state_.asciiSync) scheduleStreamRecord();
}

void GloveDevice::stopStream() {
  streaming_ = false;
  acquireTimer_.cancel();
  sendTimer_.cancel();  // a record still being digitised is dropped; one on the wire finishes
  acquiring_ = false;
}

void GloveDevice::scheduleStreamRecord() {
  const SamplePeriod& p = state_.period;
  // §6.1: records every w1 × w2 / 115200 s on absolute deadlines; w = 0 means
  // as fast as sampling and the line allow. Never before the previous record
  // has left the device (the UART carries one record at a time).
  //
  // The device runs on its own ideal timeline (the CGIU's hardware timer):
  // instants come from the schedule, not from when the executor got round
  // to the task, so real-time scheduling latency delays bytes on the link
  // but never the sampling instants, the timestamps or later records.
  const Instant nominal = p.fastest() ? readyAt_
                                      : nthTick(streamStart_, streamIndex_, p.periodNumeratorNs(),
                                                SamplePeriod::periodDenominator());
  const Instant start = std::max(nominal, readyAt_);
  acquireTimer_.armAt(start, [this, start] { acquireStreamRecord(start, false); });
}

void GloveDevice::acquireStreamRecord(Instant t, bool fromSync) {
  Record r = buildRecord(RecordKind::Stream, t);
  const SamplePeriod& p = state_.period;
  // §6.2: if T is shorter than digitising plus sending a record, records go
  // out back to back and carry `e s` (the exact trigger is UNCERTAIN, §6.1;
  // we compare with a record without the tail, as the §6.2 table does).
  if (!fromSync && !p.fastest() && p.period() < recordCycle(false)) {
    r.errors.add(ErrorCode::SamplingTooFast);
  }
  if (syncMissed_) {
    r.errors.add(ErrorCode::SyncTooFast);
    syncMissed_ = false;
  }
  const bool ascii = streamAscii_ || (fromSync && state_.asciiSync && !state_.binarySync);
  Bytes bytes = ascii ? encodeAsciiRecord(r) : encodeBinaryRecord(r);
  const Instant sendAt = t + acquisitionTime(r.count, state_.filter);
  // The record is on the wire until its last stop bit (at the device baud).
  const Instant wireFree =
      device_.lineSettings().charactersEnd(sendAt, static_cast<std::int64_t>(bytes.size()));
  acquiring_ = true;
  sendTimer_.armAt(
      sendAt, [this, fromSync, wireFree, errors = r.errors, bytes = std::move(bytes)]() mutable {
        acquiring_ = false;
        sendRecordBytes(std::move(bytes), errors);
        readyAt_ = wireFree;
        ++streamIndex_;
        if (streaming_ && !fromSync) scheduleStreamRecord();
      });
}

void GloveDevice::syncPulse() {
  if (!streaming_ || (!state_.binarySync && !state_.asciiSync) || restarting_) return;
  if (acquiring_ || executor_.now() < readyAt_) {
    ++counters_.syncPulsesMissed;
    syncMissed_ = true;
    return;
  }
  acquireStreamRecord(executor_.now(), true);
}

// --- restart and faults ------------------------------------------------------------------------

void GloveDevice::restart(std::uint8_t replyLetter, bool caret, bool announce) {
  // §2.1: the firmware restarts; the reply comes ~1.75 s later, after which
  // the state is back at its defaults (§11).
  ++counters_.resets;
  restarting_ = true;
  stopStream();
  abortPolls();
  baudTimer_.cancel();
  decoder_.reset();
  caretPending_ = false;
  restartTimer_.armAfter(config_.resetDuration, [this, replyLetter, caret, announce] {
    restarting_ = false;
    powerUpState();
    epoch_ = executor_.now();
    device_.setLineSettings(link::serial8N1(config_.baud));
    if (announce) send(caret ? encodeCaretReply(replyLetter) : encodeControlReply(kReset));
  });
}

Status GloveDevice::inject(const device::Fault& f) {
  namespace k = device::fault;
  if (f.is(k::kUnplug)) {
    unplug();
    if (f.duration) replugTimer_.armAfter(*f.duration, [this] { replug(); });
  } else if (f.is(kReplug)) {
    replugTimer_.cancel();
    replug();
  } else if (f.is(k::kGarbage)) {
    emitGarbage(f.count.value_or(8));
  } else if (f.is(k::kLoseByte)) {
    loseByteOfNextRecord(f.index.value_or(1));
  } else if (f.is(k::kTruncate)) {
    truncateNextRecord(f.count.value_or(4));
  } else if (f.is(k::kSilence)) {
    silence(f.duration.value_or(std::chrono::seconds(1)));
  } else if (f.is(k::kReset)) {
    powerCycle();
  } else {
    return device::unsupportedFault("a glove", f.kind, supportedFaults());
  }
  return Status::ok();
}

void GloveDevice::unplug() {
  faultUnplugged_ = true;
  plugged_ = false;
}

void GloveDevice::replug() {
  faultUnplugged_ = false;
  refreshInputs(source_->read(executor_.now()));
}

void GloveDevice::emitGarbage(std::size_t count) {
  Bytes g(count);
  for (auto& b : g) b = rng_.byte();
  counters_.garbageBytes += count;
  send(g);
}

void GloveDevice::loseByteOfNextRecord(std::size_t offset) {
  loseByte_ = offset;
}

void GloveDevice::truncateNextRecord(std::size_t keep) {
  truncateTo_ = keep;
}

void GloveDevice::silence(Duration d) {
  silentUntil_ = executor_.now() + d;
}

void GloveDevice::powerCycle() {
  restart(kReset, false, config_.bannerOnRestart);
}

void GloveDevice::send(const Bytes& bytes) {
  if (executor_.now() < silentUntil_) {
    counters_.bytesSuppressed += bytes.size();
    return;
  }
  device_.write(bytes);
}

}  // namespace director::glove
