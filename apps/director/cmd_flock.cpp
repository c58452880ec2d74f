// SPDX-License-Identifier: MIT
/// @file
/// @brief `director flock read`: the Flock of Birds driver session against a
///        real flock (serial port, USB-serial adapter) or an emulator (pty,
///        TCP), printing its samples, events and a summary.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/host_link.hpp"
#include "drivers/flock_of_birds/session.hpp"
#include "io/link_spec.hpp"

namespace director::app {
namespace {

struct ReadOptions {
  std::vector<std::string> links;
  int birds = 4;
  bool standalone = false;
  bool erc = false;
  std::string ports = "one";
  std::string mode = "stream";
  std::string format = "position-angles";
  std::string hemisphere = "forward";
  std::string quaternion = "matrix";
  std::uint32_t baud = 115200;
  double rateHz = 100.0;
  int reportRate = 1;
  double watchdogSeconds = 0.25;
  ReadOutputOptions output;
};

std::string sampleLine(const fob::Sample& s) {
  std::string line = fmt::format("{:.6f} bird {}", toSeconds(s.timing.lastByte), s.address);
  if (s.positionIn) {
    const auto& p = *s.positionIn;
    line += fmt::format(" pos_in {:.3f} {:.3f} {:.3f}", p[0], p[1], p[2]);
  }
  if (s.angles) {
    line += fmt::format(" azelro_deg {:.2f} {:.2f} {:.2f}", s.angles->azimuthDeg,
                        s.angles->elevationDeg, s.angles->rollDeg);
  }
  if (s.matrix) {
    line += " M";
    for (double v : *s.matrix) line += fmt::format(" {:.4f}", v);
  }
  if (s.quaternion) {
    line += fmt::format(" q {:.4f} {:.4f} {:.4f} {:.4f}", s.quaternion->q0, s.quaternion->q1,
                        s.quaternion->q2, s.quaternion->q3);
  }
  if (s.button) line += fmt::format(" button 0x{:02X}", *s.button);
  if (s.metal) line += fmt::format(" metal {}", *s.metal);
  return line;
}

int runRead(const ReadOptions& o) {
  using namespace fob;
  SessionConfig config;
  config.configuration = o.standalone            ? Configuration::Standalone
                         : o.ports == "per-bird" ? Configuration::FlockPortPerBird
                                                 : Configuration::FlockOnePort;
  config.birds = o.standalone ? 1 : o.birds;
  config.erc = o.erc;
  config.mode = o.mode == "point" ? DataMode::Point : DataMode::Stream;
  const auto format = parseFormat(o.format);
  const auto hemisphere = parseHemisphere(o.hemisphere);
  if (!format || !hemisphere) {
    spdlog::error("unknown {} '{}'", format ? "hemisphere" : "format",
                  format ? o.hemisphere : o.format);
    return kExitUsage;
  }
  config.format = *format;
  config.hemisphere = *hemisphere;
  config.quaternionConvention = *parseQuaternionConvention(o.quaternion);
  config.line = link::serial8N1(o.baud);
  if (o.rateHz > 0) config.measurementRateHz = o.rateHz;
  config.reportRate = o.reportRate;
  config.watchdogTimeout = fromSeconds(o.watchdogSeconds);
  if (Status st = validate(config, o.links.size()); !st) {
    spdlog::error("{}", st.reason());
    return kExitUsage;
  }

  io::RealtimeRunner runner;
  // One capture per port: FILE for one port, FILE.<n> (n from 1) for several.
  std::vector<std::unique_ptr<CapturedHost>> ends;
  std::vector<link::HostEnd*> ports;
  for (std::size_t i = 0; i < o.links.size(); ++i) {
    const std::string& text = o.links[i];
    int rc = kExitOk;
    auto end = openHostLinkOrExplain(runner, text, config.line, rc);
    if (!end) return rc;
    std::string capturePath = o.output.capture;
    if (!capturePath.empty() && o.links.size() > 1) capturePath += "." + std::to_string(i + 1);
    auto host = std::make_unique<CapturedHost>();
    if (!host->open(std::move(end), runner, capturePath, "flock", text, config.line))
      return kExitCheckFailed;
    ports.push_back(&host->end());
    ends.push_back(std::move(host));
  }

  Session session(runner, ports, config);
  session.onSample([&](const Sample& s) {
    if (!o.output.quiet && s.sequence % static_cast<std::uint64_t>(o.output.every) == 0)
      std::cout << sampleLine(s) << "\n";
  });
  // Let STREAM STOP and SLEEP go out before closing.
  const ReadRun run = runForRead(runner, session, o.output, "", 50ms);
  if (!run.started) {
    spdlog::error("{}", run.started.reason());
    return kExitCheckFailed;
  }
  for (const BirdCounters& b : session.birdCounters()) {
    spdlog::info("bird {}: {} records, {} lost", b.address, b.records, b.recordsLost);
  }
  const ProtocolCounters c = session.protocolCounters();
  spdlog::info("{}; {} initialisations, {} device errors", countersText(c), c.initialisations,
               c.deviceErrors);
  return readExitStatus(run, run.reachedRunning, "");
}

}  // namespace

void registerFlockCommand(CLI::App& root, Action& action) {
  CLI::App* flock = root.add_subcommand("flock", "Ascension Flock of Birds driver");
  flock->require_subcommand(1);
  auto o = std::make_shared<ReadOptions>();
  CLI::App* read = flock->add_subcommand(
      "read",
      "Reset and initialise a flock (real or emulated), then print one line per sample until "
      "SIGINT/SIGTERM or --duration: time (s), bird, position (in, transmitter frame), "
      "orientation");
  read->add_option("--link", o->links,
                   std::string("The flock's port: ") + std::string(io::kLinkSpecHelp) +
                       ". With --ports per-bird, one per unit in address order (the ERC's first).")
      ->required();
  read->add_option("--birds", o->birds, "Birds with sensors")
      ->check(CLI::Range(1, 126))
      ->capture_default_str();
  read->add_flag("--standalone", o->standalone, "One standalone bird (FBB address 0)");
  read->add_flag("--erc,--ert", o->erc, "An extended-range controller at FBB address 1");
  read->add_option("--ports", o->ports,
                   "one: through the master in group mode; per-bird: a port per unit")
      ->check(CLI::IsMember({"one", "per-bird"}))
      ->capture_default_str();
  read->add_option("--mode", o->mode, "stream, or point (one POINT request per measurement)")
      ->check(CLI::IsMember({"stream", "point"}))
      ->capture_default_str();
  read->add_option("--format", o->format,
                   "position, angles, matrix, position-angles, position-matrix, quaternion, "
                   "position-quaternion")
      ->capture_default_str();
  read->add_option("--hemisphere", o->hemisphere, "forward, aft, upper, lower, left, right")
      ->capture_default_str();
  read->add_option("--quaternion", o->quaternion, "Quaternion convention (§5.4): matrix or sensor")
      ->check(CLI::IsMember({"matrix", "sensor"}))
      ->capture_default_str();
  read->add_option("--baud", o->baud, "The flock's DIP-switch baud")->capture_default_str();
  read->add_option("--rate", o->rateHz, "Measurement rate to set, Hz (0: leave as it is)")
      ->capture_default_str();
  read->add_option("--report-rate", o->reportRate, "Records every N measurement cycles (1..127)")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  read->add_option("--watchdog", o->watchdogSeconds,
                   "Reset the flock after this long without a record (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  addReadOutputOptions(*read, o->output);
  onChosen(read, action, [o] { return runRead(*o); });
}

}  // namespace director::app
