// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated CGIU: power-up, the host's commands in, restart,
///        faults and the bytes out (device.hpp). Settings and queries are
///        device_settings.cpp, records device_records.cpp.
#include "emulators/cyberglove/device.hpp"

#include "emulators/cyberglove/faults.hpp"

#include <algorithm>

namespace director::glove {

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
