// SPDX-License-Identifier: MIT
/// @file
/// @brief `director direct`: the master controller, the graphical bodies and the bee over a
///        recorded (or synthetic) body-frame stream and a transcript, in virtual time. Prints
///        every decision as a JSON line; optionally writes the animation frames and the recorded
///        motion.
#include <algorithm>
#include <charconv>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/director/commands.hpp"
#include "apps/director/motion_file.hpp"
#include "apps/director/speech_input.hpp"
#include "core/director/controller.hpp"
#include "core/scheduler.hpp"
#include "apps/director/segmenter_input.hpp"
#include "core/segment/segmenter_file.hpp"
#include "core/segment/synthetic.hpp"
#include "io/file.hpp"

namespace director::app {
namespace {

struct DirectOptions {
  std::string transcript;
  std::string speech;
  speech::RecogniserConfig recogniser;
  std::string motion;
  std::vector<std::string> gestures;
  std::string partnerMotion;
  std::string frames;
  std::string saveMotion;
  std::string segmenter;
  bool showSegmenter = false;
  double seconds = 0.0;
  bool beeMode = false;
  double latencyMs = 300.0;
};

// "finger@10+4" or "wrist@2+4:2.5:20" (pair@start+length[:freqHz:amplitudeDeg]).
bool parseGesture(const std::string& text, segment::SyntheticGesture& g, std::string& why) {
  const auto atPos = text.find('@'), plus = text.find('+');
  if (atPos == std::string::npos || plus == std::string::npos || plus < atPos) {
    why = "expected PAIR@START+LENGTH[:FREQ:AMPLITUDE], e.g. finger@10+4";
    return false;
  }
  const auto pair = segment::parseJointPair(text.substr(0, atPos));
  if (!pair) {
    why = "unknown joint pair '" + text.substr(0, atPos) + "' (shoulder elbow wrist finger)";
    return false;
  }
  std::vector<double> v;
  std::string rest = text.substr(atPos + 1);
  std::replace(rest.begin(), rest.end(), '+', ':');
  std::size_t i = 0;
  while (i <= rest.size()) {
    const auto colon = rest.find(':', i);
    const std::string part =
        rest.substr(i, colon == std::string::npos ? std::string::npos : colon - i);
    double x = 0.0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), x);
    if (r.ec != std::errc{} || r.ptr != part.data() + part.size()) {
      why = "'" + part + "' is not a number";
      return false;
    }
    v.push_back(x);
    if (colon == std::string::npos) break;
    i = colon + 1;
  }
  if (v.size() != 2 && v.size() != 4) {
    why = "expected PAIR@START+LENGTH[:FREQ:AMPLITUDE]";
    return false;
  }
  // Defaults: the thesis's gestures as docs/segmenter.md synthesises them.
  static const double freq[] = {1.0, 1.0, 2.5, 2.0}, amp[] = {25.0, 25.0, 20.0, 25.0};
  const auto p = static_cast<std::size_t>(*pair);
  g = {*pair, kTimeZero + fromSeconds(v[0]), fromSeconds(v[1]), v.size() == 4 ? v[2] : freq[p],
       v.size() == 4 ? v[3] : amp[p]};
  return true;
}

int runDirect(const DirectOptions& o) {
  Status status;
  if (o.transcript.empty() == o.speech.empty()) {
    std::cerr << "director direct: give --transcript FILE or --speech FILE.wav\n";
    return kExitUsage;
  }
  std::vector<control::Utterance> utterances;
  std::vector<control::TimedUtterance> heard;
  if (!o.transcript.empty()) {
    const std::string words = io::readTextFile(o.transcript, status);
    if (!status) {
      std::cerr << "director direct: " << status.reason() << "\n";
      return kExitUsage;
    }
    utterances = control::parseTranscript(words, status);
    if (!status) {
      std::cerr << "director direct: " << o.transcript << ": " << status.reason() << "\n";
      return kExitUsage;
    }
  } else {
    // The recogniser on the file; its audio starts at time 0 of the run,
    // and each utterance is delivered when the recogniser decided.
    const auto clip = loadSpeechAudio(o.speech, status);
    if (!status) {
      std::cerr << "director direct: " << status.reason() << "\n";
      return kExitUsage;
    }
    auto recogniser = makeCommandRecogniser(o.recogniser, status);
    if (!recogniser) {
      std::cerr << "director direct: " << status.reason() << "\n";
      return kExitCheckFailed;
    }
    for (auto& h : speech::decodeClip(*recogniser, clip.samples, kTimeZero)) {
      utterances.push_back(h.utterance);
      heard.push_back({std::move(h.utterance), h.heardAt});
    }
  }
  std::vector<body::BodyFrame> frames;
  if (!o.motion.empty()) {
    const std::string text = readMotionFile(o.motion, status);
    if (!status) {
      std::cerr << "director direct: " << status.reason() << "\n";
      return kExitUsage;
    }
    frames = control::parseRecording(text, status).frames;
    if (!status) {
      std::cerr << "director direct: " << o.motion << ": " << status.reason() << "\n";
      return kExitUsage;
    }
  }
  double end = 0.0;
  for (const auto& u : utterances) end = std::max(end, toSeconds(u.end));
  if (!frames.empty()) end = std::max(end, toSeconds(frames.back().updatedAt));
  segment::SyntheticStream synthetic;
  for (const auto& text : o.gestures) {
    segment::SyntheticGesture g;
    std::string why;
    if (!parseGesture(text, g, why)) {
      std::cerr << "director direct: --gesture " << text << ": " << why << "\n";
      return kExitUsage;
    }
    synthetic.gestures.push_back(g);
    end = std::max(end, toSeconds(g.start + g.length));
  }
  const double seconds = o.seconds > 0.0 ? o.seconds : end + 12.0;
  if (frames.empty()) {
    // No recording: a synthetic subject, idle with noise plus the gestures.
    synthetic.length = fromSeconds(seconds);
    frames = segment::synthesise(synthetic);
  }

  VirtualScheduler scheduler;
  creatures::Bee bee;
  control::InProcessBee link(bee);
  creatures::Animator animator;
  animator.add(bee);
  control::ControllerConfig config;
  config.startInBeeMode = o.beeMode;
  if (!o.segmenter.empty()) {
    if (const Status s = readSegmenterFile(o.segmenter, &config.segmenter); !s) {
      std::cerr << "director direct: --segmenter: " << s.reason() << "\n";
      return kExitUsage;
    }
  }
  control::MasterController mc(scheduler, link, config);
  mc.attach(animator);
  if (!o.partnerMotion.empty()) {
    const std::string text = readMotionFile(o.partnerMotion, status);
    if (!status) {
      std::cerr << "director direct: " << status.reason() << "\n";
      return kExitUsage;
    }
    mc.loadMotion(control::parseRecording(text, status));
    if (!status) {
      std::cerr << "director direct: " << o.partnerMotion << ": " << status.reason() << "\n";
      return kExitUsage;
    }
  }
  mc.setDecisionSink(
      [](const control::Decision& d) { std::cout << control::decisionToJson(d) << "\n"; });
  std::optional<control::Recording> recorded;
  mc.setRecordingSink([&](const control::Recording& r) { recorded = r; });
  std::ofstream frameOut;
  if (!o.frames.empty()) {
    frameOut.open(o.frames);
    if (!frameOut) {
      std::cerr << "director direct: cannot write " << o.frames << "\n";
      return kExitUsage;
    }
    animator.setFrameSink(
        [&](const creatures::AnimationFrame& f) { frameOut << creatures::frameToJson(f) << '\n'; });
  }
  for (const auto& f : frames) scheduler.scheduleAt(f.updatedAt, [&mc, &f] { mc.onBodyFrame(f); });
  control::TranscriptPlayer speech =
      o.speech.empty()
          ? control::TranscriptPlayer(scheduler, std::move(utterances),
                                      fromSeconds(o.latencyMs / 1000.0))
          : control::TranscriptPlayer(scheduler, std::move(heard));
  mc.listen(speech);
  speech.start();
  animator.start(scheduler, kTimeZero);
  scheduler.runUntil(kTimeZero + fromSeconds(seconds));
  std::cout.flush();
  // The settings the controller's segmenter ran with, as a segmenter file.
  if (o.showSegmenter) std::cerr << segment::formatSegmenterFile(mc.segmenter().config());
  if (!o.saveMotion.empty()) {
    if (!recorded) {
      std::cerr
          << "director direct: nothing was recorded (say 'record motion' ... 'stop recording')\n";
      return kExitCheckFailed;
    }
    const Status s = io::writeTextFileAtomic(o.saveMotion, control::formatRecording(*recorded));
    if (!s) {
      std::cerr << "director direct: " << s.reason() << "\n";
      return kExitCheckFailed;
    }
  }
  return kExitOk;
}

}  // namespace

void registerDirectCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<DirectOptions>();
  CLI::App* direct = root.add_subcommand(
      "direct",
      "Run the master controller in virtual time over a body-frame recording (or synthetic "
      "gestures) and a transcript; print every decision as a JSON line (docs/director.md)");
  direct->add_option("--transcript", o->transcript, "Timed words: 'START END word...' per line");
  direct->add_option("--speech", o->speech,
                     "Instead of a transcript: a WAV (or .raw 16 kHz) file the recogniser hears, "
                     "starting at time 0");
  addRecogniserOptions(direct, o->recogniser);
  direct->add_option("--motion", o->motion,
                     "Body frames to replay: a body-data recording (`director record`) or a saved "
                     "motion (docs/director.md § Recordings)");
  direct->add_option("--gesture", o->gestures,
                     "Without --motion: a synthetic gesture PAIR@START+LENGTH[:FREQ:AMPLITUDE] "
                     "(e.g. finger@10+4); repeatable");
  direct->add_option("--partner-motion", o->partnerMotion,
                     "A recording or saved motion for 'playback motion' and 'interact with partner'");
  direct->add_option("--frames", o->frames, "Write every animation frame here (JSON lines)");
  direct->add_option("--save-motion", o->saveMotion, "Write what 'record motion' recorded here");
  direct->add_option("--segmenter", o->segmenter,
                     "Segmenter settings (docs/segmenter-file.md; `director analyze` saves them)");
  direct->add_flag("--show-segmenter", o->showSegmenter,
                   "After the run, print the segmenter settings it used (a segmenter file) on "
                   "stderr");
  direct->add_option("--seconds", o->seconds,
                     "Virtual seconds to run (default: the inputs + 12 s)");
  direct->add_option("--latency-ms", o->latencyMs, "Speech recognition latency")
      ->capture_default_str();
  direct->add_flag("--bee-mode", o->beeMode,
                   "Start in bee mode (as if 'direct a bee' had been said)");
  onChosen(direct, action, [o] { return runDirect(*o); });
}

}  // namespace director::app
