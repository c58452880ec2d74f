// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements session.hpp: The host side of an eye tracker.
#include "drivers/eyetracker/session.hpp"

#include <array>

namespace director::eye {

const device::EventSpec& eventSpec(EventCode code) {
  using device::EventKind;
  using device::Severity;
  using C = EventCode;
  static constexpr device::EventSpec kTable[] = {
      {std::uint16_t(C::Started), "started", EventKind::State, Severity::Info},
      {std::uint16_t(C::Stopped), "stopped", EventKind::State, Severity::Info},
      {std::uint16_t(C::Locked), "locked", EventKind::Info, Severity::Info},
      {std::uint16_t(C::LockLost), "lock-lost", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::TrackLost), "track-lost", EventKind::Info, Severity::Warning},
      {std::uint16_t(C::TrackRegained), "track-regained", EventKind::Info, Severity::Info},
      {std::uint16_t(C::WatchdogFired), "watchdog", EventKind::Watchdog, Severity::Warning},
      {std::uint16_t(C::FramesMissed), "frames-missed", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::FrameDiscontinuity), "frame-discontinuity", EventKind::Warning,
       Severity::Warning},
      {std::uint16_t(C::LayoutMismatch), "layout-mismatch", EventKind::Error, Severity::Error},
      {std::uint16_t(C::LinkWarning), "link-warning", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::HungUp), "hung-up", EventKind::Disconnected, Severity::Warning},
      {std::uint16_t(C::Reconnected), "reconnected", EventKind::Reconnected, Severity::Info},
  };
  return kTable[static_cast<std::size_t>(code)];
}

Session::Session(Executor& executor, link::HostEnd& host, SessionConfig config)
    : executor_(executor),
      host_(host),
      config_(std::move(config)),
      iscan_(config_.layout, config_.iscan),
      asl_(config_.asl),
      watchdog_(executor) {
  host_.onReceive([this](std::span<const std::uint8_t> b, Instant at) { receive(b, at); });
  host_.onHangup([this](const link::Hangup& h) {
    started_ = false;
    hungUp_ = true;
    linkLoss_.hungUp();
    watchdog_.cancel();
    loss_.pause();
    emitEvent(EventCode::HungUp, h.reason);
  });
}

Session::~Session() {
  host_.onReceive({});
  host_.onHangup({});
}

Status Session::validate(const SessionConfig& config) {
  if (config.watchdogTimeout < Duration::zero()) {
    return {Errc::InvalidArgument, "the watchdog timeout cannot be negative"};
  }
  if (config.commands.start < 0x80 || config.commands.stop < 0x80 ||
      config.commands.start == config.commands.stop) {
    return {Errc::InvalidArgument,
            "ISCAN start and stop must be two different bytes 128..255 (spec §2.2, §2.5)"};
  }
  if (config.line && !link::isStandardBaud(config.line->baud)) {
    return {Errc::InvalidArgument,
            "not a standard baud rate: " + std::to_string(config.line->baud)};
  }
  return Status::ok();
}

link::LineSettings Session::lineSettings() const {
  return config_.line.value_or(defaultLineSettings(config_.protocol));
}

bool Session::locked() const {
  return config_.protocol == EyeProtocol::Iscan ? iscan_.locked() : asl_.locked();
}

ProtocolCounters Session::protocolCounters() const {
  ProtocolCounters c = counters_;
  c.decoder = config_.protocol == EyeProtocol::Iscan ? iscan_.counters() : asl_.counters();
  c.bytesReceived = c.decoder.bytesFed;
  c.bytesDiscarded = c.decoder.bytesDiscarded;
  c.resyncs = c.decoder.resyncs;
  c.recordsLost = c.framesMissed + loss_.lost();
  return c;
}

device::State Session::state() const {
  if (hungUp_) return device::State::Failed;
  if (!started_) return counters_.startsSent + counters_.stopsSent > 0 || seenLocks_ > 0
                            ? device::State::Stopped
                            : device::State::Idle;
  if (locked()) return device::State::Running;
  return seenLocks_ > 0 ? device::State::Recovering : device::State::Starting;
}

std::string_view Session::stateText() const {
  return started_ ? (locked() ? "streaming" : "hunting") : "stopped";
}

Status Session::writeByte(std::uint8_t value) {
  if (!host_.isOpen()) return {Errc::Closed, "the eye tracker link is closed"};
  const std::array<std::uint8_t, 1> b{value};
  host_.write(b);
  return Status::ok();
}

Status Session::start() {
  if (Status s = validate(config_); !s) return s;
  if (!host_.isOpen()) return {Errc::Closed, "the eye tracker link is closed"};
  if (linkLoss_.reconnecting(counters_)) {
    emitEvent(EventCode::Reconnected, host_.name() + " is back; starting the tracker again");
  }
  if (Status s = host_.setLineSettings(lineSettings()); !s) {
    if (s.code() != Errc::Unsupported) return s;
    // A TCP link has no UART to set; the far end's serial server does.
    emitEvent(EventCode::LinkWarning, "line settings not set: " + s.reason());
  }
  if (config_.protocol == EyeProtocol::Iscan) {
    if (config_.purgeBeforeStart) {
      // §6 pitfall 9: stop, then purge what is buffered, then start.
      if (Status s = writeByte(config_.commands.stop); !s) return s;
      ++counters_.stopsSent;
      if (Status s = host_.flushInput(); !s && s.code() != Errc::Unsupported) {
        emitEvent(EventCode::LinkWarning, "input not purged: " + s.reason());
      }
      iscan_.reset();
    }
    if (Status s = writeByte(config_.commands.start); !s) return s;  // §2.5
    ++counters_.startsSent;
  }
  started_ = true;
  hungUp_ = false;
  startedAt_ = executor_.now();
  if (config_.protocol == EyeProtocol::Iscan && config_.rateHz && *config_.rateHz > 0)
    loss_.setPeriod(fromSeconds(1.0 / *config_.rateHz));
  emitEvent(EventCode::Started,
            config_.protocol == EyeProtocol::Iscan
                ? "start byte sent, " + lineSettings().toString()
                : "listening, " + lineSettings().toString() + " (ASL streams without commands)");
  if (config_.watchdogTimeout > Duration::zero()) {
    armWatchdog(executor_.now() + config_.watchdogTimeout);
  }
  return Status::ok();
}

Status Session::stop() {
  watchdog_.cancel();
  const bool was = started_;
  started_ = false;
  loss_.pause();  // a deliberate pause is not a loss
  if (config_.protocol == EyeProtocol::Iscan) {
    if (Status s = writeByte(config_.commands.stop); !s) return s;  // §2.5
    ++counters_.stopsSent;
  }
  if (was) emitEvent(EventCode::Stopped, "");
  return Status::ok();
}

Status Session::sendMarker(std::uint8_t value) {
  if (config_.protocol != EyeProtocol::Iscan) {
    return {Errc::Unsupported, "the ASL serial stream takes no host bytes (spec §3.1)"};
  }
  if (Status s = checkIscanMarker(value); !s) return s;
  if (Status s = writeByte(value); !s) return s;
  ++counters_.markersSent;
  return Status::ok();
}

void Session::armWatchdog(Instant deadline) {
  watchdog_.armAt(deadline, [this] { watchdogCheck(); });
}

void Session::watchdogCheck() {
  if (!started_) return;
  const Instant now = executor_.now();
  const Instant quietSince =
      lastRecordAt_ && *lastRecordAt_ > startedAt_ ? *lastRecordAt_ : startedAt_;
  // Lazy watchdog: records do not re-arm it; it checks when it fires.
  if (now < quietSince + config_.watchdogTimeout) {
    armWatchdog(quietSince + config_.watchdogTimeout);
    return;
  }
  ++counters_.watchdogExpiries;
  std::string detail = "no record for " + formatDuration(now - quietSince);
  if (config_.protocol == EyeProtocol::Iscan) {
    if (writeByte(config_.commands.start)) {
      ++counters_.startsSent;
      ++counters_.reinitialisations;  // re-sending start is the ISCAN session's re-initialisation
      detail += "; start re-sent";
    }
  }
  emitEvent(EventCode::WatchdogFired, std::move(detail), counters_.watchdogExpiries,
            now - quietSince);
  armWatchdog(now + config_.watchdogTimeout);
}

void Session::emitEvent(EventCode code, std::string text, std::uint64_t count,
                        Duration duration) {
  if (!eventHandler_) return;
  device::Event e = device::makeEvent(eventSpec(code), executor_.now(), std::move(text));
  e.count = count;
  e.duration = duration;
  eventHandler_(e);
}

void Session::noteDecoderState(std::uint64_t locks, std::uint64_t resyncs) {
  // A decoder only loses a lock it holds and only locks when it has none,
  // so its locks and resyncs alternate: lock 1, loss 1, lock 2, ... That
  // fixes the order of the events one receive() produced.
  while (seenLocks_ < locks || seenResyncs_ < resyncs) {
    if (seenLocks_ == seenResyncs_ && seenLocks_ < locks) {
      ++seenLocks_;
      emitEvent(EventCode::Locked, "", seenLocks_);
    } else if (seenResyncs_ < resyncs) {
      ++seenResyncs_;
      emitEvent(EventCode::LockLost, "a header was not where the framing said; hunting",
                seenResyncs_);
    } else {
      seenLocks_ = locks;  // not reachable while the alternation holds
    }
  }
}

void Session::noteFrameNumber(std::uint16_t frame) {
  if (lastFrame_) {
    const auto step = static_cast<std::uint16_t>(frame - *lastFrame_);  // §6 pitfall 13: wraps
    if (step != 1) {
      const std::uint32_t missed = static_cast<std::uint16_t>(step - 1);
      if (step != 0 && missed <= config_.maxFrameGap) {
        counters_.framesMissed += missed;
        emitEvent(EventCode::FramesMissed,
                  "frame " + std::to_string(*lastFrame_) + " -> " + std::to_string(frame), missed);
      } else {
        ++counters_.frameDiscontinuities;
        emitEvent(EventCode::FrameDiscontinuity,
                  "frame " + std::to_string(*lastFrame_) + " -> " + std::to_string(frame));
      }
    }
  }
  lastFrame_ = frame;
}

void Session::receive(bytes::ByteSpan bytes, Instant at) {
  if (config_.protocol == EyeProtocol::Iscan) {
    iscanFrames_.clear();
    iscan_.feed(bytes, at, iscanFrames_);
    // Lock events first: a record delivered in this receive was framed by them.
    noteDecoderState(iscan_.counters().locks, iscan_.counters().resyncs);
    for (const IscanFrame& f : iscanFrames_) {
      deliver(sampleFromIscan(config_.layout, f.packet), f.firstByte, f.lastByte);
    }
    if (const auto n = iscan_.suspectedChannelCount(); n && n != reportedChannelCount_) {
      reportedChannelCount_ = n;
      emitEvent(EventCode::LayoutMismatch,
                "headers recur every " + std::to_string(2 + 2 * *n) + " bytes: the tracker sends " +
                    std::to_string(*n) + " channels, the layout has " +
                    std::to_string(config_.layout.channelCount()) + " (" +
                    config_.layout.toString() +
                    "); set unused DQW channels to blank or fix the layout (spec §6 pitfall 2)",
                *n);
    }
  } else {
    aslFrames_.clear();
    asl_.feed(bytes, at, aslFrames_);
    noteDecoderState(asl_.counters().locks, asl_.counters().resyncs);
    for (const AslFrame& f : aslFrames_) {
      noteFrameNumber(f.record.frame);
      deliver(sampleFromAsl(f.record), f.firstByte, f.lastByte);
    }
  }
}

void Session::deliver(EyeSample sample, Instant firstByte, Instant lastByte) {
  const Instant now = executor_.now();
  lastRecordAt_ = now;
  sample.index = counters_.records++;
  if (started_) loss_.record(firstByte);
  sample.timing.firstByte = firstByte;
  sample.timing.lastByte = lastByte;
  sample.timing.decoded = now;
  if (sample.lossOfTrack) {
    ++counters_.lossOfTrackSamples;
    if (tracking_ || !anySample_) {
      tracking_ = false;
      trackLostAt_ = firstByte;
      ++counters_.trackLosses;
      emitEvent(EventCode::TrackLost, "all tracking values zero");
    }
  } else if (!tracking_) {
    tracking_ = true;
    const Duration lost = trackLostAt_ ? firstByte - *trackLostAt_ : Duration::zero();
    emitEvent(EventCode::TrackRegained, "", 0, lost);
    trackLostAt_.reset();
  }
  anySample_ = true;
  if (sampleHandler_) sampleHandler_(sample);
}

}  // namespace director::eye
