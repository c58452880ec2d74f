// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements device.hpp: The emulated eye tracker.
#include "emulators/eyetracker/device.hpp"

#include "emulators/eyetracker/faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/text.hpp"

namespace director::eye {
namespace {

std::int16_t clampInt16(double value) {
  if (std::isnan(value)) return 0;
  const double clamped =
      std::clamp(value, static_cast<double>(std::numeric_limits<std::int16_t>::min()),
                 static_cast<double>(std::numeric_limits<std::int16_t>::max()));
  return static_cast<std::int16_t>(std::lround(clamped));
}

}  // namespace

std::string formatHz(double hz) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", hz);
  return text;
}


// --- the device ------------------------------------------------------------------

EyeDevice::EyeDevice(Executor& executor, link::DeviceEnd& device, EyeSensorSource& source,
                     EyeDeviceConfig config)
    : executor_(executor),
      device_(device),
      source_(source),
      config_(std::move(config)),
      fieldClock_(executor),
      rng_(config_.seed) {
  device_.onReceive([this](std::span<const std::uint8_t> b, Instant) { receive(b); });
}

EyeDevice::~EyeDevice() {
  device_.onReceive({});
}

Status EyeDevice::validate(const EyeDeviceConfig& config) {
  const bool knownRate = std::any_of(kEyeRatesHz.begin(), kEyeRatesHz.end(),
                                     [&](double r) { return std::abs(r - config.rateHz) < 1e-9; });
  if (!knownRate) {
    return {Errc::InvalidArgument,
            "eye tracker rate must be 59.94, 60, 120 or 240 Hz (spec §4); got " +
                formatHz(config.rateHz)};
  }
  if (!(config.aslCountsPerPixel > 0.0) || !std::isfinite(config.aslCountsPerPixel)) {
    return {Errc::InvalidArgument, "ASL counts per pixel must be positive"};
  }
  if (config.line && !link::isStandardBaud(config.line->baud)) {
    return {Errc::InvalidArgument,
            "not a standard baud rate: " + std::to_string(config.line->baud)};
  }
  return Status::ok();
}

link::LineSettings EyeDevice::lineSettings() const {
  return config_.line.value_or(defaultLineSettings(config_.protocol));
}

std::size_t EyeDevice::recordLength() const {
  return config_.protocol == EyeProtocol::Iscan ? config_.layout.packetLength() : kAslRecordLength;
}

Status EyeDevice::powerOn() {
  if (Status s = validate(config_); !s) return s;
  device_.setLineSettings(lineSettings());
  setOutput(config_.protocol == EyeProtocol::Asl, std::nullopt);  // §4: ISCAN silent until start
  fieldClock_.startHz(executor_.now(), config_.rateHz,
                      [this](std::int64_t k, Instant scheduled) { field(k, scheduled); });
  return Status::ok();
}

void EyeDevice::powerOff() {
  fieldClock_.stop();
  setOutput(false, std::nullopt);
}

void EyeDevice::setOutput(bool on, std::optional<std::uint8_t> hostByte) {
  const bool changed = on != outputOn_;
  outputOn_ = on;
  if (changed && outputHandler_) outputHandler_(on, hostByte, executor_.now());
}

Status EyeDevice::inject(const device::Fault& f) {
  namespace k = device::fault;
  PendingFault p;
  p.at = executor_.now();
  if (f.is(kBlink)) {
    p.kind = FaultKind::Blink;
    if (!f.duration || *f.duration <= Duration::zero())
      return {Errc::InvalidArgument, "a blink needs a positive 'for' (blink@5:for=200ms)"};
    p.duration = *f.duration;
  } else if (f.is(k::kGarbage)) {
    p.kind = FaultKind::Garbage;
    p.count = f.count.value_or(1);
    if (p.count == 0 || p.count > 4096)
      return {Errc::InvalidArgument, "garbage count must be 1..4096"};
  } else if (f.is(k::kLoseByte)) {
    p.kind = FaultKind::LostByte;
    p.byteIndex = f.index.value_or(2);
  } else if (f.is(k::kTruncate)) {
    p.kind = FaultKind::Truncate;
    p.keepBytes = f.count.value_or(0);
  } else if (f.is(k::kSilence)) {
    p.kind = FaultKind::Silence;
    p.duration = f.duration.value_or(std::chrono::seconds(1));
    if (p.duration <= Duration::zero())
      return {Errc::InvalidArgument, "silence needs a positive 'for'"};
  } else if (f.is(kSilenceUntilStart)) {
    if (config_.protocol != EyeProtocol::Iscan) {
      return {Errc::InvalidArgument,
              "silence until start needs ISCAN: an ASL tracker takes no start command (spec §3.1)"};
    }
    p.kind = FaultKind::UntilStart;
  } else {
    return device::unsupportedFault("the eye tracker", f.kind, supportedFaults());
  }
  pendingFaults_.push_back(p);
  return Status::ok();
}

void EyeDevice::startDueFaults(Instant scheduled) {
  while (!pendingFaults_.empty() && pendingFaults_.front().at <= scheduled) {
    const PendingFault f = pendingFaults_.front();
    pendingFaults_.pop_front();
    ++counters_.faultsApplied;
    switch (f.kind) {
      case FaultKind::Blink:
        blinkUntil_ = std::max(blinkUntil_.value_or(scheduled), scheduled + f.duration);
        break;
      case FaultKind::Silence:
        silentUntil_ = std::max(silentUntil_.value_or(scheduled), scheduled + f.duration);
        break;
      case FaultKind::UntilStart:
        setOutput(false, std::nullopt);  // as if Track Active were switched off at the tracker
        break;
      case FaultKind::Garbage:
      case FaultKind::LostByte:
      case FaultKind::Truncate:
        recordFaults_.push_back(f);
        break;
    }
  }
}

std::variant<IscanPacket, AslRecord> EyeDevice::encodeReading(const EyeReading& reading,
                                                              std::int64_t k) const {
  if (config_.protocol == EyeProtocol::Iscan) {
    IscanPacket packet;
    packet.count = static_cast<std::uint8_t>(config_.layout.channelCount());
    if (!reading.tracking) return packet;  // §2.6, §4: every word zero
    for (std::size_t i = 0; i < config_.layout.channelCount(); ++i) {
      const IscanParameter p = config_.layout.channels()[i];
      double value = 0.0;
      switch (p) {
        case IscanParameter::PupilH:
          value = reading.pupilH;
          break;
        case IscanParameter::PupilV:
          value = reading.pupilV;
          break;
        case IscanParameter::CrH:
          value = reading.crH;
          break;
        case IscanParameter::CrV:
          value = reading.crV;
          break;
        case IscanParameter::PupilDiameter:
          value = reading.pupilDiameter;
          break;
        case IscanParameter::PcrH:
          value = reading.pupilH - reading.crH;
          break;
        case IscanParameter::PcrV:
          value = reading.pupilV - reading.crV;
          break;
        case IscanParameter::SerIn0:
          value = lastMarker_;
          break;
      }
      packet.words[i] = iscanWordFromValue(p, value);  // §4: round(x10), clamped
    }
    return packet;
  }
  AslRecord record;
  record.frame = static_cast<std::uint16_t>(k);  // §4: +1 per field, wraps at 65536
  if (reading.tracking) {
    const double scale = config_.aslCountsPerPixel;
    // Our loss-of-track signal is pupil 0, so a tracked pupil is at least 1.
    record.pupil = std::max<std::int16_t>(1, clampInt16(reading.pupilDiameter * scale));
    record.horz = clampInt16((reading.pupilH - reading.crH) * scale);
    record.vert = clampInt16((reading.pupilV - reading.crV) * scale);
  }
  return record;
}

void EyeDevice::field(std::int64_t k, Instant scheduled) {
  ++counters_.fields;
  startDueFaults(scheduled);
  EyeReading reading = source_.readingAt(scheduled);
  if (blinkUntil_ && scheduled < *blinkUntil_) reading.tracking = false;
  if (!outputOn_) return;
  if (silentUntil_ && scheduled < *silentUntil_) {
    ++counters_.fieldsSilenced;
    return;
  }
  // §4: one record per field, never faster than the wire (the link paces
  // the bytes). Whether the line can carry the rate is judged on the
  // device's own field timeline, so a real-time tick that runs late costs
  // nothing: a record may wait behind one other, as in a UART transmit
  // buffer, and a field finding more than that queued is skipped.
  const Instant lineFree = std::max(idealLineFree_, scheduled);
  const Duration oneRecord =
      lineSettings().charactersEnd(scheduled, static_cast<std::int64_t>(recordLength())) -
      scheduled;
  if (lineFree - scheduled > oneRecord) {
    ++counters_.fieldsSkippedLineBusy;
    return;
  }
  // A stalled line (or a runner far behind) must not queue without bound.
  // (An idle line may report Instant::min(): compare, do not subtract.)
  if (device_.transmitIdleAt() > scheduled + kMaxOutputLag) {
    ++counters_.fieldsSkippedBacklog;
    return;
  }
  SentRecord sent;
  sent.field = k;
  sent.measured = scheduled;
  sent.reading = reading;
  sent.record = encodeReading(reading, k);
  if (const auto* packet = std::get_if<IscanPacket>(&sent.record)) {
    encodeIscanPacket(*packet, sent.bytes);
  } else {
    encodeAslRecord(std::get<AslRecord>(sent.record), sent.bytes);
  }
  while (!recordFaults_.empty()) {
    const PendingFault f = recordFaults_.front();
    recordFaults_.pop_front();
    sent.damaged = true;
    switch (f.kind) {
      case FaultKind::Garbage: {
        bytes::Bytes garbage(f.count);
        for (auto& b : garbage) b = rng_.byte();
        sent.bytes.insert(sent.bytes.begin(), garbage.begin(), garbage.end());
        break;
      }
      case FaultKind::LostByte: {
        const std::size_t i = std::min<std::size_t>(f.byteIndex, sent.bytes.size() - 1);
        sent.bytes.erase(sent.bytes.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
      case FaultKind::Truncate: {
        const std::size_t keep = f.keepBytes == 0 ? sent.bytes.size() / 2 : f.keepBytes;
        if (keep < sent.bytes.size()) sent.bytes.resize(keep);
        break;
      }
      default:
        break;
    }
  }
  device_.write(sent.bytes);
  idealLineFree_ =
      lineSettings().charactersEnd(lineFree, static_cast<std::int64_t>(sent.bytes.size()));
  ++counters_.recordsSent;
  counters_.bytesSent += sent.bytes.size();
  if (!reading.tracking) ++counters_.lossOfTrackRecords;
  if (sentHandler_) sentHandler_(sent);
}

void EyeDevice::receive(bytes::ByteSpan bytes) {
  if (config_.protocol != EyeProtocol::Iscan) {
    counters_.unknownBytes += bytes.size();  // §3.1: the ASL stream takes no host bytes
    return;
  }
  for (std::uint8_t b : bytes) {
    const IscanHostByte h = classifyIscanHostByte(b);
    switch (h.kind) {
      case IscanHostByte::Kind::Start:
        ++counters_.startCommands;
        setOutput(true, h.value);
        break;
      case IscanHostByte::Kind::Stop:
        ++counters_.stopCommands;
        setOutput(false, h.value);
        break;
      case IscanHostByte::Kind::Marker:
        // §2.2: recorded as SerIn0 while tracking.
        if (outputOn_) {
          ++counters_.markers;
          lastMarker_ = h.value;
        } else {
          ++counters_.markersIgnored;
        }
        break;
      case IscanHostByte::Kind::UnknownCommand:
        ++counters_.unknownBytes;  // §2.5, §4: ignored
        break;
    }
  }
}

}  // namespace director::eye
