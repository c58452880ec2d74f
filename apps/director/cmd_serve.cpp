// SPDX-License-Identifier: MIT
/// @file
/// @brief `director serve --rig RIG.yaml [--emulate] [--listen HOST:PORT] [--allow-remote]
///        [--motion NAME|FILE] [--calibration FILE]`: the Body Model Server on a rig
///        (docs/rig.md). Prints `listening HOST:PORT` and `link <device> <spec> <path>` per link,
///        then a status line per device every second; logs device events; stops cleanly on
///        SIGINT/SIGTERM.
#include <iostream>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/event_log.hpp"
#include "apps/director/listen.hpp"
#include "apps/director/rig_setup.hpp"
#include "io/signals.hpp"
#include "rig/live/live_rig.hpp"
#include "server/bms_client.hpp"

namespace director::app {
namespace {

struct ServeOptions {
  std::string rig;
  bool emulate = false;
  std::string listen = "127.0.0.1:" + std::to_string(server::kDefaultPort);
  bool allowRemote = false;
  std::string motion = "idle";
  std::string calibration;
  double statusSeconds = 1.0;
  std::size_t maxClients = 32;
  std::uint64_t seed = 1;
};

int runServe(const ServeOptions& o) {
  RigSetup setup;
  if (!prepareRig({o.rig, o.emulate, o.motion, o.calibration}, &setup)) return kExitUsage;
  // HOST:0 picks a free port (printed on the `listening` line).
  const auto endpoint = parseListenOption(o.listen);
  if (!endpoint) return kExitUsage;
  const rig::RigFile& rigFile = setup.rigFile;
  motion::ScriptedSubject& subject = *setup.subject;

  io::RealtimeRunner runner;
  // The script's time 0 is now, so `start: 5` in a motion script is 5 s
  // after the server starts (not 5 s after the machine booted).
  subject.setStart(runner.now());
  rig::LiveRigOptions options;
  options.server.address = endpoint->first;
  options.server.port = endpoint->second;
  options.server.allowRemote = o.allowRemote;
  options.server.maxClients = o.maxClients;
  options.seed = o.seed;
  options.onLinkWarning = [](const std::string& device, const std::string& warning) {
    spdlog::warn("{}: {}", device, warning);
  };
  rig::LiveRig live(runner, rigFile, subject, setup.calibration, options);
  if (Status s = live.start(); !s) {
    spdlog::error("{}", s.reason());
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  warnIfRemote(endpoint->first, live.endpoint(),
               "the Body Model Server: any machine that reaches it reads the body data (up to "
               "--max-clients at once)");
  std::cout << "listening " << live.endpoint() << "\n";
  for (const rig::LiveLink& l : live.links()) {
    std::cout << "link " << l.device << " " << l.spec << " " << l.path << "\n";
  }
  std::cout.flush();
  spdlog::info("rig '{}': model updates {}; calibration: {}; emulated motion: {}", rigFile.name,
               modelUpdateText(rigFile), setup.calibrationName,
               setup.anyEmulated ? setup.motionName : "none");
  live.layer().onDeviceEvent([](const device::Event& e) {
    logEvent(e, fmt::format("{} {}", e.device, e.describe()));
  });
  if (live.server()) {
    live.server()->setEventHandler([](const server::ServerEvent& e) {
      const char* what = e.kind == server::ServerEvent::Kind::Connected    ? "connected"
                         : e.kind == server::ServerEvent::Kind::Configured ? "configured"
                                                                           : "closed";
      spdlog::info("client {} {} {}{}", e.session, e.peer, what,
                   e.detail.empty() ? "" : ": " + e.detail);
    });
  }
  PeriodicTimer statusTimer(runner);
  if (o.statusSeconds > 0) {
    statusTimer.startHz(runner.now() + fromSeconds(o.statusSeconds), 1.0 / o.statusSeconds,
                        [&](std::int64_t, Instant) {
                          for (const rig::DeviceStatus& s : live.layer().status())
                            std::cout << deviceStatusLine(s) << "\n";
                          std::cout.flush();
                        });
  }
  io::StopSignals signals(runner, [&](std::string_view name) {
    spdlog::info("{}: stopping", name);
    statusTimer.stop();
    live.stop("server stopping (" + std::string(name) + ")", [&] { runner.stop(); });
  });
  runner.run();
  for (const rig::DeviceStatus& s : live.layer().status()) spdlog::info("{}", deviceStatusLine(s));
  if (live.server()) {
    const auto stats = live.server()->stats();
    spdlog::info("served {} clients; {} records sent, {} dropped for slow readers",
                 stats.accepted - stats.refusedFull, stats.recordsMade - stats.recordsDropped,
                 stats.recordsDropped);
  }
  return kExitOk;
}

}  // namespace

void registerServeCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* sub = root.add_subcommand(
      "serve",
      "The Body Model Server on a rig: drivers, device layer and body model, served to BMS "
      "clients (docs/rig.md). Prints `listening HOST:PORT` and one `link` line per device.");
  sub->add_option("--rig", o->rig, "Rig file (e.g. scenarios/rig-thesis.yaml)")->required();
  sub->add_flag("--emulate", o->emulate,
                "Run every device on a built-in emulator (on a pty), whatever the rig file says");
  sub->add_option("--listen", o->listen,
                  "Address and port to serve on: loopback or localhost unless --allow-remote "
                  "(port 0: any free port)")
      ->capture_default_str();
  addAllowRemoteFlag(sub, o->allowRemote);
  sub->add_option("--motion", o->motion,
                  "What the emulated subject does: a built-in motion (`director motion list`), "
                  "a motion-script file or a body-data recording (`director record`)")
      ->capture_default_str();
  sub->add_option("--calibration", o->calibration,
                  "Subject calibration file (overrides the rig file's `calibration:`)");
  sub->add_option("--status", o->statusSeconds,
                  "Print each device's status every this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--max-clients", o->maxClients, "Refuse clients beyond this many")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the emulators' noise")->capture_default_str();
  onChosen(sub, action, [o] { return runServe(*o); });
}

}  // namespace director::app
