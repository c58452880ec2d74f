// SPDX-License-Identifier: MIT
#include "drivers/cyberglove/session.hpp"

#include <algorithm>
#include <cstdio>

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

std::string_view sessionEventName(SessionEvent::Kind k) {
  using K = SessionEvent::Kind;
  switch (k) {
    case K::StateChanged:
      return "state";
    case K::Identified:
      return "identified";
    case K::Configured:
      return "configured";
    case K::RateAboveAchievable:
      return "rate-above-achievable";
    case K::GloveUnplugged:
      return "glove-unplugged";
    case K::GlovePlugged:
      return "glove-plugged";
    case K::SamplingTooFast:
      return "sampling-too-fast";
    case K::SamplingOk:
      return "sampling-ok";
    case K::SyncTooFast:
      return "sync-too-fast";
    case K::ReplyTimeout:
      return "reply-timeout";
    case K::CommandRejected:
      return "command-rejected";
    case K::StopUnacknowledged:
      return "stop-unacknowledged";
    case K::ResetDone:
      return "reset-done";
    case K::ResetUnanswered:
      return "reset-unanswered";
    case K::DeviceReset:
      return "device-reset";
    case K::WatchdogExpired:
      return "watchdog-expired";
    case K::Reinitialising:
      return "reinitialising";
    case K::HandMismatch:
      return "hand-mismatch";
    case K::AttemptFailed:
      return "attempt-failed";
    case K::LinkHungUp:
      return "link-hung-up";
  }
  return "?";
}

std::optional<std::uint8_t> Sample::value(Sensor s) const {
  const auto bit = static_cast<unsigned>(s);
  if (((mask >> bit) & 1u) == 0) return std::nullopt;
  // Index = number of mask bits below this one (§5 record order).
  const auto below = static_cast<std::size_t>(popcount24(mask & ((1u << bit) - 1u)));
  if (below >= count) return std::nullopt;
  return raw[below];
}

namespace {

std::string hex2(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

}  // namespace

GloveSession::GloveSession(Executor& executor, link::HostEnd& host, SessionConfig config)
    : executor_(executor),
      host_(host),
      config_(std::move(config)),
      stepTimer_(executor),
      watchdog_(executor),
      retryTimer_(executor),
      pollTicker_(executor),
      pollTimeout_(executor) {
  host_.onReceive([this](std::span<const std::uint8_t> data, Instant at) { receive(data, at); });
  host_.onHangup([this](const link::Hangup& h) {
    stepTimer_.cancel();
    watchdog_.cancel();
    retryTimer_.cancel();
    pollTicker_.stop();
    pollTimeout_.cancel();
    steps_.clear();
    active_.reset();
    emit(SessionEvent::Kind::LinkHungUp, h.reason);
    setState(SessionState::Idle);
  });
}

GloveSession::~GloveSession() {
  host_.onReceive({});
  host_.onHangup({});
}

Duration GloveSession::watchdogTimeout() const {
  if (config_.watchdog > Duration::zero()) return config_.watchdog;
  const Duration period = config_.rateHz > 0 ? fromSeconds(1.0 / config_.rateHz) : 100ms;
  return std::max<Duration>(250ms, 8 * period);
}

void GloveSession::setState(SessionState s) {
  if (s == state_) return;
  state_ = s;
  emit(SessionEvent::Kind::StateChanged, std::string(sessionStateName(s)));
}

void GloveSession::emit(SessionEvent::Kind k, std::string detail) {
  if (!eventHandler_) return;
  eventHandler_(SessionEvent{k, executor_.now(), state_, std::move(detail)});
}

// --- requests ---------------------------------------------------------------------------

void GloveSession::start() {
  const Target wanted = config_.mode == SessionMode::Stream ? Target::Stream : Target::Poll;
  if (state_ == SessionState::Ready && configured_) {
    target_ = wanted;
    enterTarget();
    return;
  }
  if (state_ != SessionState::Idle && state_ != SessionState::Failed &&
      state_ != SessionState::Ready) {
    target_ = wanted;  // an attempt is under way; it ends in the wanted mode
    return;
  }
  target_ = wanted;
  const Status s = host_.setLineSettings(config_.line);
  if (!s && s.code() != Errc::Unsupported) {
    emit(SessionEvent::Kind::AttemptFailed,
         "cannot set " + config_.line.toString() + ": " + s.reason());
  }
  beginAttempt(config_.resetOnStart);
}

void GloveSession::stop() {
  switch (state_) {
    case SessionState::Streaming:
    case SessionState::Polling:
      watchdog_.cancel();
      pollTicker_.stop();
      pollTimeout_.cancel();
      pollOutstanding_ = false;
      target_ = Target::Ready;
      setState(SessionState::Stopping);
      // §8.4 / §9.3: the rest of the record in flight, then `03 00`.
      decoder_.expect(Expectation::control(kStop));
      host_.write(encodeControl(kStop));
      stepTimer_.armAfter(config_.replyTimeout, [this] {
        std::vector<DecoderEvent> none;
        decoder_.expire(none);
        decoder_.expect(Expectation::none());
        emit(SessionEvent::Kind::StopUnacknowledged, "no 03 00 after Ctrl-C");
        setState(SessionState::Ready);
      });
      return;
    case SessionState::Idle:
    case SessionState::Ready:
    case SessionState::Failed:
    case SessionState::Stopping:
      return;
    default:
      target_ = Target::Ready;
      return;  // initialisation ends in Ready
  }
}

void GloveSession::reset() {
  if (state_ == SessionState::Idle || state_ == SessionState::Failed ||
      state_ == SessionState::Ready || state_ == SessionState::Stopping) {
    target_ = Target::Ready;
  }
  beginAttempt(true);
}

// --- initialisation ----------------------------------------------------------------------

void GloveSession::beginAttempt(bool withReset) {
  stepTimer_.cancel();
  watchdog_.cancel();
  retryTimer_.cancel();
  pollTicker_.stop();
  pollTimeout_.cancel();
  pollOutstanding_ = false;
  pollMisses_ = 0;
  steps_.clear();
  active_.reset();
  configured_ = false;
  lastTicks_.reset();
  unwrappedTicks_ = 0;
  offsetWindow_.clear();
  ++counters_.attempts;
  decoder_.setRecordFormat(std::nullopt);
  decoder_.reset();
  setState(SessionState::Draining);
  // §10 step 2: Ctrl-C (also aborts an ASCII line or a stream), wait, drain.
  host_.write(encodeControl(kStop));
  stepTimer_.armAfter(config_.drainTime, [this, withReset] {
    (void)host_.flushInput();
    decoder_.reset();
    if (withReset) {
      // §10 step 3 / §2.1: Ctrl-R; the reply comes after the ~1.75 s restart.
      Step s;
      s.bytes = encodeControl(kReset);
      s.expect = Expectation::control(kReset);
      s.timeout = config_.resetTimeout;
      s.optional = true;  // "some hardware reportedly fails here, so do not make it fatal"
      s.what = "Ctrl-R";
      s.onReply = [this](const Reply&) {
        emit(SessionEvent::Kind::ResetDone, "12 0D 0A 00");
        return true;
      };
      s.onTimeout = [this] {
        emit(SessionEvent::Kind::ResetUnanswered, "no 12 0D 0A 00 within the reset timeout");
      };
      s.state = SessionState::Resetting;
      steps_.push_back(std::move(s));
    }
    queueIdentify();
    runNextStep();
  });
}

GloveSession::Step GloveSession::queryStep(std::uint8_t letter, std::size_t payload,
                                           std::string what,
                                           std::function<bool(const Reply&)> onPayload) {
  Step s;
  s.bytes = encodeQuery(letter);
  s.expect = Expectation::query(letter, payload);
  s.timeout = config_.replyTimeout;
  s.what = std::move(what);
  s.state = SessionState::Identifying;
  s.onReply = [this, what = s.what, onPayload = std::move(onPayload)](const Reply& r) {
    if (!r.ok()) {
      attemptFailed(what + " refused with e" +
                    std::string(1, static_cast<char>(*r.errors.ordered()[0])));
      return false;
    }
    return onPayload(r);
  };
  return s;
}

GloveSession::Step GloveSession::gloveOkStep() {
  // §3.5 / §9.10: `?G` must be 3 (initialised and plugged) before anything else.
  return queryStep('G', 1, "?G (glove OK)", [this](const Reply& r) {
    const std::uint8_t v = r.payload[0];
    if ((v & (kGloveValid | kGlovePlugged)) == (kGloveValid | kGlovePlugged)) {
      if (unplugged_) {
        unplugged_ = false;
        emit(SessionEvent::Kind::GlovePlugged, "?G = 3");
      }
      return true;
    }
    if (!unplugged_) {
      unplugged_ = true;
      emit(SessionEvent::Kind::GloveUnplugged, "?G = " + std::to_string(v));
    }
    setState(SessionState::WaitingForGlove);
    retryTimer_.armAfter(config_.retryDelay, [this] {
      steps_.push_front(gloveOkStep());
      runNextStep();
    });
    return false;
  });
}

void GloveSession::queueIdentify() {
  steps_.push_back(gloveOkStep());
  steps_.push_back(queryStep('S', 1, "?S (sensor count)", [this](const Reply& r) {
    const std::uint8_t n = r.payload[0];
    if (n == 0 || n > kMaskBits) {
      attemptFailed("?S gave an implausible sensor count " + std::to_string(n));
      return false;
    }
    info_.sensors = n;
    return true;
  }));
  steps_.push_back(queryStep('K', 3, "?K (hardware mask)", [this](const Reply& r) {
    info_.hardwareMask = maskFromBytes(r.payload);
    if (info_.hardwareMask == 0) {
      attemptFailed("?K gave an empty hardware mask");
      return false;
    }
    return true;
  }));
  steps_.push_back(queryStep('R', 1, "?R (handedness)", [this](const Reply& r) {
    info_.hand = r.payload[0] ? Hand::Right : Hand::Left;
    if (config_.expectedHand && *config_.expectedHand != info_.hand) {
      const std::string why = "the glove on " + host_.name() + " is a " +
                              std::string(handName(info_.hand)) + " glove, expected " +
                              std::string(handName(*config_.expectedHand)) + " (ports swapped?)";
      emit(SessionEvent::Kind::HandMismatch, why);
      stepTimer_.cancel();
      steps_.clear();
      setState(SessionState::Failed);
      return false;
    }
    return true;
  }));
  if (config_.queryVersion) {
    Step v = queryStep('V', 4, "?V (version)", [this](const Reply& r) {
      info_.firmwareVersion = bytes::getU16BE(r.payload, 0);  // §3.5: two big-endian words
      info_.formatVersion = bytes::getU16BE(r.payload, 2);
      return true;
    });
    v.optional = true;  // ?V is LIKELY only (§3.5)
    v.onReply = [inner = std::move(v.onReply)](const Reply& r) {
      if (!r.ok()) return true;  // an old firmware without ?V: carry on
      return inner(r);
    };
    steps_.push_back(std::move(v));
    Step i;
    i.bytes = encodeQuery('i');
    i.expect = Expectation::queryText('i');
    i.timeout = config_.textReplyTimeout;
    i.optional = true;
    i.what = "?i (information)";
    i.state = SessionState::Identifying;
    i.onReply = [this](const Reply& r) {
      if (r.ok()) info_.infoText.assign(r.payload.begin(), r.payload.end());
      return true;
    };
    steps_.push_back(std::move(i));
  }
  Step done;
  done.state = SessionState::Identifying;
  done.onReply = [this](const Reply&) {
    std::string d = std::to_string(info_.sensors) + "-sensor " + std::string(handName(info_.hand)) +
                    " glove, K=" + hex2(info_.hardwareMask, 6);
    if (info_.firmwareVersion) {
      d += ", version " + std::to_string(*info_.firmwareVersion) + "/" +
           std::to_string(*info_.formatVersion);
    }
    emit(SessionEvent::Kind::Identified, d);
    return queueConfigure();
  };
  steps_.push_back(std::move(done));
}

GloveSession::Step GloveSession::setStep(Bytes bytes, std::string what) {
  Step s;
  const std::uint8_t letter = bytes[0];
  s.bytes = std::move(bytes);
  s.expect = Expectation::setAck(letter);
  s.timeout = config_.replyTimeout;
  s.what = std::move(what);
  s.state = SessionState::Configuring;
  s.onReply = [this, what = s.what](const Reply& r) {
    if (!r.ok()) {
      const std::string why =
          what + " refused with e" + std::string(1, static_cast<char>(*r.errors.ordered()[0]));
      emit(SessionEvent::Kind::CommandRejected, why);
      attemptFailed(why);
      return false;
    }
    return true;
  };
  return s;
}

bool GloveSession::queueConfigure() {
  const std::uint32_t mask = config_.sensorMask.value_or(info_.hardwareMask) & info_.hardwareMask;
  if (mask == 0) {
    emit(SessionEvent::Kind::AttemptFailed,
         "the configured sensor mask " + hex2(*config_.sensorMask, 6) +
             " selects none of the glove's sensors (K=" + hex2(info_.hardwareMask, 6) + ")");
    setState(SessionState::Failed);
    return false;
  }
  const int available = popcount24(mask);
  const int n = std::min<int>(
      config_.valuesPerRecord.value_or(static_cast<std::uint8_t>(available)), available);
  const auto period = SamplePeriod::nearestTo(config_.rateHz).value_or(SamplePeriod{});
  setup_.sensorMask = mask;
  setup_.format = RecordFormat{static_cast<std::uint8_t>(n), config_.timestamp, config_.statusByte};
  setup_.period = period;
  setup_.filter = config_.filter;

  // §10 step 5: set everything explicitly, checking each `X 00`.
  std::deque<Step> cfg;
  cfg.push_back(setStep(encodeSetMask(mask), "M (sensor mask)"));
  cfg.push_back(setStep(encodeSetCount(static_cast<std::uint8_t>(n)), "N (values per record)"));
  cfg.push_back(setStep(encodeSetBool('U', config_.statusByte), "U (status byte)"));
  cfg.push_back(setStep(encodeSetBool('D', config_.timestamp), "D (timestamp)"));
  cfg.push_back(setStep(encodeSetBool('F', config_.filter), "F (filter)"));
  if (config_.asciiPeriod) {
    Step t;
    const std::array<long, 2> words{period.w1, period.w2};
    t.bytes = encodeAsciiSet('T', words);
    t.expect = Expectation::ascii();
    t.timeout = config_.replyTimeout;
    t.what = "t (sample period, ASCII)";
    t.state = SessionState::Configuring;
    t.onReply = [this](const Reply& r) {
      if (!r.ok()) {
        emit(SessionEvent::Kind::CommandRejected, "t refused");
        attemptFailed("t (sample period, ASCII) refused");
        return false;
      }
      return true;
    };
    cfg.push_back(std::move(t));
  } else {
    cfg.push_back(setStep(encodeSetPeriod(period), "T (sample period)"));
  }
  Step done;
  done.state = SessionState::Configuring;
  done.onReply = [this](const Reply&) {
    decoder_.setRecordFormat(setup_.format);
    configured_ = true;
    char d[160];
    std::snprintf(d, sizeof d, "M=%s N=%u U=%d D=%d F=%d T=%u,%u (%.3f Hz)",
                  hex2(setup_.sensorMask, 6).c_str(), setup_.format.sensors,
                  setup_.format.status ? 1 : 0, setup_.format.timestamp ? 1 : 0,
                  setup_.filter ? 1 : 0, setup_.period.w1, setup_.period.w2,
                  setup_.period.rateHz());
    emit(SessionEvent::Kind::Configured, d);
    // §6.2: warn when the line and the digitiser cannot keep up with T.
    const link::LineSettings line = host_.lineSettings();
    const Duration cycle =
        acquisitionTime(setup_.format.sensors, setup_.filter) +
        (line.charactersEnd(kTimeZero, static_cast<std::int64_t>(recordLength(setup_.format))) -
         kTimeZero);
    if (config_.mode == SessionMode::Stream && !setup_.period.fastest() &&
        setup_.period.period() < cycle) {
      char w[200];
      std::snprintf(w, sizeof w,
                    "%.3f Hz is above the ~%.1f Hz a %u-value record can reach at %u baud with "
                    "the filter %s (spec §6.2); records will carry e s",
                    setup_.period.rateHz(), 1.0 / toSeconds(cycle), setup_.format.sensors,
                    line.baud, setup_.filter ? "on" : "off");
      emit(SessionEvent::Kind::RateAboveAchievable, w);
    }
    return true;
  };
  cfg.push_back(std::move(done));
  // Run these before anything still queued (nothing, normally).
  for (auto it = cfg.rbegin(); it != cfg.rend(); ++it) steps_.push_front(std::move(*it));
  return true;
}

void GloveSession::runNextStep() {
  for (;;) {
    if (steps_.empty()) {
      active_.reset();
      enterTarget();
      return;
    }
    active_ = std::move(steps_.front());
    steps_.pop_front();
    if (active_->state) setState(*active_->state);
    if (active_->bytes.empty()) {
      // An action step: runs at once.
      auto action = std::move(active_->onReply);
      active_.reset();
      if (!action(Reply{})) return;
      continue;
    }
    decoder_.expect(active_->expect);
    host_.write(active_->bytes);
    const std::uint64_t id = ++stepId_;
    stepTimer_.armAfter(active_->timeout, [this, id] { stepTimedOut(id); });
    return;
  }
}

void GloveSession::stepTimedOut(std::uint64_t id) {
  decoder_.expire(events_);  // may resolve an ambiguous `? X e c 00`
  dispatch();
  if (!active_ || id != stepId_) return;  // the reply came after all; later steps run
  ++counters_.replyTimeouts;
  Step step = std::move(*active_);
  active_.reset();
  emit(SessionEvent::Kind::ReplyTimeout, "no reply to " + step.what);
  decoder_.expect(Expectation::none());
  if (step.optional) {
    if (step.onTimeout) step.onTimeout();
    runNextStep();
    return;
  }
  attemptFailed("no reply to " + step.what);
}

void GloveSession::attemptFailed(const std::string& why) {
  ++counters_.attemptsFailed;
  stepTimer_.cancel();
  steps_.clear();
  active_.reset();
  decoder_.setRecordFormat(std::nullopt);
  decoder_.reset();
  emit(SessionEvent::Kind::AttemptFailed, why);
  setState(SessionState::Retrying);
  retryTimer_.armAfter(config_.retryDelay, [this] { beginAttempt(false); });
}

void GloveSession::enterTarget() {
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

void GloveSession::reinitialise(const std::string& why) {
  ++counters_.reinitialisations;
  emit(SessionEvent::Kind::Reinitialising, why);
  beginAttempt(false);
}

void GloveSession::armWatchdog() {
  watchdog_.armAfter(watchdogTimeout(), [this] {
    ++counters_.watchdogExpiries;
    emit(SessionEvent::Kind::WatchdogExpired, "no record for " + formatDuration(watchdogTimeout()));
    reinitialise("watchdog");
  });
}

Duration GloveSession::pollReplyTimeout() const {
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

void GloveSession::pollTick() {
  if (pollOutstanding_) {
    ++counters_.pollsSkipped;
    return;
  }
  host_.write(encodePoll());
  ++counters_.pollsSent;
  pollOutstanding_ = true;
  pollTimeout_.armAfter(pollReplyTimeout(), [this] { pollTimedOut(); });
}

void GloveSession::pollTimedOut() {
  decoder_.expire(events_);
  dispatch();
  if (!pollOutstanding_) return;
  pollOutstanding_ = false;
  ++counters_.pollTimeouts;
  ++pollMisses_;
  emit(SessionEvent::Kind::ReplyTimeout, "no record in reply to G");
  if (pollMisses_ >= config_.pollTimeoutsBeforeReinit) {
    reinitialise(std::to_string(pollMisses_) + " polls unanswered");
  }
}

// --- bytes in ----------------------------------------------------------------------------------

void GloveSession::receive(std::span<const std::uint8_t> data, Instant at) {
  if (state_ == SessionState::Draining) {
    counters_.bytesDrained += data.size();  // §10 step 2: drop whatever was in flight
    return;
  }
  decoder_.feed(data, at, events_);
  dispatch();
}

void GloveSession::dispatch() {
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

void GloveSession::handleReply(const Reply& reply) {
  if (reply.kind == ReplyKind::Control && !reply.solicited) {
    if (reply.letter == kReset || reply.letter == 'R' || reply.letter == 'r') {
      // An unsolicited `12 0D 0A 00`: the CGIU restarted (power glitch,
      // watchdog) and is back at its defaults, not streaming.
      ++counters_.deviceResets;
      emit(SessionEvent::Kind::DeviceReset, "unsolicited 12 0D 0A 00");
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
  if (!active_ || active_->bytes.empty()) return;  // a late reply to a step given up on
  stepTimer_.cancel();
  Step step = std::move(*active_);
  active_.reset();
  if (!step.onReply(reply)) return;
  runNextStep();
}

void GloveSession::handleRecord(const RecordEvent& ev) {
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
  ++counters_.samples;
  if (!r.errors.empty()) ++counters_.samplesWithErrors;
  noteErrors(r.errors, s.status);
  s.timing.decoded = executor_.now();
  if (sampleHandler_) sampleHandler_(s);
}

void GloveSession::noteErrors(const ErrorSet& errors, std::optional<GloveStatus> status) {
  const bool unplugged = errors.has(ErrorCode::GloveNotPlugged) || (status && !status->plugged);
  if (unplugged != unplugged_) {
    unplugged_ = unplugged;
    emit(unplugged ? SessionEvent::Kind::GloveUnplugged : SessionEvent::Kind::GlovePlugged,
         unplugged ? "records carry e g" : "records clean again");
  }
  const bool tooFast = errors.has(ErrorCode::SamplingTooFast);
  if (tooFast != tooFast_) {
    tooFast_ = tooFast;
    emit(tooFast ? SessionEvent::Kind::SamplingTooFast : SessionEvent::Kind::SamplingOk,
         tooFast ? "records carry e s: T is shorter than the glove can sample and send"
                 : "records without e s");
  }
  const bool syncTooFast = errors.has(ErrorCode::SyncTooFast);
  if (syncTooFast && !syncTooFast_) {
    emit(SessionEvent::Kind::SyncTooFast, "records carry e y: external sync faster than sampling");
  }
  syncTooFast_ = syncTooFast;
}

std::optional<Instant> GloveSession::mapDeviceTime(std::uint32_t ticks, Instant lastByte,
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
