// SPDX-License-Identifier: MIT
/// @file
/// @brief `director glove read`: the CyberGlove driver session
///        (docs/cyberglove.md) against a real glove or an emulator, printing
///        its identification, samples, events and a summary. For bringing
///        up one glove by hand; `director serve` runs both.
#include <iostream>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/host_link.hpp"
#include "drivers/cyberglove/session.hpp"
#include "io/link_spec.hpp"

namespace director::app {
namespace {

struct GloveReadOptions {
  std::string link;
  std::string hand;  ///< empty: accept either
  std::string mode = "stream";
  std::uint32_t baud = 115200;
  double rateHz = 85.0;
  bool noTimestamp = false;
  bool noStatus = false;
  bool noFilter = false;
  bool reset = false;
  ReadOutputOptions output;
};

std::string sampleLine(const glove::Sample& s) {
  std::string line = fmt::format("{:.6f} glove {} #{}", toSeconds(s.timing.lastByte),
                                 glove::handName(s.hand), s.sequence);
  line += " raw";
  for (std::uint8_t v : s.values()) line += fmt::format(" {}", v);
  if (s.deviceTime) line += fmt::format(" device_s {:.6f}", toSeconds(kTimeZero + *s.deviceTime));
  if (s.status) {
    line += fmt::format(" plugged {} switch {} light {}", int(s.status->plugged),
                        int(s.status->switchOn), int(s.status->lightOn));
  }
  if (!s.plugged()) line += " UNPLUGGED";
  if (s.errors.has(glove::ErrorCode::SamplingTooFast)) line += " SAMPLING-TOO-FAST";
  return line;
}

int runGloveRead(const GloveReadOptions& o) {
  glove::SessionConfig config;
  config.name = o.hand.empty() ? "glove" : "glove-" + o.hand;
  if (!o.hand.empty()) config.expectedHand = glove::parseHand(o.hand);
  config.line = link::serial8N1(o.baud);
  config.mode = o.mode == "poll" ? glove::SessionMode::Poll : glove::SessionMode::Stream;
  config.rateHz = o.rateHz;
  config.timestamp = !o.noTimestamp;
  config.statusByte = !o.noStatus;
  config.filter = !o.noFilter;
  config.resetOnStart = o.reset;

  io::RealtimeRunner runner;
  int rc = kExitOk;
  CapturedHost host;
  auto end = openHostLinkOrExplain(runner, o.link, config.line, rc);
  if (!end) return rc;
  if (!host.open(std::move(end), runner, o.output.capture, "glove", o.link, config.line))
    return kExitCheckFailed;

  glove::Session session(runner, host.end(), config);
  session.onSample([&](const glove::Sample& s) {
    if (!o.output.quiet && s.sequence % static_cast<std::uint64_t>(o.output.every) == 0)
      std::cout << sampleLine(s) << "\n";
  });
  // Let Ctrl-C go out and `03 00` come back (§10 step 8) before closing.
  const ReadRun run = runForRead(runner, session, o.output, config.name + ": ", 300ms, [&] {
    return session.protocolState() != glove::SessionState::Stopping;
  });
  if (!run.started) {
    spdlog::error("{}: {}", config.name, run.started.reason());
    return kExitCheckFailed;
  }
  const glove::ProtocolCounters c = session.protocolCounters();
  spdlog::info("{}: {}; {} with error flags; {} initialisation attempts ({} failed), {} reply timeouts",
               config.name, countersText(c), c.samplesWithErrors, c.attempts, c.attemptsFailed,
               c.replyTimeouts);
  return readExitStatus(run, run.reachedRunning, config.name + ": ");
}

}  // namespace

void registerGloveCommand(CLI::App& root, Action& action) {
  CLI::App* gloveApp = root.add_subcommand("glove", "CyberGlove driver");
  gloveApp->require_subcommand(1);
  auto o = std::make_shared<GloveReadOptions>();
  CLI::App* read = gloveApp->add_subcommand(
      "read",
      "Open, identify and configure one glove (real or emulated), then print one line per "
      "sample until SIGINT/SIGTERM or --duration: time (s), hand, sequence, raw sensor bytes in "
      "glove order, device time, status");
  read->add_option("--link", o->link,
                   std::string("The glove's port: ") + std::string(io::kLinkSpecHelp))
      ->required();
  read->add_option("--hand", o->hand, "Refuse a glove of the other hand (ports swapped)")
      ->check(CLI::IsMember({"left", "right"}));
  read->add_option("--mode", o->mode, "stream (S), or poll (G on a host timer)")
      ->check(CLI::IsMember({"stream", "poll"}))
      ->capture_default_str();
  read->add_option("--baud", o->baud, "The CGIU's baud")->capture_default_str();
  read->add_option("--rate", o->rateHz, "Records per second (stream: the T period)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  read->add_flag("--no-timestamp", o->noTimestamp, "Records without the 5-byte timestamp (D 0)");
  read->add_flag("--no-status", o->noStatus, "Records without the status byte (U 0)");
  read->add_flag("--no-filter", o->noFilter, "Turn the CGIU's digital filter off (F 0)");
  read->add_flag("--reset", o->reset, "Reset the CGIU (Ctrl-R) before identifying it");
  addReadOutputOptions(*read, o->output);
  onChosen(read, action, [o] { return runGloveRead(*o); });
}

}  // namespace director::app
