// SPDX-License-Identifier: MIT
/// @file
/// @brief `director live --rig RIG [--emulate] [--motion M] [--transcript T | --stdin |
///        --speech WAV | --mic [DEV]] [--segmenter F] [--listen H:P] [--view H:P]
///        [--allow-remote] [--bee tcp:H:P]`: the whole system of thesis Figure 4.1 in
///        real time. The rig, the body model and the Body Model Server; the master controller fed
///        by a BMS client session over TCP (or in process); the creatures at 60 Hz; the bee in
///        process or in a `director bee` process; speech from a transcript on the wall clock,
///        from audio through the recogniser (a file played on the wall clock, a microphone), from
///        standard input and from the viewer's text box; every decision as a JSON line on
///        stdout; SIGINT/SIGTERM stop it cleanly (docs/director.md § Live).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/event_log.hpp"
#include "apps/director/listen.hpp"
#include "apps/director/rig_setup.hpp"
#include "apps/director/segmenter_input.hpp"
#include "apps/director/speech_input.hpp"
#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/director/controller.hpp"
#include "core/director/utterance.hpp"
#include "io/file.hpp"
#include "io/line_reader.hpp"
#include "io/signals.hpp"
#include "rig/live/live_rig.hpp"
#include "server/bee/bee_link.hpp"
#include "server/bms_client.hpp"
#include "server/viewer/live_feed.hpp"
#include "server/viewer/viewer_server.hpp"

namespace director::app {
namespace {

struct LiveOptions {
  RigSetupOptions rig;
  std::string listen = "127.0.0.1:" + std::to_string(server::kDefaultPort);
  bool allowRemote = false;  ///< --listen and --view may be non-loopback
  std::string transcript;
  bool stdinLines = false;
  std::string speechFile;  ///< audio played on the wall clock from time 0
  std::string mic;         ///< with micGiven: the ALSA device ("" = default)
  bool micGiven = false;
  speech::RecogniserConfig recogniser;
  std::string segmenter;  ///< empty: the thesis's settings (docs/segmenter-file.md)
  segment::SegmenterConfig segmenterConfig;  ///< read from `segmenter` before the start
  std::string view;  ///< empty: no viewer
  std::string webRoot = DIRECTOR_WEB_ROOT;
  std::string bee;  ///< empty: in process; "tcp:HOST:PORT"
  bool inProcess = false;
  bool beeMode = false;
  double latencyMs = 300.0;
  double seconds = 0.0;
  double statusSeconds = 0.0;
  double streamingTimeout = 20.0;
  std::uint64_t seed = 1;
};

/// The device layer's status in the viewer's words (one vocabulary).
std::vector<viewer::DeviceStatusView> statusViews(rig::DeviceLayer& layer) {
  std::vector<viewer::DeviceStatusView> out;
  for (const rig::DeviceStatus& s : layer.status()) {
    viewer::DeviceStatusView v;
    v.name = s.name;
    v.state = s.state;
    v.rateHz = s.rateHz;
    if (const rig::DeviceAdapter* a = layer.adapter(s.name)) v.nominalHz = a->nominalRateHz();
    v.counters = s.counters;
    v.stale = s.stale;
    out.push_back(std::move(v));
  }
  return out;
}

/// The running system. Everything runs on the runner's one thread.
class LiveSystem {
 public:
  LiveSystem(io::RealtimeRunner& runner, const LiveOptions& o, RigSetup& setup)
      : runner_(runner), o_(o), setup_(setup), statusTimer_(runner), endTimer_(runner) {}

  /// Opens everything; false (logged) when something cannot start.
  int start(const std::string& listenAddress, std::uint16_t listenPort) {
    rig::LiveRigOptions options;
    options.server.address = listenAddress;
    options.server.port = listenPort;
    options.server.allowRemote = o_.allowRemote;
    options.seed = o_.seed;
    options.onLinkWarning = [](const std::string& device, const std::string& warning) {
      spdlog::warn("{}: {}", device, warning);
    };
    setup_.subject->setStart(runner_.now());
    rig_ = std::make_unique<rig::LiveRig>(runner_, setup_.rigFile, *setup_.subject,
                                          setup_.calibration, options);
    if (Status s = rig_->start(); !s) {
      spdlog::error("{}", s.reason());
      return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
    }
    rigStarted_ = true;
    warnIfRemote(listenAddress, rig_->endpoint(),
                 "the Body Model Server: any machine that reaches it reads the body data");
    std::cout << "listening " << rig_->endpoint() << "\n";
    for (const rig::LiveLink& l : rig_->links())
      std::cout << "link " << l.device << " " << l.spec << " " << l.path << "\n";
    rig_->layer().onDeviceEvent(
        [](const device::Event& e) { logEvent(e, fmt::format("{} {}", e.device, e.describe())); });

    if (const int rc = startBee(); rc != kExitOk) return rc;
    control::ControllerConfig config;
    config.startInBeeMode = o_.beeMode;
    config.segmenter = o_.segmenterConfig;
    mc_ = std::make_unique<control::MasterController>(runner_, *link_, config);
    mc_->attach(animator_);
    // The settings the controller's segmenter runs with, read back from it.
    const segment::SegmenterConfig& sc = mc_->segmenter().config();
    std::cout << "segmenter " << segment::attentionModelName(sc.model) << " threshold "
              << sc.threshold.value_or(segment::defaultThreshold(sc.model)) << " "
              << (o_.segmenter.empty() ? std::string("(the thesis's)") : o_.segmenter) << "\n";
    if (const int rc = startViewer(); rc != kExitOk) return rc;
    mc_->setDecisionSink([this](const control::Decision& d) {
      std::cout << control::decisionToJson(d) << std::endl;
      if (feed_) feed_->onDecision(d);
    });
    mc_->setSegmentSink([this](const segment::Segment& s) {
      if (feed_) feed_->onSegment(s);
    });
    animator_.setFrameSink([this](const creatures::AnimationFrame& f) {
      if (feed_) feed_->onAnimationFrame(f);
    });
    typed_.setHandler([this](const control::Utterance& u) { heard(u); });
    if (o_.stdinLines) {
      stdin_ = std::make_unique<io::LineReader>(runner_, STDIN_FILENO);
      Status s = stdin_->start([this](std::string line) { typed_.line(line, runner_.now()); },
                               [](const Status& end) {
                                 if (end)
                                   spdlog::info("standard input closed");
                                 else
                                   spdlog::warn("{}", end.reason());
                               });
      if (!s) {
        spdlog::error("--stdin: {}", s.reason());
        return kExitUsage;
      }
    }
    if (!o_.speechFile.empty() || o_.micGiven) {
      // Loaded now (a few seconds), so time 0 is not late; it hears from time 0.
      Status s;
      recogniser_ = makeCommandRecogniser(o_.recogniser, s);
      if (!recogniser_) {
        spdlog::error("speech: {}", s.reason());
        return kExitCheckFailed;
      }
    }
    std::cout.flush();
    return kExitOk;
  }

  /// Waits for the whole rig to stream (at most --streaming-timeout), then
  /// starts the clock of the words and the motion: time 0. False if the
  /// user stopped it meanwhile.
  bool waitAndBegin() {
    const bool all = rig_->runUntil([this] { return stopping_ || rig_->layer().streaming(); },
                                    fromSeconds(o_.streamingTimeout));
    if (stopping_) return false;
    if (!all) {
      spdlog::warn("not every device is streaming after {} s; starting anyway",
                   o_.streamingTimeout);
    }
    const Instant origin = runner_.now();
    setup_.subject->setStart(origin);
    if (!o_.transcript.empty()) {
      Status status;
      auto words =
          control::parseTranscript(io::readTextFile(o_.transcript, status), status, origin);
      transcript_ = std::make_unique<control::TranscriptPlayer>(runner_, std::move(words),
                                                                fromSeconds(o_.latencyMs / 1000.0));
      transcript_->setHandler([this](const control::Utterance& u) { heard(u); });
      transcript_->start();
    }
    if (recogniser_ && !startSpeech(origin)) {
      failed_ = true;
      return false;
    }
    if (o_.inProcess) {
      rig_->layer().onFrame([this](const body::BodyFrame& f) { bodyFrame(f); });
    } else {
      bms::ClientSession::Handlers handlers;
      handlers.sample = [this](const bms::BodySample& s) { bodyFrame(s.frame()); };
      handlers.ended = [this](const Status& why) {
        if (!stopping_) spdlog::warn("BMS client session ended: {}", why.reason());
      };
      Status cs;
      client_ = rig_->connect(
          bms::SessionConfig{body::kMaskAll, bms::toMilliHz(setup_.rigFile.everyFrameClientHz()),
                             bms::Mode::Stream},
          std::move(handlers), cs);
      if (!client_) {
        spdlog::error("BMS client: {}", cs.reason());
        failed_ = true;
        return false;
      }
    }
    animator_.start(runner_, origin);
    statusTimer_.startHz(origin + std::chrono::seconds(1), 1.0,
                         [this](std::int64_t, Instant at) { status(at); });
    if (o_.seconds > 0)
      endTimer_.armAt(origin + fromSeconds(o_.seconds), [this] { stop("--seconds"); });
    spdlog::info("time 0: the rig is streaming; words and motion count from now{}",
                 o_.transcript.empty() ? "" : " (transcript " + o_.transcript + ")");
    return true;
  }

  void stop(std::string_view why) {
    if (stopping_) return;
    stopping_ = true;
    spdlog::info("{}: stopping", why);
    statusTimer_.stop();
    endTimer_.cancel();
    animator_.stop();
    transcript_.reset();
    if (stdin_) stdin_->stop();
    if (audio_) audio_->stop();
    if (beeFrames_) beeFrames_->stop();
    if (client_) client_->close();
    if (viewer_) viewer_->stop();
    if (!rigStarted_) {
      finished_ = true;
      return;
    }
    rig_->stop("live system stopping (" + std::string(why) + ")", [this] {
      finished_ = true;
      runner_.stop();
    });
  }

  /// Runs until stop() has finished (at once if it has).
  void runUntilStopped() {
    if (!finished_) runner_.run();
  }

  [[nodiscard]] bool failed() const { return failed_; }

  void summary() const {
    if (!rigStarted_) return;
    for (const rig::DeviceStatus& s : rig_->layer().status())
      spdlog::info("{}", deviceStatusLine(s));
    if (mc_) {
      spdlog::info("{} decisions; {} bee commands sent", mc_->decisions().size(),
                   mc_->history().size());
    }
    if (viewer_) {
      const viewer::ViewerStats v = viewer_->stats();
      spdlog::info("viewer: {} frames, {} pages/scripts connected, {} utterances typed",
                   v.framesPublished, v.web.connectionsAccepted, v.utterances);
    }
  }

 private:
  int startBee() {
    if (o_.bee.empty()) {
      bee_ = std::make_unique<creatures::Bee>();
      animator_.add(*bee_);
      link_ = std::make_unique<control::InProcessBee>(*bee_);
      return kExitOk;
    }
    std::string error;
    const auto endpoint =
        o_.bee.starts_with("tcp:") ? server::parseEndpoint(o_.bee.substr(4), &error) : std::nullopt;
    if (!endpoint) {
      spdlog::error("--bee: '{}' is not tcp:HOST:PORT{}", o_.bee,
                    error.empty() ? "" : ": " + error);
      return kExitUsage;
    }
    Status status;
    auto tcp = beeserver::TcpBeeLink::connect(endpoint->first, endpoint->second, status);
    if (!tcp) {
      spdlog::error("--bee {}: {}", o_.bee, status.reason());
      return kExitCheckFailed;
    }
    spdlog::info("bee: `director bee` at {}", tcp->address());
    link_ = std::move(tcp);
    beeFrames_ =
        std::make_unique<beeserver::BeeFrameFeed>(runner_, endpoint->first, endpoint->second);
    return kExitOk;
  }

  int startViewer() {
    if (o_.view.empty()) return kExitOk;
    viewer::ViewerConfig config;
    std::string error;
    if (!viewer::parseViewAddress(o_.view, config.web, error)) {
      spdlog::error("--view: {}", error);
      return kExitUsage;
    }
    config.web.root = o_.webRoot;
    config.web.allowRemote = o_.allowRemote;
    config.hello.mode = viewer::ViewerMode::Live;
    config.hello.title = "rig '" + setup_.rigFile.name + "'";
    viewer_ = std::make_unique<viewer::ViewerServer>(runner_, config);
    if (Status s = viewer_->start(); !s) {
      spdlog::error("{}", s.reason());
      return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
    }
    feed_ = std::make_unique<viewer::LiveFeed>(*viewer_, mc_->segmenter());
    if (beeFrames_) {
      beeFrames_->start({}, [](const Status& s) { spdlog::warn("bee frames: {}", s.reason()); });
      feed_->setRemoteBee(beeFrames_.get());
    }
    viewer_->setUtteranceHandler([this](const viewer::TypedUtterance& t) {
      typed_.line(t.text, t.receivedAt);
      return Status::ok();
    });
    warnIfRemote(config.web.address, viewer_->url(),
                 "the viewer page: any machine that reaches it sees the subject and the bee and "
                 "can type utterances to the controller");
    std::cout << "viewer " << viewer_->url() << "\n";
    spdlog::info("viewer: open {} in a browser", viewer_->url());
    return kExitOk;
  }

  /// Every utterance, from whichever source: the strip, then the controller.
  /// The recogniser on the audio, its stream's first sample at `origin`
  /// (time 0): utterances reach the controller through the same handler
  /// as every other source, at the instant the recogniser decided.
  bool startSpeech(Instant origin) {
    speech_ = std::make_unique<speech::LiveSpeech>(
        std::move(recogniser_),
        [this](std::function<void()> f) { runner_.postFromAnyThread(std::move(f)); }, origin);
    speech_->setHandler([this](const control::Utterance& u) {
      if (!stopping_) heard(u);
    });
    const auto ended = [this](const Status& why) {
      if (!why)
        spdlog::warn("speech: {}", why.reason());
      else
        spdlog::info("speech: the audio ended");
    };
    Status s;
    audio_ = o_.micGiven ? LiveAudioFeed::microphone(runner_, *speech_,
                                                     o_.mic.empty() ? "default" : o_.mic, 0.0,
                                                     ended, s)
                         : LiveAudioFeed::file(runner_, *speech_, o_.speechFile, origin, ended, s);
    if (!audio_) {
      spdlog::error("speech: {}", s.reason());
      return false;
    }
    spdlog::info("speech: hearing {}", o_.micGiven ? "the microphone " + (o_.mic.empty() ? std::string("default") : o_.mic)
                                                   : o_.speechFile);
    return true;
  }

  void heard(const control::Utterance& u) {
    if (feed_) feed_->onUtterance(u, runner_.now());
    mc_->onUtterance(u);
  }

  void bodyFrame(const body::BodyFrame& f) {
    mc_->onBodyFrame(f);
    if (feed_) feed_->onBodyFrame(f);
  }

  void status(Instant at) {
    const auto views = statusViews(rig_->layer());
    if (feed_) feed_->onStatus(at, views);
    // The viewer every second; the log every --status seconds (whole).
    const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(o_.statusSeconds)));
    if (o_.statusSeconds > 0 && ++statusTicks_ % every == 0) {
      for (const rig::DeviceStatus& s : rig_->layer().status())
        spdlog::info("{}", deviceStatusLine(s));
    }
  }

  io::RealtimeRunner& runner_;
  const LiveOptions& o_;
  RigSetup& setup_;
  std::unique_ptr<rig::LiveRig> rig_;
  std::unique_ptr<creatures::Bee> bee_;
  std::unique_ptr<control::BeeLink> link_;
  std::unique_ptr<beeserver::BeeFrameFeed> beeFrames_;
  creatures::Animator animator_;
  std::unique_ptr<control::MasterController> mc_;
  std::unique_ptr<viewer::ViewerServer> viewer_;
  std::unique_ptr<viewer::LiveFeed> feed_;
  control::TypedLines typed_;
  std::unique_ptr<control::TranscriptPlayer> transcript_;
  std::unique_ptr<io::LineReader> stdin_;
  std::unique_ptr<speech::Recogniser> recogniser_;  ///< until time 0, then speech_'s
  std::unique_ptr<speech::LiveSpeech> speech_;
  std::unique_ptr<LiveAudioFeed> audio_;
  std::unique_ptr<rig::BmsConnection> client_;
  PeriodicTimer statusTimer_;
  Timer endTimer_;
  std::uint64_t statusTicks_ = 0;
  bool rigStarted_ = false;
  bool failed_ = false;    ///< something could not start after the rig did
  bool stopping_ = false;  ///< stop() was called
  bool finished_ = false;  ///< and everything it stops has stopped
};

int runLive(LiveOptions o) {  // a copy: the segmenter file is read into it
  RigSetup setup;
  if (!prepareRig(o.rig, &setup)) return kExitUsage;
  // HOST:0 picks a free port (printed on the `listening` line).
  const auto endpoint = parseListenOption(o.listen);
  if (!endpoint) return kExitUsage;
  if (!o.transcript.empty()) {
    // Checked now, played from time 0.
    Status status;
    const std::string text = io::readTextFile(o.transcript, status);
    if (status) (void)control::parseTranscript(text, status);
    if (!status) {
      spdlog::error("--transcript {}: {}", o.transcript, status.reason());
      return kExitUsage;
    }
  }
  if (!o.segmenter.empty()) {
    if (const Status s = readSegmenterFile(o.segmenter, &o.segmenterConfig); !s) {
      spdlog::error("--segmenter: {}", s.reason());
      return kExitUsage;
    }
  }
  if (!o.speechFile.empty()) {
    // Checked now, played from time 0.
    Status status;
    (void)loadSpeechAudio(o.speechFile, status);
    if (!status) {
      spdlog::error("--speech: {}", status.reason());
      return kExitUsage;
    }
  }
  io::RealtimeRunner runner;
  LiveSystem system(runner, o, setup);
  io::StopSignals signals(runner, [&](std::string_view name) { system.stop(name); });
  if (const int rc = system.start(endpoint->first, endpoint->second); rc != kExitOk) {
    system.stop("start failed");
    system.runUntilStopped();
    return rc;
  }
  spdlog::info("rig '{}': model updates {}; calibration: {}; emulated motion: {}",
               setup.rigFile.name, modelUpdateText(setup.rigFile), setup.calibrationName,
               setup.anyEmulated ? setup.motionName : "none");
  const bool began = system.waitAndBegin();
  if (!began) system.stop("stopped before time 0");
  system.runUntilStopped();
  system.summary();
  return system.failed() ? kExitCheckFailed : kExitOk;
}

}  // namespace

void registerLiveCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<LiveOptions>();
  CLI::App* sub = root.add_subcommand(
      "live",
      "The thesis system live (Figure 4.1): rig, body model and Body Model Server, the master "
      "controller on a BMS client session, the creatures at 60 Hz, the bee; speech from a "
      "transcript, standard input or the viewer. Prints `listening`, `link` and `viewer` lines, "
      "then every decision as a JSON line (docs/director.md § Live).");
  sub->add_option("--rig", o->rig.rig, "Rig file (e.g. scenarios/rig-thesis.yaml)")->required();
  sub->add_flag("--emulate", o->rig.emulate,
                "Run every device on a built-in emulator (on a pty), whatever the rig file says");
  sub->add_option("--motion", o->rig.motion,
                  "What the emulated subject does from time 0: a built-in motion (`director "
                  "motion list`) or a motion-script file")
      ->capture_default_str();
  sub->add_option("--calibration", o->rig.calibration,
                  "Subject calibration file (overrides the rig file's `calibration:`)");
  auto* transcript = sub->add_option(
      "--transcript", o->transcript,
      "Timed words 'START END word...' played on the wall clock from time 0 (the rig streaming)");
  auto* typed = sub->add_flag("--stdin", o->stdinLines,
                              "Each line typed on standard input is an utterance")
                    ->excludes(transcript);
  auto* speechFile =
      sub->add_option("--speech", o->speechFile,
                      "Audio (WAV, or .raw 16 kHz s16le) played on the wall clock from time 0 "
                      "into the speech recogniser, as a microphone would deliver it")
          ->excludes(transcript)
          ->excludes(typed);
  sub->add_option_function<std::string>(
         "--mic", [o](const std::string& d) { o->mic = d; o->micGiven = true; },
         "Hear an ALSA capture device through the speech recogniser (default: 'default'; "
         "PulseAudio/PipeWire through it)")
      ->expected(0, 1)
      ->excludes(transcript)
      ->excludes(typed)
      ->excludes(speechFile);
  addRecogniserOptions(sub, o->recogniser);
  sub->add_option("--listen", o->listen,
                  "The Body Model Server's address: loopback or localhost unless --allow-remote "
                  "(port 0: any free port)")
      ->capture_default_str();
  sub->add_option("--segmenter", o->segmenter,
                  "Segmenter settings (docs/segmenter-file.md; `director analyze` saves them)");
  sub->add_option("--view", o->view,
                  "Serve the viewer page on HOST:PORT (e.g. 127.0.0.1:8700; port 0: any free "
                  "port; loopback or localhost unless --allow-remote); it prints `viewer URL`");
  addAllowRemoteFlag(sub, o->allowRemote);
  sub->add_option("--web-root", o->webRoot, "The page's files (the build's web/ folder)")
      ->capture_default_str();
  sub->add_option("--bee", o->bee,
                  "tcp:HOST:PORT: drive the bee of a `director bee --listen` process (default: "
                  "the bee runs in this process)");
  sub->add_flag("--in-process", o->inProcess,
                "Feed the controller from the body model directly instead of a BMS client "
                "session over TCP");
  sub->add_flag("--bee-mode", o->beeMode, "Start in bee mode (as if 'direct a bee' had been said)");
  sub->add_option("--latency-ms", o->latencyMs, "Transcript: the recognition latency it adds")
      ->capture_default_str();
  sub->add_option("--seconds", o->seconds,
                  "Stop this many seconds after time 0 (0: run until "
                  "SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--status", o->statusSeconds,
                  "Log each device's status every this many seconds (0: never; the viewer shows "
                  "it always)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--streaming-timeout", o->streamingTimeout,
                  "Seconds to wait for every device to stream before time 0")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the emulators' noise")->capture_default_str();
  onChosen(sub, action, [o] { return runLive(*o); });
}

}  // namespace director::app
