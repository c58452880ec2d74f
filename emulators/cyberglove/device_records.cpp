// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated CGIU's records: built from the sensor source, sent
///        on a poll or on the stream's T grid, digitising time and `e s`
///        (device.hpp, §4, §6.2).
#include "emulators/cyberglove/device.hpp"

#include <algorithm>

namespace director::glove {
namespace {

constexpr std::size_t kSampledAtLimit = 4096;

}  // namespace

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

}  // namespace director::glove
