// SPDX-License-Identifier: MIT
/// @file
/// @brief `director play FILE`: serve a body-data recording as if it were live, through the same
///        Body Model Server that serves the live body model.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "io/signals.hpp"
#include "core/bms/values.hpp"
#include "server/bms_client.hpp"
#include "server/bms_server.hpp"
#include "server/playback.hpp"

namespace director::app {
namespace {

struct PlayCommand {
  std::string file;
  std::string listen = "127.0.0.1:" + std::to_string(server::kDefaultPort);
  bool allowRemote = false;
  std::string speed = "1";
  bool loop = false;
  bool waitForClient = false;
  std::size_t maxClients = 32;
  double maxRateHz = 1000.0;
  std::size_t queue = 32;
};

int runPlay(const PlayCommand& o) {
  double speed = 0.0;
  if (o.speed != "max") {
    try {
      std::size_t used = 0;
      speed = std::stod(o.speed, &used);
      if (used != o.speed.size() || !(speed > 0)) throw std::invalid_argument(o.speed);
    } catch (const std::exception&) {
      spdlog::error("--speed '{}' is not a factor above 0 or 'max'", o.speed);
      return kExitUsage;
    }
  }
  const auto endpoint = parseListenOption(o.listen);
  if (!endpoint) return kExitUsage;

  io::RealtimeRunner runner;
  Status status;
  auto playback = server::PlaybackSource::open(runner, o.file, {speed, o.loop}, status);
  if (!playback) {
    spdlog::error("{}", status.reason());
    return kExitUnusable;
  }
  server::ServerConfig config;
  config.address = endpoint->first;
  config.port = endpoint->second;
  config.allowRemote = o.allowRemote;
  config.maxClients = o.maxClients;
  config.session.maxRateMilliHz = bms::toMilliHz(o.maxRateHz);
  config.session.queueRecords = o.queue;
  server::BodyModelServer server(runner, *playback, config);
  status = server.start();
  if (!status) {
    spdlog::error("--listen: {}", status.reason());
    return status.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  warnIfRemote(config.address, server.endpoint(),
               "the Body Model Server: any machine that reaches it reads the recording (up to "
               "--max-clients at once)");
  bool started = false;
  server.setEventHandler([&](const server::ServerEvent& e) {
    switch (e.kind) {
      case server::ServerEvent::Kind::Connected:
        spdlog::info("client {} connected from {}", e.session, e.peer);
        break;
      case server::ServerEvent::Kind::Configured:
        spdlog::info("client {}: {}", e.session, e.detail);
        break;
      case server::ServerEvent::Kind::Closed:
        spdlog::info("client {} closed: {}", e.session, e.detail);
        break;
    }
    if (o.waitForClient && !started && e.kind == server::ServerEvent::Kind::Configured) {
      started = true;
      playback->start();
    }
  });
  if (speed == 0) {
    // As fast as possible, but never faster than the clients read: the next
    // update waits until every queue is empty.
    playback->setReady([&] { return server.drained(); });
    server.setDrainedHandler([&] { playback->resume(); });
  }
  bool stopping = false;
  auto stop = [&](const std::string& reason) {
    if (stopping) return;
    stopping = true;
    server.shutdown(reason, [&] { runner.stop(); });
  };
  std::optional<std::string> problem;
  playback->setEndHandler([&](const std::optional<std::string>& p) {
    problem = p;
    spdlog::info("end of recording after {} updates", playback->published());
    stop("end of recording " + o.file);
  });

  const auto& info = playback->info();
  std::cout << "serving " << o.file << " on " << server.endpoint() << ": "
            << bms::partList(info.available) << ", " << info.nominalRateHz << " Hz, rig '"
            << info.rig << "', subject '" << info.subject << "', speed "
            << (speed == 0 ? std::string("max") : o.speed) << (o.loop ? ", looping" : "")
            << std::endl;
  if (o.waitForClient) {
    spdlog::info("waiting for the first client before playing");
  } else {
    started = true;
    playback->start();
  }

  io::StopSignals signals(runner, [&](std::string_view name) {
    spdlog::info("{}: stopping", name);
    stop("server stopping (" + std::string(name) + ")");
  });
  runner.run();
  const auto stats = server.stats();
  spdlog::info("played {} updates to {} clients; {} records sent, {} dropped for slow readers",
               playback->published(), stats.accepted - stats.refusedFull,
               stats.recordsMade - stats.recordsDropped, stats.recordsDropped);
  if (problem) {
    // A torn tail (a recorder that was stopped) is normal; damage is not.
    if (playback->damaged()) {
      spdlog::error("{}: {} (the {} updates before it were played)", o.file, *problem,
                    playback->published());
      return kExitDamaged;
    }
    spdlog::warn("{}: {}", o.file, *problem);
  }
  return kExitOk;
}

}  // namespace

void registerPlayCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<PlayCommand>();
  CLI::App* sub = root.add_subcommand(
      "play", "Serve a body-data recording as if it were live, on the Body Model Server protocol");
  sub->add_option("file", o->file, "The recording (docs/bodydata-format.md)")->required();
  sub->add_option("--listen", o->listen,
                  "Address and port to serve on: loopback or localhost unless --allow-remote "
                  "(port 0: any free port)")
      ->capture_default_str();
  addAllowRemoteFlag(sub, o->allowRemote);
  sub->add_option("--speed", o->speed,
                  "1 as recorded, N times faster, or max: as fast as the clients read")
      ->capture_default_str();
  sub->add_flag("--loop", o->loop, "Start again after the last update (until SIGINT/SIGTERM)");
  sub->add_flag("--wait-for-client", o->waitForClient,
                "Start playing when the first client has said HELLO");
  sub->add_option("--max-clients", o->maxClients, "Refuse clients beyond this many")
      ->capture_default_str();
  sub->add_option("--max-rate", o->maxRateHz, "Highest stream rate a client may ask for, Hz")
      ->capture_default_str();
  sub->add_option("--queue", o->queue, "Records queued per client before the oldest are dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  onChosen(sub, action, [o] { return runPlay(*o); });
}

}  // namespace director::app
