// SPDX-License-Identifier: MIT
/// @file
/// @brief `director view RECORDING.bodydata [--view HOST:PORT] [--allow-remote]`: DataView
///        (thesis 3.4.2). Plays a body-data recording on the graphical body in the browser,
///        coloured by the selected attention model's energy, with play, pause, seek, speed, loop
///        and the model chosen from the page. Prints `viewer http://HOST:PORT/` and serves until SIGINT/SIGTERM.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "core/bms/values.hpp"
#include "io/signals.hpp"
#include "server/viewer/dataview.hpp"
#include "server/viewer/viewer_server.hpp"

namespace director::app {
namespace {

struct ViewOptions {
  std::string file;
  std::string view = "127.0.0.1:" + std::to_string(viewer::kDefaultViewPort);
  bool allowRemote = false;
  std::string webRoot = DIRECTOR_WEB_ROOT;
  std::string model = "kinetic-energy";
  double speed = 1.0;
  bool loop = false;
  bool paused = false;
};

int runView(const ViewOptions& o) {
  viewer::ViewerConfig config;
  std::string error;
  if (!viewer::parseViewAddress(o.view, config.web, error)) {
    spdlog::error("--view: {}", error);
    return kExitUsage;
  }
  const auto model = segment::parseAttentionModel(o.model);
  if (!model) {
    spdlog::error(
        "--model: unknown attention model '{}' (kinetic-energy, momentum, power, "
        "position-kinetic-energy)",
        o.model);
    return kExitUsage;
  }
  if (!(o.speed > 0) || o.speed > viewer::kMaxSpeed) {
    spdlog::error("--speed: {} is not a factor above 0 and at most {}", o.speed, viewer::kMaxSpeed);
    return kExitUsage;
  }
  viewer::LoadedRecording recording;
  if (Status s = viewer::loadRecording(o.file, recording); !s) {
    spdlog::error("{}", s.reason());
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  if (recording.problem) spdlog::warn("{}: {}", o.file, *recording.problem);

  io::RealtimeRunner runner;
  config.web.root = o.webRoot;
  config.hello.mode = viewer::ViewerMode::DataView;
  config.hello.title = recording.file;
  config.web.allowRemote = o.allowRemote;
  viewer::ViewerServer server(runner, config);
  if (Status s = server.start(); !s) {
    spdlog::error("{}", s.reason());
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  warnIfRemote(config.web.address, server.url(),
               "the viewer page: any machine that reaches it sees the recording and drives its "
               "playback");
  viewer::DataViewSinks sinks;
  sinks.frame = [&](const viewer::FrameInputs& f) { server.publishFrame(f); };
  sinks.state = [&](const viewer::DataViewState& s) { server.publishDataView(s); };
  sinks.track = [&](const viewer::TrackView& t) { server.publishTrack(t); };
  const std::size_t frames = recording.frames.size();
  const double duration = recording.durationS();
  const std::string parts = bms::partList(recording.info.available);
  viewer::DataViewPlayer player(runner, std::move(recording),
                                {*model, o.speed, o.loop, !o.paused, 60.0}, std::move(sinks));
  server.setControlHandler([&](const viewer::Request& r) { return player.control(r); });
  player.start();
  std::cout << "viewer " << server.url() << std::endl;
  std::cout << "recording " << o.file << ": " << frames << " updates, " << duration << " s, "
            << parts << "; energy " << o.model << std::endl;
  spdlog::info("DataView: open {} in a browser; Ctrl-C stops", server.url());
  const int rc = io::runUntilSignal(runner);
  player.stop();
  const viewer::ViewerStats stats = server.stats();
  spdlog::info(
      "DataView: {} frames published; {} pages/scripts connected; {} frames replaced "
      "for slow readers",
      stats.framesPublished, stats.web.connectionsAccepted, stats.web.latestReplaced);
  server.stop();
  return rc;
}

}  // namespace

void registerViewCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* sub = root.add_subcommand(
      "view",
      "DataView (thesis 3.4.2): play a body-data recording on the graphical body in the browser, "
      "coloured by motion energy, with play, pause, seek, speed and loop. Prints `viewer URL`.");
  sub->add_option("recording", o->file, "The recording (docs/bodydata-format.md)")->required();
  sub->add_option("--view", o->view,
                  "HOST:PORT the page is served on: loopback or localhost unless --allow-remote "
                  "(port 0: any free port)")
      ->capture_default_str();
  addAllowRemoteFlag(sub, o->allowRemote);
  sub->add_option("--web-root", o->webRoot, "The page's files (the build's web/ folder)")
      ->capture_default_str();
  sub->add_option("--model", o->model,
                  "Attention model of the colouring: kinetic-energy, momentum, power, "
                  "position-kinetic-energy (also selectable in the page)")
      ->capture_default_str();
  sub->add_option("--speed", o->speed, "Playback speed factor")->capture_default_str();
  sub->add_flag("--loop", o->loop, "Start again after the end");
  sub->add_flag("--paused", o->paused, "Start paused at the beginning");
  onChosen(sub, action, [o] { return runView(*o); });
}

}  // namespace director::app
