// SPDX-License-Identifier: MIT
#include "drivers/eyetracker/session.hpp"

#include <array>

namespace director::eye {

std::string_view eyeEventKindName(EyeEventKind kind) {
  switch (kind) {
    case EyeEventKind::Started:
      return "started";
    case EyeEventKind::Stopped:
      return "stopped";
    case EyeEventKind::Locked:
      return "locked";
    case EyeEventKind::LockLost:
      return "lock-lost";
    case EyeEventKind::TrackLost:
      return "track-lost";
    case EyeEventKind::TrackRegained:
      return "track-regained";
    case EyeEventKind::WatchdogFired:
      return "watchdog";
    case EyeEventKind::FramesMissed:
      return "frames-missed";
    case EyeEventKind::FrameDiscontinuity:
      return "frame-discontinuity";
    case EyeEventKind::LayoutMismatch:
      return "layout-mismatch";
    case EyeEventKind::LinkWarning:
      return "link-warning";
    case EyeEventKind::HungUp:
      return "hung-up";
  }
  return "?";
}

EyeSession::EyeSession(Executor& executor, link::HostEnd& host, EyeSessionConfig config)
    : executor_(executor),
      host_(host),
      config_(std::move(config)),
      iscan_(config_.layout, config_.iscan),
      asl_(config_.asl),
      watchdog_(executor) {
  host_.onReceive([this](std::span<const std::uint8_t> b, Instant at) { receive(b, at); });
  host_.onHangup([this](const link::Hangup& h) {
    started_ = false;
    watchdog_.cancel();
    emitEvent(EyeEventKind::HungUp, h.reason);
  });
}

EyeSession::~EyeSession() {
  host_.onReceive({});
  host_.onHangup({});
}

Status EyeSession::validate(const EyeSessionConfig& config) {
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

link::LineSettings EyeSession::lineSettings() const {
  return config_.line.value_or(defaultLineSettings(config_.protocol));
}

bool EyeSession::locked() const {
  return config_.protocol == EyeProtocol::Iscan ? iscan_.locked() : asl_.locked();
}

EyeSessionCounters EyeSession::counters() const {
  EyeSessionCounters c = counters_;
  c.decoder = config_.protocol == EyeProtocol::Iscan ? iscan_.counters() : asl_.counters();
  return c;
}

Status EyeSession::writeByte(std::uint8_t value) {
  if (!host_.isOpen()) return {Errc::Closed, "the eye tracker link is closed"};
  const std::array<std::uint8_t, 1> b{value};
  host_.write(b);
  return Status::ok();
}

Status EyeSession::start() {
  if (Status s = validate(config_); !s) return s;
  if (!host_.isOpen()) return {Errc::Closed, "the eye tracker link is closed"};
  if (Status s = host_.setLineSettings(lineSettings()); !s) {
    if (s.code() != Errc::Unsupported) return s;
    // A TCP link has no UART to set; the far end's serial server does.
    emitEvent(EyeEventKind::LinkWarning, "line settings not set: " + s.reason());
  }
  if (config_.protocol == EyeProtocol::Iscan) {
    if (config_.purgeBeforeStart) {
      // §6 pitfall 9: stop, then purge what is buffered, then start.
      if (Status s = writeByte(config_.commands.stop); !s) return s;
      ++counters_.stopsSent;
      if (Status s = host_.flushInput(); !s && s.code() != Errc::Unsupported) {
        emitEvent(EyeEventKind::LinkWarning, "input not purged: " + s.reason());
      }
      iscan_.reset();
    }
    if (Status s = writeByte(config_.commands.start); !s) return s;  // §2.5
    ++counters_.startsSent;
  }
  started_ = true;
  startedAt_ = executor_.now();
  emitEvent(EyeEventKind::Started,
            config_.protocol == EyeProtocol::Iscan
                ? "start byte sent, " + lineSettings().toString()
                : "listening, " + lineSettings().toString() + " (ASL streams without commands)");
  if (config_.watchdogTimeout > Duration::zero()) {
    armWatchdog(executor_.now() + config_.watchdogTimeout);
  }
  return Status::ok();
}

Status EyeSession::stop() {
  watchdog_.cancel();
  const bool was = started_;
  started_ = false;
  if (config_.protocol == EyeProtocol::Iscan) {
    if (Status s = writeByte(config_.commands.stop); !s) return s;  // §2.5
    ++counters_.stopsSent;
  }
  if (was) emitEvent(EyeEventKind::Stopped, "");
  return Status::ok();
}

Status EyeSession::sendMarker(std::uint8_t value) {
  if (config_.protocol != EyeProtocol::Iscan) {
    return {Errc::Unsupported, "the ASL serial stream takes no host bytes (spec §3.1)"};
  }
  if (Status s = checkIscanMarker(value); !s) return s;
  if (Status s = writeByte(value); !s) return s;
  ++counters_.markersSent;
  return Status::ok();
}

void EyeSession::armWatchdog(Instant deadline) {
  watchdog_.armAt(deadline, [this] { watchdogCheck(); });
}

void EyeSession::watchdogCheck() {
  if (!started_) return;
  const Instant now = executor_.now();
  const Instant quietSince =
      lastRecordAt_ && *lastRecordAt_ > startedAt_ ? *lastRecordAt_ : startedAt_;
  // Lazy watchdog: records do not re-arm it; it checks when it fires.
  if (now < quietSince + config_.watchdogTimeout) {
    armWatchdog(quietSince + config_.watchdogTimeout);
    return;
  }
  ++counters_.watchdogFires;
  std::string detail = "no record for " + formatDuration(now - quietSince);
  if (config_.protocol == EyeProtocol::Iscan) {
    if (writeByte(config_.commands.start)) {
      ++counters_.startsSent;
      detail += "; start re-sent";
    }
  }
  emitEvent(EyeEventKind::WatchdogFired, std::move(detail), counters_.watchdogFires,
            now - quietSince);
  armWatchdog(now + config_.watchdogTimeout);
}

void EyeSession::emitEvent(EyeEventKind kind, std::string detail, std::uint64_t count,
                           Duration duration) {
  if (!eventHandler_) return;
  eventHandler_(EyeEvent{kind, executor_.now(), std::move(detail), count, duration});
}

void EyeSession::noteDecoderState(std::uint64_t locks, std::uint64_t resyncs) {
  // A decoder only loses a lock it holds and only locks when it has none,
  // so its locks and resyncs alternate: lock 1, loss 1, lock 2, ... That
  // fixes the order of the events one receive() produced.
  while (seenLocks_ < locks || seenResyncs_ < resyncs) {
    if (seenLocks_ == seenResyncs_ && seenLocks_ < locks) {
      ++seenLocks_;
      emitEvent(EyeEventKind::Locked, "", seenLocks_);
    } else if (seenResyncs_ < resyncs) {
      ++seenResyncs_;
      emitEvent(EyeEventKind::LockLost, "a header was not where the framing said; hunting",
                seenResyncs_);
    } else {
      seenLocks_ = locks;  // not reachable while the alternation holds
    }
  }
}

void EyeSession::noteFrameNumber(std::uint16_t frame) {
  if (lastFrame_) {
    const auto step = static_cast<std::uint16_t>(frame - *lastFrame_);  // §6 pitfall 13: wraps
    if (step != 1) {
      const std::uint32_t missed = static_cast<std::uint16_t>(step - 1);
      if (step != 0 && missed <= config_.maxFrameGap) {
        counters_.framesMissed += missed;
        emitEvent(EyeEventKind::FramesMissed,
                  "frame " + std::to_string(*lastFrame_) + " -> " + std::to_string(frame), missed);
      } else {
        ++counters_.frameDiscontinuities;
        emitEvent(EyeEventKind::FrameDiscontinuity,
                  "frame " + std::to_string(*lastFrame_) + " -> " + std::to_string(frame));
      }
    }
  }
  lastFrame_ = frame;
}

void EyeSession::receive(bytes::ByteSpan bytes, Instant at) {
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
      emitEvent(EyeEventKind::LayoutMismatch,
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

void EyeSession::deliver(EyeSample sample, Instant firstByte, Instant lastByte) {
  const Instant now = executor_.now();
  lastRecordAt_ = now;
  sample.index = counters_.samples++;
  sample.timing.firstByte = firstByte;
  sample.timing.lastByte = lastByte;
  sample.timing.decoded = now;
  if (sample.lossOfTrack) {
    ++counters_.lossOfTrackSamples;
    if (tracking_ || !anySample_) {
      tracking_ = false;
      trackLostAt_ = firstByte;
      ++counters_.trackLosses;
      emitEvent(EyeEventKind::TrackLost, "all tracking values zero");
    }
  } else if (!tracking_) {
    tracking_ = true;
    const Duration lost = trackLostAt_ ? firstByte - *trackLostAt_ : Duration::zero();
    emitEvent(EyeEventKind::TrackRegained, "", 0, lost);
    trackLostAt_.reset();
  }
  anySample_ = true;
  if (sampleHandler_) sampleHandler_(sample);
}

}  // namespace director::eye
