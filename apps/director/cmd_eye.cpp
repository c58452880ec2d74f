// SPDX-License-Identifier: MIT
/// @file
/// @brief `director eye read`: the eye-tracker driver session
///        (docs/eyetracker.md) against a real tracker or an emulator,
///        printing its samples, events and a summary. For bringing up the
///        tracker by hand; `director serve` runs it with the rest of the rig.
#include <iostream>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/host_link.hpp"
#include "drivers/eyetracker/session.hpp"
#include "io/link_spec.hpp"

namespace director::app {
namespace {

struct EyeReadOptions {
  std::string link;
  std::string protocol = "iscan";
  std::string channels = "pupil_h,pupil_v,cr_h,cr_v";
  std::string commands = "dqw";
  std::uint32_t baud = 0;  ///< 0: the protocol's default
  double watchdogSeconds = 0.5;
  ReadOutputOptions output;
};

std::string vectorText(const char* name, const std::optional<eye::EyeVector>& v) {
  return v ? fmt::format(" {} {:.1f} {:.1f}", name, v->h, v->v) : std::string();
}

std::string sampleLine(const eye::EyeSample& s) {
  std::string line = fmt::format("{:.6f} eye #{}", toSeconds(s.timing.lastByte), s.index);
  if (s.lossOfTrack) return line + " LOSS-OF-TRACK";
  line += vectorText("pupil_px", s.pupil);
  line += vectorText("cr_px", s.cornealReflection);
  line += vectorText("pcr_px", s.pupilMinusCr);
  line += vectorText("gaze", s.pointOfGaze);
  if (s.pupilDiameter) line += fmt::format(" pupil_diameter {:.1f}", *s.pupilDiameter);
  if (s.frameNumber) line += fmt::format(" frame {}", *s.frameNumber);
  if (s.marker) line += fmt::format(" marker {}", *s.marker);
  return line;
}

int runEyeRead(const EyeReadOptions& o) {
  eye::SessionConfig config;
  const auto protocol = eye::parseEyeProtocol(o.protocol);
  const auto commands = eye::parseIscanCommandBytes(o.commands);
  if (!protocol || !commands) {
    spdlog::error("unknown {} '{}'", protocol ? "--commands" : "--protocol",
                  protocol ? o.commands : o.protocol);
    return kExitUsage;
  }
  config.protocol = *protocol;
  config.commands = *commands;
  Status status;
  const auto layout = eye::IscanLayout::parse(o.channels, &status);
  if (!layout) {
    spdlog::error("--channels: {}", status.reason());
    return kExitUsage;
  }
  config.layout = *layout;
  if (o.baud != 0) config.line = link::serial8N1(o.baud);
  config.watchdogTimeout = fromSeconds(o.watchdogSeconds);
  if (Status st = eye::Session::validate(config); !st) {
    spdlog::error("{}", st.reason());
    return kExitUsage;
  }

  io::RealtimeRunner runner;
  int rc = kExitOk;
  const link::LineSettings line = config.line.value_or(eye::defaultLineSettings(*protocol));
  CapturedHost host;
  auto end = openHostLinkOrExplain(runner, o.link, line, rc);
  if (!end) return rc;
  if (!host.open(std::move(end), runner, o.output.capture, "eye", o.link, line))
    return kExitCheckFailed;

  eye::Session session(runner, host.end(), config);
  std::uint64_t samples = 0;
  session.onSample([&](const eye::EyeSample& s) {
    ++samples;
    if (!o.output.quiet && s.index % static_cast<std::uint64_t>(o.output.every) == 0)
      std::cout << sampleLine(s) << "\n";
  });
  const ReadRun run = runForRead(runner, session, o.output, "eye: ", 50ms);  // the stop byte
  if (!run.started) {
    spdlog::error("eye: {}", run.started.reason());
    return kExitCheckFailed;
  }
  const eye::ProtocolCounters c = session.protocolCounters();
  spdlog::info("eye: {}; {} loss-of-track samples, {} track losses, {} frames missed",
               countersText(c), c.lossOfTrackSamples, c.trackLosses, c.framesMissed);
  return readExitStatus(run, samples > 0, "eye: ");
}

}  // namespace

void registerEyeCommand(CLI::App& root, Action& action) {
  CLI::App* eyeApp = root.add_subcommand("eye", "Eye tracker driver (ISCAN Raw Binary, ASL)");
  eyeApp->require_subcommand(1);
  auto o = std::make_shared<EyeReadOptions>();
  CLI::App* read = eyeApp->add_subcommand(
      "read",
      "Start the tracker's output (ISCAN) or listen (ASL), then print one line per record until "
      "SIGINT/SIGTERM or --duration: time (s), index, pupil and corneal-reflection offsets (px), "
      "their difference, or loss of track");
  read->add_option("--link", o->link,
                   std::string("The tracker's port: ") + std::string(io::kLinkSpecHelp))
      ->required();
  read->add_option("--protocol", o->protocol, "iscan or asl")
      ->check(CLI::IsMember({"iscan", "asl"}))
      ->capture_default_str();
  read->add_option("--channels", o->channels,
                   "ISCAN channels the tracker is set to send, in DQW order")
      ->capture_default_str();
  read->add_option("--commands", o->commands,
                   "ISCAN start/stop bytes: dqw (0x84/0x88) or alternate (0x80/0x81)")
      ->check(CLI::IsMember({"dqw", "alternate"}))
      ->capture_default_str();
  read->add_option("--baud", o->baud, "Line speed (8N1); default 115200 (iscan) or 57600 (asl)");
  read->add_option("--watchdog", o->watchdogSeconds,
                   "Re-send start after this long without a record (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  addReadOutputOptions(*read, o->output);
  onChosen(read, action, [o] { return runEyeRead(*o); });
}

}  // namespace director::app
