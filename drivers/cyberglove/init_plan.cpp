// SPDX-License-Identifier: MIT
/// @file
/// @brief The glove session's initialisation plan (spec §10,
///        docs/cyberglove.md "Init sequence"): Ctrl-C and drain, an
///        optional Ctrl-R, `?G` until the glove is plugged, `?S ?K ?R`
///        (`?V ?i`), then M, N, U, D, F, T checked one by one.
#include <cstdio>

#include "drivers/cyberglove/session.hpp"

namespace director::glove {
namespace {

std::string hexWord(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

std::string refusal(const std::string& what, const Reply& r) {
  return what + " refused with e" + std::string(1, static_cast<char>(*r.errors.ordered()[0]));
}

}  // namespace

void Session::beginAttempt(bool withReset) {
  stepTimer_.cancel();
  watchdog_.cancel();
  retryTimer_.cancel();
  pollTicker_.stop();
  pollTimeout_.cancel();
  pollOutstanding_ = false;
  pollMisses_ = 0;
  program_.abort();
  configured_ = false;
  lastTicks_.reset();
  unwrappedTicks_ = 0;
  offsetWindow_.clear();
  ++counters_.attempts;
  decoder_.setRecordFormat(std::nullopt);
  decoder_.reset();
  std::vector<GloveStep> plan;
  // §10 step 2: Ctrl-C (also aborts an ASCII line or a stream), wait, drain.
  GloveStep drain = GloveStep::call(
      [this] {
        setState(SessionState::Draining);
        host_.write(encodeControl(kStop));
      },
      "Ctrl-C and drain");
  drain.wait = config_.drainTime;
  drain.afterWait = [this] {
    (void)host_.flushInput();
    decoder_.reset();
  };
  plan.push_back(std::move(drain));
  if (withReset) {
    // §10 step 3 / §2.1: Ctrl-R; the reply comes after the ~1.75 s restart.
    GloveStep s = exchangeStep(encodeControl(kReset), Expectation::control(kReset),
                               config_.resetTimeout, "Ctrl-R", SessionState::Resetting);
    s.optional = true;  // "some hardware reportedly fails here, so do not make it fatal"
    s.onReply = [this](const Reply&) {
      emit(EventCode::ResetDone, "12 0D 0A 00");
      return true;
    };
    s.onTimeout = [this] {
      emit(EventCode::ResetUnanswered, "no 12 0D 0A 00 within the reset timeout");
    };
    plan.push_back(std::move(s));
  }
  for (GloveStep& s : identifyPlan()) plan.push_back(std::move(s));
  program_.start(std::move(plan));
}

GloveStep Session::exchangeStep(Bytes bytes, Expectation expect, Duration timeout,
                                std::string what, SessionState state) {
  GloveStep s;
  s.what = std::move(what);
  s.exchange = true;
  s.timeout = timeout;
  s.bytesOut = bytes.size();
  s.act = [this, bytes = std::move(bytes), expect, state] {
    setState(state);
    decoder_.expect(expect);
    host_.write(bytes);
    return true;
  };
  return s;
}

GloveStep Session::queryStep(std::uint8_t letter, std::size_t payload, std::string what,
                             std::function<bool(const Reply&)> onPayload) {
  GloveStep s = exchangeStep(encodeQuery(letter), Expectation::query(letter, payload),
                             config_.replyTimeout, std::move(what), SessionState::Identifying);
  s.onReply = [this, what = s.what, onPayload = std::move(onPayload)](const Reply& r) {
    if (!r.ok()) {
      attemptFailed(refusal(what, r));
      return false;
    }
    return onPayload(r);
  };
  return s;
}

GloveStep Session::gloveOkStep() {
  // §3.5 / §9.10: `?G` must be 3 (initialised and plugged) before anything else.
  return queryStep('G', 1, "?G (glove OK)", [this](const Reply& r) {
    const std::uint8_t v = r.payload[0];
    if ((v & (kGloveValid | kGlovePlugged)) == (kGloveValid | kGlovePlugged)) {
      if (unplugged_) {
        unplugged_ = false;
        emit(EventCode::GlovePlugged, "?G = 3");
      }
      return true;
    }
    if (!unplugged_) {
      unplugged_ = true;
      emit(EventCode::GloveUnplugged, "?G = " + std::to_string(v));
    }
    setState(SessionState::WaitingForGlove);
    retryTimer_.armAfter(config_.retryDelay, [this] {
      program_.prepend({gloveOkStep()});
      program_.resume();
    });
    return false;
  });
}

std::vector<GloveStep> Session::identifyPlan() {
  std::vector<GloveStep> plan;
  plan.push_back(gloveOkStep());
  plan.push_back(queryStep('S', 1, "?S (sensor count)", [this](const Reply& r) {
    const std::uint8_t n = r.payload[0];
    if (n == 0 || n > kMaskBits) {
      attemptFailed("?S gave an implausible sensor count " + std::to_string(n));
      return false;
    }
    info_.sensors = n;
    return true;
  }));
  plan.push_back(queryStep('K', 3, "?K (hardware mask)", [this](const Reply& r) {
    info_.hardwareMask = maskFromBytes(r.payload);
    if (info_.hardwareMask == 0) {
      attemptFailed("?K gave an empty hardware mask");
      return false;
    }
    return true;
  }));
  plan.push_back(queryStep('R', 1, "?R (handedness)", [this](const Reply& r) {
    info_.hand = r.payload[0] ? Hand::Right : Hand::Left;
    if (config_.expectedHand && *config_.expectedHand != info_.hand) {
      const std::string why = "the glove on " + host_.name() + " is a " +
                              std::string(handName(info_.hand)) + " glove, expected " +
                              std::string(handName(*config_.expectedHand)) + " (ports swapped?)";
      emit(EventCode::HandMismatch, why);
      program_.abort();
      setState(SessionState::Failed);
      return false;
    }
    return true;
  }));
  if (config_.queryVersion) {
    GloveStep v = queryStep('V', 4, "?V (version)", [this](const Reply& r) {
      info_.firmwareVersion = bytes::getU16BE(r.payload, 0);  // §3.5: two big-endian words
      info_.formatVersion = bytes::getU16BE(r.payload, 2);
      return true;
    });
    v.optional = true;  // ?V is LIKELY only (§3.5)
    v.onReply = [inner = std::move(v.onReply)](const Reply& r) {
      if (!r.ok()) return true;  // an old firmware without ?V: carry on
      return inner(r);
    };
    plan.push_back(std::move(v));
    GloveStep i = exchangeStep(encodeQuery('i'), Expectation::queryText('i'),
                               config_.textReplyTimeout, "?i (information)",
                               SessionState::Identifying);
    i.optional = true;
    i.onReply = [this](const Reply& r) {
      if (r.ok()) info_.infoText.assign(r.payload.begin(), r.payload.end());
      return true;
    };
    plan.push_back(std::move(i));
  }
  GloveStep done;
  done.what = "identified";
  done.act = [this] {
    setState(SessionState::Identifying);
    std::string d = std::to_string(info_.sensors) + "-sensor " + std::string(handName(info_.hand)) +
                    " glove, K=" + hexWord(info_.hardwareMask, 6);
    if (info_.firmwareVersion) {
      d += ", version " + std::to_string(*info_.firmwareVersion) + "/" +
           std::to_string(*info_.formatVersion);
    }
    emit(EventCode::Identified, d);
    std::vector<GloveStep> configure;
    if (!configurePlan(configure)) {
      program_.abort();
      return false;
    }
    program_.prepend(std::move(configure));
    return true;
  };
  plan.push_back(std::move(done));
  return plan;
}

GloveStep Session::setStep(Bytes bytes, std::string what) {
  const std::uint8_t letter = bytes[0];
  GloveStep s = exchangeStep(std::move(bytes), Expectation::setAck(letter), config_.replyTimeout,
                             std::move(what), SessionState::Configuring);
  s.onReply = [this, what = s.what](const Reply& r) {
    if (!r.ok()) {
      const std::string why = refusal(what, r);
      emit(EventCode::CommandRejected, why);
      attemptFailed(why);
      return false;
    }
    return true;
  };
  return s;
}

bool Session::configurePlan(std::vector<GloveStep>& plan) {
  const std::uint32_t mask = config_.sensorMask.value_or(info_.hardwareMask) & info_.hardwareMask;
  if (mask == 0) {
    emit(EventCode::AttemptFailed,
         "the configured sensor mask " + hexWord(*config_.sensorMask, 6) +
             " selects none of the glove's sensors (K=" + hexWord(info_.hardwareMask, 6) + ")");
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
  plan.push_back(setStep(encodeSetMask(mask), "M (sensor mask)"));
  plan.push_back(setStep(encodeSetCount(static_cast<std::uint8_t>(n)), "N (values per record)"));
  plan.push_back(setStep(encodeSetBool('U', config_.statusByte), "U (status byte)"));
  plan.push_back(setStep(encodeSetBool('D', config_.timestamp), "D (timestamp)"));
  plan.push_back(setStep(encodeSetBool('F', config_.filter), "F (filter)"));
  if (config_.asciiPeriod) {
    const std::array<long, 2> words{period.w1, period.w2};
    GloveStep t = exchangeStep(encodeAsciiSet('T', words), Expectation::ascii(),
                               config_.replyTimeout, "t (sample period, ASCII)",
                               SessionState::Configuring);
    t.onReply = [this](const Reply& r) {
      if (!r.ok()) {
        emit(EventCode::CommandRejected, "t refused");
        attemptFailed("t (sample period, ASCII) refused");
        return false;
      }
      return true;
    };
    plan.push_back(std::move(t));
  } else {
    plan.push_back(setStep(encodeSetPeriod(period), "T (sample period)"));
  }
  GloveStep done;
  done.what = "configured";
  done.act = [this] {
    setState(SessionState::Configuring);
    decoder_.setRecordFormat(setup_.format);
    configured_ = true;
    char d[160];
    std::snprintf(d, sizeof d, "M=%s N=%u U=%d D=%d F=%d T=%u,%u (%.3f Hz)",
                  hexWord(setup_.sensorMask, 6).c_str(), setup_.format.sensors,
                  setup_.format.status ? 1 : 0, setup_.format.timestamp ? 1 : 0,
                  setup_.filter ? 1 : 0, setup_.period.w1, setup_.period.w2,
                  setup_.period.rateHz());
    emit(EventCode::Configured, d);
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
      emit(EventCode::RateAboveAchievable, w);
    }
    return true;
  };
  plan.push_back(std::move(done));
  return true;
}

}  // namespace director::glove
