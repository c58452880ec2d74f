// SPDX-License-Identifier: MIT
/// @file
/// @brief What the driver commands (`director flock|glove|eye read`) share:
///        the `--link` opened as a host end (the error told the way every
///        subcommand tells it), the output options, and the run of the
///        session until the user stops it, over the shared device vocabulary.
#pragma once

#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/command.hpp"
#include "apps/director/event_log.hpp"
#include "core/capture/tap.hpp"
#include "core/device/vocabulary.hpp"
#include "io/capture_file.hpp"
#include "io/link_spec.hpp"
#include "io/signals.hpp"

namespace director::app {

/// Opens `text` (an io::LinkSpec) as a host end with `line`. On failure
/// logs why and sets `exitCode` (kExitUsage for a malformed spec,
/// kExitCheckFailed for a port that would not open) and returns nullptr.
inline std::unique_ptr<link::HostEnd> openHostLinkOrExplain(io::RealtimeRunner& runner,
                                                            const std::string& text,
                                                            const link::LineSettings& line,
                                                            int& exitCode) {
  std::string error;
  const auto spec = io::LinkSpec::parse(text, &error);
  if (!spec) {
    spdlog::error("--link {}: {}", text, error);
    exitCode = kExitUsage;
    return nullptr;
  }
  Status status;
  io::HostLinkOptions options;
  // The adapter's latency timer, modem lines an RFC 2217 server keeps, ...
  options.onWarning = [](const std::string& warning) { spdlog::warn("{}", warning); };
  auto end = io::openHostLink(runner, *spec, line, status, options);
  if (!end) {
    spdlog::error("{}: {}", text, status.reason());
    exitCode = kExitCheckFailed;
  }
  return end;
}

/// What every `read` command prints and for how long.
struct ReadOutputOptions {
  double durationSeconds = 0.0;  ///< 0: until SIGINT/SIGTERM
  int every = 1;                 ///< print every Nth sample
  bool quiet = false;            ///< no samples, only events and the summary
  std::string capture;           ///< byte capture of the session to write ("" none)
};

/// A host end that, when asked, records the session's bytes and line
/// events into a capture file (docs/capture-format.md), which `director
/// emulate --replay` plays back to a driver later.
class CapturedHost {
 public:
  /// `path` empty: no capture, the end as it is. Otherwise logs why and
  /// returns false when the file cannot be created.
  bool open(std::unique_ptr<link::HostEnd> inner, const Clock& clock, const std::string& path,
            const std::string& device, const std::string& linkText,
            const link::LineSettings& line) {
    inner_ = std::move(inner);
    if (path.empty()) return true;
    Status status;
    sink_ = io::CaptureFileSink::create(
        path,
        {{"device", device}, {"link", linkText}, {"line", line.toString()},
         {"created-by", "director " + device + " read"}},
        status);
    if (!sink_) {
      spdlog::error("--capture {}: {}", path, status.reason());
      return false;
    }
    tap_ = std::make_unique<capture::TapHostEnd>(*inner_, clock, *sink_);
    return true;
  }
  ~CapturedHost() {
    if (sink_) {
      const std::uint64_t events = sink_->eventsWritten();
      if (const Status s = sink_->close(); !s)
        spdlog::error("capture {}: {}", sink_->path().string(), s.reason());
      else
        spdlog::info("capture {}: {} events", sink_->path().string(), events);
    }
  }
  [[nodiscard]] link::HostEnd& end() { return tap_ ? *tap_ : *inner_; }

 private:
  std::unique_ptr<link::HostEnd> inner_;
  std::unique_ptr<io::CaptureFileSink> sink_;
  std::unique_ptr<capture::TapHostEnd> tap_;
};

/// Adds --duration, --every and --quiet to a `read` subcommand.
inline void addReadOutputOptions(CLI::App& read, ReadOutputOptions& o) {
  read.add_option("--duration", o.durationSeconds,
                  "Stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  read.add_option("--every", o.every, "Print every Nth sample (of each unit)")
      ->check(CLI::PositiveNumber);
  read.add_flag("--quiet", o.quiet, "Print no samples, only events and the summary");
  read.add_option("--capture", o.capture,
                  "Record every byte of the session, both ways, with its instant, to this capture "
                  "file (docs/capture-format.md; replay it with `director emulate --replay`)");
}

/// What a `read` command's run of its session came to.
struct ReadRun {
  Status started;               ///< start()'s answer: nothing ran when it refused
  bool reachedRunning = false;  ///< the session was running (device::State) at least once
  /// Why the run ended before the user stopped it: the session failed
  /// (device::State::Failed: the link hung up or failed, or the device was
  /// refused), with the event that said why. Empty after a healthy run.
  std::optional<std::string> failure;
};

/// The run every `read` shares: the session's events logged at the
/// severity its driver gave them (after `prefix`), start(), then until
/// SIGINT/SIGTERM or `o.durationSeconds`, stop(), and `settle` more (or
/// until `settled()`) so that the bytes that quiet the device go out.
inline ReadRun runForRead(io::RealtimeRunner& runner, device::Session& session,
                          const ReadOutputOptions& o, const std::string& prefix, Duration settle,
                          const std::function<bool()>& settled = {}) {
  ReadRun run;
  std::string lastProblem;
  session.onEvent([&](const device::Event& e) {
    run.reachedRunning = run.reachedRunning || session.state() == device::State::Running;
    logEvent(e, prefix + e.describe());
    if (e.severity >= device::Severity::Warning) lastProblem = e.describe();
    // A failed session stays failed until started again: the read is over.
    if (session.state() == device::State::Failed && !run.failure) {
      run.failure = lastProblem.empty() ? e.describe() : lastProblem;
      runner.stop();
    }
  });
  run.started = session.start();
  if (!run.started) return run;
  Timer end(runner);
  if (o.durationSeconds > 0)
    end.armAfter(fromSeconds(o.durationSeconds), [&] { runner.stop(); });
  io::runUntilSignal(runner);
  (void)session.stop();
  runner.runUntil(settled ? settled : std::function<bool()>([] { return false; }), settle);
  std::cout.flush();
  return run;
}

/// How a `read` exits: 1 with the reason when the session failed (a link
/// that hung up or failed, a refused device) even at the end of
/// --duration, else 0 when `healthy` (it ran), else 1.
[[nodiscard]] inline int readExitStatus(const ReadRun& run, bool healthy,
                                        const std::string& prefix) {
  if (run.failure) {
    spdlog::error("{}the read failed: {}", prefix, *run.failure);
    return kExitCheckFailed;
  }
  return healthy ? kExitOk : kExitCheckFailed;
}

/// The shared counters in the words of a summary line.
inline std::string countersText(const device::Counters& c) {
  return fmt::format(
      "{} records, {} lost; {} bytes ({} discarded), {} resyncs; {} re-initialisations, {} "
      "watchdog expiries",
      c.records, c.recordsLost, c.bytesReceived, c.bytesDiscarded, c.resyncs, c.reinitialisations,
      c.watchdogExpiries);
}

}  // namespace director::app
