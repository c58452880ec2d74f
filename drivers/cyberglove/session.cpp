// SPDX-License-Identifier: MIT
/// @file
/// @brief The glove session: names, the event table, start and stop,
///        records in (device time, loss by time, error flags), the
///        watchdog and polling, recovery. The initialisation plan it runs
///        is in init_plan.cpp.
#include "drivers/cyberglove/session.hpp"

#include <algorithm>

namespace director::glove {

std::string_view sessionStateName(SessionState s) {
  switch (s) {
    case SessionState::Idle:
      return "idle";
    case SessionState::Draining:
      return "draining";
    case SessionState::Resetting:
      return "resetting";
    case SessionState::Identifying:
      return "identifying";
    case SessionState::WaitingForGlove:
      return "waiting-for-glove";
    case SessionState::Configuring:
      return "configuring";
    case SessionState::Streaming:
      return "streaming";
    case SessionState::Polling:
      return "polling";
    case SessionState::Stopping:
      return "stopping";
    case SessionState::Ready:
      return "ready";
    case SessionState::Retrying:
      return "retrying";
    case SessionState::Failed:
      return "failed";
  }
  return "?";
}

const device::EventSpec& eventSpec(EventCode code) {
  using device::EventKind;
  using device::Severity;
  using C = EventCode;
  static constexpr device::EventSpec kTable[] = {
      {std::uint16_t(C::StateChanged), "state", EventKind::State, Severity::Debug},
      {std::uint16_t(C::Identified), "identified", EventKind::Info, Severity::Info},
      {std::uint16_t(C::Configured), "configured", EventKind::Info, Severity::Info},
      {std::uint16_t(C::RateAboveAchievable), "rate-above-achievable", EventKind::Warning,
       Severity::Warning},
      {std::uint16_t(C::GloveUnplugged), "glove-unplugged", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::GlovePlugged), "glove-plugged", EventKind::Info, Severity::Info},
      {std::uint16_t(C::SamplingTooFast), "sampling-too-fast", EventKind::Warning,
       Severity::Warning},
      {std::uint16_t(C::SamplingOk), "sampling-ok", EventKind::Info, Severity::Info},
      {std::uint16_t(C::SyncTooFast), "sync-too-fast", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::ReplyTimeout), "reply-timeout", EventKind::Error, Severity::Warning},
      {std::uint16_t(C::CommandRejected), "command-rejected", EventKind::Error, Severity::Error},
      {std::uint16_t(C::StopUnacknowledged), "stop-unacknowledged", EventKind::Warning,
       Severity::Info},
      {std::uint16_t(C::ResetDone), "reset-done", EventKind::Reset, Severity::Info},
      {std::uint16_t(C::ResetUnanswered), "reset-unanswered", EventKind::Warning, Severity::Info},
      {std::uint16_t(C::DeviceReset), "device-reset", EventKind::Reset, Severity::Warning},
      {std::uint16_t(C::WatchdogExpired), "watchdog-expired", EventKind::Watchdog,
       Severity::Warning},
      {std::uint16_t(C::Reinitialising), "reinitialising", EventKind::Reset, Severity::Info},
      {std::uint16_t(C::HandMismatch), "hand-mismatch", EventKind::Error, Severity::Error},
      {std::uint16_t(C::AttemptFailed), "attempt-failed", EventKind::Error, Severity::Error},
      {std::uint16_t(C::LinkHungUp), "link-hung-up", EventKind::Disconnected,
       Severity::Warning},
      {std::uint16_t(C::Reconnected), "reconnected", EventKind::Reconnected, Severity::Info},
  };
  return kTable[static_cast<std::size_t>(code)];
}

std::optional<std::uint8_t> Sample::value(Sensor s) const {
  const auto bit = static_cast<unsigned>(s);
  if (((mask >> bit) & 1u) == 0) return std::nullopt;
  // Index = number of mask bits below this one (§5 record order).
  const auto below = static_cast<std::size_t>(popcount24(mask & ((1u << bit) - 1u)));
  if (below >= count) return std::nullopt;
  return raw[below];
}

Session::Session(Executor& executor, link::HostEnd& host, SessionConfig config)
    : executor_(executor),
      host_(host),
      config_(std::move(config)),
      program_(executor, [this](const GloveStep& s) { attemptFailed("no reply to " + s.what); }),
      stepTimer_(executor),
      watchdog_(executor),
      retryTimer_(executor),
      pollTicker_(executor),
      pollTimeout_(executor) {
  // A reply that does not come: first a pending `? X e c 00` may resolve
  // (the decoder's expire), then it is a timeout.
  program_.onTimeout([this](const GloveStep& s) {
    const std::uint64_t step = program_.stepSerial();
    const std::string what = s.what;
    decoder_.expire(events_);
    dispatch();
    // The reply came after all (and the plan may have gone on).
    if (program_.stepSerial() != step || !program_.awaitingReply()) return;
    ++counters_.replyTimeouts;
    emit(EventCode::ReplyTimeout, "no reply to " + what);
    decoder_.expect(Expectation::none());
  });
  program_.onDone([this] { enterTarget(); });
  host_.onReceive([this](std::span<const std::uint8_t> data, Instant at) { receive(data, at); });
  host_.onHangup([this](const link::Hangup& h) {
    stepTimer_.cancel();
    watchdog_.cancel();
    retryTimer_.cancel();
    pollTicker_.stop();
    pollTimeout_.cancel();
    program_.abort();
    linkLoss_.hungUp();
    emit(EventCode::LinkHungUp, h.reason);
    // The vocabulary's Failed (core/device/vocabulary.hpp): the link went away.
    setState(SessionState::Failed);
  });
}

Session::~Session() {
  host_.onReceive({});
  host_.onHangup({});
}

Duration Session::watchdogTimeout() const {
  if (config_.watchdog > Duration::zero()) return config_.watchdog;
  const Duration period = config_.rateHz > 0 ? fromSeconds(1.0 / config_.rateHz) : 100ms;
  return std::max<Duration>(250ms, 8 * period);
}

void Session::setState(SessionState s) {
  if (s == state_) return;
  state_ = s;
  emit(EventCode::StateChanged, std::string(sessionStateName(s)));
}


void Session::emit(EventCode code, std::string text) {
  if (!eventHandler_) return;
  eventHandler_(device::makeEvent(eventSpec(code), executor_.now(), std::move(text)));
}

device::State Session::state() const {
  switch (state_) {
    case SessionState::Idle: return device::State::Idle;
    case SessionState::Draining:
    case SessionState::Resetting:
    case SessionState::Identifying:
    case SessionState::WaitingForGlove:
    case SessionState::Configuring:
      return recovering_ ? device::State::Recovering : device::State::Starting;
    case SessionState::Retrying: return device::State::Recovering;
    case SessionState::Streaming:
    case SessionState::Polling: return device::State::Running;
    case SessionState::Stopping:
    case SessionState::Ready: return device::State::Stopped;
    case SessionState::Failed: return device::State::Failed;
  }
  return device::State::Idle;
}

ProtocolCounters Session::protocolCounters() const {
  ProtocolCounters c = counters_;
  const DecoderCounters& d = decoder_.counters();
  c.bytesReceived = d.bytesIn + counters_.bytesDrained;
  c.bytesDiscarded = d.bytesDiscarded;
  c.resyncs = d.resyncs;
  c.recordsLost = counters_.pollTimeouts + loss_.lost();
  return c;
}

// --- requests ---------------------------------------------------------------------------

Status Session::start() {
  const Target wanted = config_.mode == SessionMode::Stream ? Target::Stream : Target::Poll;
  if (state_ == SessionState::Ready && configured_) {
    target_ = wanted;
    enterTarget();
    return Status::ok();
  }
  if (state_ != SessionState::Idle && state_ != SessionState::Failed &&
      state_ != SessionState::Ready) {
    target_ = wanted;  // an attempt is under way; it ends in the wanted mode
    return Status::ok();
  }
  target_ = wanted;
  if (linkLoss_.reconnecting(counters_)) {
    emit(EventCode::Reconnected, host_.name() + " is back; initialising the glove again");
  }
  const Status s = host_.setLineSettings(config_.line);
  if (!s && s.code() != Errc::Unsupported) {
    emit(EventCode::AttemptFailed,
         "cannot set " + config_.line.toString() + ": " + s.reason());
  }
  recovering_ = false;
  beginAttempt(config_.resetOnStart);
  return Status::ok();
}

Status Session::stop() {
  switch (state_) {
    case SessionState::Streaming:
    case SessionState::Polling:
      watchdog_.cancel();
      pollTicker_.stop();
      pollTimeout_.cancel();
      pollOutstanding_ = false;
      loss_.pause();  // a deliberate pause is not a loss
      target_ = Target::Ready;
      setState(SessionState::Stopping);
      // §8.4 / §9.3: the rest of the record in flight, then `03 00`.
      decoder_.expect(Expectation::control(kStop));
      host_.write(encodeControl(kStop));
      stepTimer_.armAfter(config_.replyTimeout, [this] {
        std::vector<DecoderEvent> none;
        decoder_.expire(none);
        decoder_.expect(Expectation::none());
        emit(EventCode::StopUnacknowledged, "no 03 00 after Ctrl-C");
        setState(SessionState::Ready);
      });
      return Status::ok();
    case SessionState::Idle:
    case SessionState::Ready:
    case SessionState::Failed:
    case SessionState::Stopping:
      return Status::ok();
    default:
      target_ = Target::Ready;
      return Status::ok();  // initialisation ends in Ready
  }
}

void Session::reset() {
  if (state_ == SessionState::Idle || state_ == SessionState::Failed ||
      state_ == SessionState::Ready || state_ == SessionState::Stopping) {
    target_ = Target::Ready;
  }
  beginAttempt(true);
}

void Session::attemptFailed(const std::string& why) {
  ++counters_.attemptsFailed;
  stepTimer_.cancel();
  program_.abort();
  decoder_.setRecordFormat(std::nullopt);
  decoder_.reset();
  emit(EventCode::AttemptFailed, why);
  recovering_ = true;
  loss_.pause();
  setState(SessionState::Retrying);
  retryTimer_.armAfter(config_.retryDelay, [this] { beginAttempt(false); });
}

void Session::enterTarget() {
  recovering_ = false;
  switch (target_) {
    case Target::Ready:
      setState(SessionState::Ready);
      return;
    case Target::Stream:
      host_.write(encodeStream());
      setState(SessionState::Streaming);
      armWatchdog();
      return;
    case Target::Poll:
      setState(SessionState::Polling);
      pollMisses_ = 0;
      pollTicker_.startHz(executor_.now(), config_.rateHz,
                          [this](std::int64_t, Instant) { pollTick(); });
      return;
  }
}

void Session::reinitialise(const std::string& why) {
  ++counters_.reinitialisations;
  recovering_ = true;
  emit(EventCode::Reinitialising, why);
  beginAttempt(false);
}

void Session::armWatchdog() {
  watchdog_.armAfter(watchdogTimeout(), [this] {
    ++counters_.watchdogExpiries;
    emit(EventCode::WatchdogExpired, "no record for " + formatDuration(watchdogTimeout()));
    reinitialise("watchdog");
  });
}

Duration Session::pollReplyTimeout() const {
  // The reply takes the digitising time plus its wire time (§6.2); allow
  // twice that plus 5 ms, at least one poll period, at most replyTimeout.
  const link::LineSettings line = host_.lineSettings();
  const Duration wire =
      line.charactersEnd(kTimeZero, static_cast<std::int64_t>(recordLength(setup_.format)) + 6) -
      kTimeZero;
  const Duration expected = acquisitionTime(setup_.format.sensors, setup_.filter) + wire;
  const Duration period = config_.rateHz > 0 ? fromSeconds(1.0 / config_.rateHz) : 0ns;
  return std::min(config_.replyTimeout, std::max(period, 2 * expected + 5ms));
}

void Session::pollTick() {
  if (pollOutstanding_) {
    ++counters_.pollsSkipped;
    return;
  }
  host_.write(encodePoll());
  ++counters_.pollsSent;
  pollOutstanding_ = true;
  pollTimeout_.armAfter(pollReplyTimeout(), [this] { pollTimedOut(); });
}

void Session::pollTimedOut() {
  decoder_.expire(events_);
  dispatch();
  if (!pollOutstanding_) return;
  pollOutstanding_ = false;
  ++counters_.pollTimeouts;
  ++pollMisses_;
  emit(EventCode::ReplyTimeout, "no record in reply to G");
  if (pollMisses_ >= config_.pollTimeoutsBeforeReinit) {
    reinitialise(std::to_string(pollMisses_) + " polls unanswered");
  }
}

// --- bytes in ----------------------------------------------------------------------------------

void Session::receive(std::span<const std::uint8_t> data, Instant at) {
  if (state_ == SessionState::Draining) {
    counters_.bytesDrained += data.size();  // §10 step 2: drop whatever was in flight
    return;
  }
  decoder_.feed(data, at, events_);
  dispatch();
}

void Session::dispatch() {
  if (events_.empty()) return;
  std::vector<DecoderEvent> batch;
  batch.swap(events_);
  for (const DecoderEvent& e : batch) {
    if (const auto* r = std::get_if<RecordEvent>(&e)) {
      handleRecord(*r);
    } else {
      handleReply(std::get<Reply>(e));
    }
  }
  if (events_.empty()) {
    batch.clear();
    events_.swap(batch);  // keep the capacity
  }
}

void Session::handleReply(const Reply& reply) {
  if (reply.kind == ReplyKind::Control && !reply.solicited) {
    if (reply.letter == kReset || reply.letter == 'R' || reply.letter == 'r') {
      // An unsolicited `12 0D 0A 00`: the CGIU restarted (power glitch,
      // watchdog) and is back at its defaults, not streaming.
      ++counters_.deviceResets;
      emit(EventCode::DeviceReset, "unsolicited 12 0D 0A 00");
      if (state_ != SessionState::Idle && state_ != SessionState::Failed &&
          state_ != SessionState::Draining && state_ != SessionState::Resetting) {
        reinitialise("device restarted");
      }
    }
    return;
  }
  if (state_ == SessionState::Stopping) {
    if (reply.kind == ReplyKind::Control && reply.letter == kStop) {
      stepTimer_.cancel();
      setState(SessionState::Ready);
    }
    return;
  }
  program_.reply(reply);  // ignored when no step awaits one (a late reply)
}

void Session::handleRecord(const RecordEvent& ev) {
  if (state_ != SessionState::Streaming && state_ != SessionState::Polling &&
      state_ != SessionState::Stopping) {
    return;
  }
  if (state_ == SessionState::Streaming) armWatchdog();
  if (state_ == SessionState::Polling && pollOutstanding_) {
    pollOutstanding_ = false;
    pollMisses_ = 0;
    pollTimeout_.cancel();
  }
  const Record& r = ev.record;
  Sample s;
  s.hand = info_.hand;
  s.sequence = sequence_++;
  s.kind = r.kind;
  s.count = r.count;
  s.raw = r.values;
  s.mask = setup_.sensorMask;
  s.errors = r.errors;
  s.timing.firstByte = ev.firstByte;
  s.timing.lastByte = ev.lastByte;
  if (r.statusByte) s.status = decodeStatusByte(*r.statusByte);
  if (r.timestamp) {
    s.deviceTicks = *r.timestamp;
    Duration deviceTime{};
    s.timing.measured =
        mapDeviceTime(*r.timestamp, ev.lastByte, recordLength(r.format(), r.errors), &deviceTime);
    s.deviceTime = deviceTime;
  }
  ++counters_.records;
  if (!r.errors.empty()) ++counters_.samplesWithErrors;
  noteErrors(r.errors, s.status);
  // Streaming on the T grid: a lost record shows as a gap. Records that
  // carry e s come back to back at the glove's own pace, not on the grid.
  if (state_ == SessionState::Streaming && !tooFast_) {
    loss_.setPeriod(setup_.period.period());
    loss_.record(ev.firstByte);
  } else {
    loss_.pause();
  }
  s.timing.decoded = executor_.now();
  if (sampleHandler_) sampleHandler_(s);
}

void Session::noteErrors(const ErrorSet& errors, std::optional<GloveStatus> status) {
  const bool unplugged = errors.has(ErrorCode::GloveNotPlugged) || (status && !status->plugged);
  if (unplugged != unplugged_) {
    unplugged_ = unplugged;
    emit(unplugged ? EventCode::GloveUnplugged : EventCode::GlovePlugged,
         unplugged ? "records carry e g" : "records clean again");
  }
  const bool tooFast = errors.has(ErrorCode::SamplingTooFast);
  if (tooFast != tooFast_) {
    tooFast_ = tooFast;
    emit(tooFast ? EventCode::SamplingTooFast : EventCode::SamplingOk,
         tooFast ? "records carry e s: T is shorter than the glove can sample and send"
                 : "records without e s");
  }
  const bool syncTooFast = errors.has(ErrorCode::SyncTooFast);
  if (syncTooFast && !syncTooFast_) {
    emit(EventCode::SyncTooFast, "records carry e y: external sync faster than sampling");
  }
  syncTooFast_ = syncTooFast;
}

std::optional<Instant> Session::mapDeviceTime(std::uint32_t ticks, Instant lastByte,
                                                   std::size_t recordBytes, Duration* deviceTime) {
  // §4.3: unwrap the 32-bit count (it wraps after ~10.36 h).
  if (!lastTicks_) {
    unwrappedTicks_ = ticks;
  } else {
    const std::uint32_t forward = ticks - *lastTicks_;
    if (forward < 0x80000000u) {
      unwrappedTicks_ += forward;
    } else {
      unwrappedTicks_ -= static_cast<std::uint32_t>(*lastTicks_ - ticks);
    }
  }
  lastTicks_ = ticks;
  *deviceTime = ticksToDuration(unwrappedTicks_);
  // The record left the device at least its wire time before its last
  // byte arrived; the smallest (arrival − wire − device time) over the last
  // 256 records estimates the device epoch on the host timeline. The
  // estimate is late by the device's own constant digitising time.
  const link::LineSettings line = host_.lineSettings();
  const Duration wire =
      line.charactersEnd(kTimeZero, static_cast<std::int64_t>(recordBytes)) - kTimeZero;
  const Duration candidate = lastByte.time_since_epoch() - wire - *deviceTime;
  const std::uint64_t seq = sequence_;
  while (!offsetWindow_.empty() && offsetWindow_.back().second >= candidate) {
    offsetWindow_.pop_back();
  }
  offsetWindow_.emplace_back(seq, candidate);
  while (offsetWindow_.front().first + 256 <= seq) offsetWindow_.pop_front();
  return Instant{*deviceTime + offsetWindow_.front().second};
}

}  // namespace director::glove
