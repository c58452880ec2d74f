// SPDX-License-Identifier: MIT
/// @file
/// @brief `director emulate --replay CAPTURE`: a device played back from a byte capture on a pty
///        or TCP port (core/capture/replay.hpp): what the device sent, on its original timing,
///        answering the host's commands from the capture where they match (or, with
///        --replay-mode timed, answering nothing). Prints `link replay <path>`, then serves until
///        SIGINT/SIGTERM or, with --exit-at-end, until the capture is played out.
#include <iostream>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/capture/replay.hpp"
#include "io/capture_file.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"
#include "io/signals.hpp"

namespace director::app {
namespace {

struct ReplayOptions {
  std::string capture;
  std::string mode = "answer";
  std::string link = "pty";
  std::string line;
  bool exitAtEnd = false;
};

// The device's line: --line, else the capture's header, else the last
// setting the host chose in it, else 9600 8N1.
std::optional<link::LineSettings> lineFor(const ReplayOptions& o, const capture::Capture& c) {
  if (!o.line.empty()) return link::LineSettings::parse(o.line);
  if (const auto it = c.header.find("line"); it != c.header.end()) {
    if (auto l = link::LineSettings::parse(it->second)) return l;
  }
  std::optional<link::LineSettings> chosen;
  for (const capture::Event& e : c.events) {
    if (e.kind == capture::EventKind::LineSettings) {
      if (auto l = link::LineSettings::parse(e.text())) chosen = l;
    }
  }
  return chosen ? chosen : link::serial8N1(9600);
}

int runReplay(const ReplayOptions& o) {
  Status status;
  const auto cap = io::readCaptureFile(o.capture, status);
  if (!cap) {
    spdlog::error("{}: {}", o.capture, status.reason());
    return status.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  if (cap->problem) spdlog::warn("{}: {} (replaying what came before)", o.capture, *cap->problem);
  const auto line = lineFor(o, *cap);
  if (!line) {
    spdlog::error("--line '{}': expected e.g. '115200 8N1'", o.line);
    return kExitUsage;
  }
  std::string error;
  const auto spec = io::LinkSpec::parse(o.link, &error);
  if (!spec) {
    spdlog::error("--link {}: {}", o.link, error);
    return kExitUsage;
  }
  io::RealtimeRunner runner;
  auto deviceLink = io::openDeviceLink(runner, *spec, *line, status);
  if (!deviceLink) {
    spdlog::error("cannot open {}: {}", spec->toString(), status.reason());
    return kExitCheckFailed;
  }
  const auto mode = o.mode == "timed" ? capture::ReplayMode::Timed : capture::ReplayMode::Answer;
  capture::CaptureReplay replay(runner, deviceLink->device(), *cap, mode);
  replay.onFinished([&] {
    spdlog::info("replay: the capture is played out");
    if (o.exitAtEnd) runner.stop();
  });
  const auto device = cap->header.find("device");
  std::cout << "link replay " << deviceLink->path() << std::endl;
  spdlog::info("replaying {} ({}, {} turns) at {} on {}, {}", o.capture,
               device == cap->header.end() ? std::string("device unknown") : device->second,
               replay.turns().size(), line->toString(), deviceLink->path(),
               mode == capture::ReplayMode::Timed ? "on the capture's timing, answering nothing"
                                                  : "answering the host's commands as captured");
  replay.start();
  const int rc = io::runUntilSignal(runner);
  const capture::ReplayCounters& c = replay.counters();
  spdlog::info(
      "replay: {} turns played ({} skipped), {} bytes sent, {} cut short; {} host bytes, {} "
      "matched no command",
      c.turnsPlayed, c.turnsSkipped, c.bytesSent, c.bytesDropped, c.hostBytes, c.hostUnmatched);
  return rc;
}

}  // namespace

void addEmulateReplayOptions(CLI::App& emulate, Action& action) {
  auto o = std::make_shared<ReplayOptions>();
  emulate.add_option("--replay", o->capture,
                     "Instead of a device model, play back this byte capture (made with `director "
                     "flock|glove|eye read --capture`; docs/capture-format.md § Replay)");
  emulate.add_option("--replay-mode", o->mode,
                     "answer: play each captured answer when the host sends the command it "
                     "answered; timed: everything the device sent on the capture's timing")
      ->check(CLI::IsMember({"answer", "timed"}))
      ->capture_default_str();
  emulate.add_option("--link", o->link,
                     std::string("With --replay, where to serve: ") + std::string(io::kLinkSpecHelp))
      ->capture_default_str();
  emulate.add_option("--line", o->line,
                     "With --replay: the device's line, e.g. '115200 8N1' (default: the capture's)");
  emulate.add_flag("--exit-at-end", o->exitAtEnd,
                   "With --replay: exit once the capture is played out");
  emulate.callback([&emulate, &action, o] {
    const bool device = !emulate.get_subcommands().empty();
    if (o->capture.empty() && !device)
      throw CLI::RequiredError("a device (eye, flock, glove) or --replay CAPTURE");
    if (!o->capture.empty() && device)
      throw CLI::ValidationError("--replay", "replays a capture instead of a device: give one");
    if (!o->capture.empty()) action = [o] { return runReplay(*o); };
  });
}

}  // namespace director::app
