// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements scenario_load.hpp: A scenario with everything it names read and parsed.
#include "scenario/scenario_load.hpp"

#include "core/motion/gestures.hpp"
#include "core/segment/segmenter_file.hpp"
#include "io/file.hpp"
#include "core/director/commands.hpp"
#include "speech/audio.hpp"
#include "speech/recogniser.hpp"

namespace director::scenario {
namespace {

namespace fs = std::filesystem;

Status prefixed(const std::string& file, const Status& s) {
  return s ? s : Status(Errc::InvalidArgument, file + ": " + s.reason());
}

// A file the scenario names, relative to the scenario's folder.
Status readRef(const fs::path& dir, TextRef& ref, std::string* shownName) {
  if (ref.path.empty()) return Status::ok();
  const fs::path p = fs::path(ref.path).is_absolute() ? fs::path(ref.path) : dir / ref.path;
  *shownName = p.string();
  Status status;
  ref.text = io::readTextFile(p, status);
  return status;
}

}  // namespace

Status loadScenarioText(std::string_view text, const fs::path& fileName, LoadedScenario* out) {
  LoadedScenario l;
  l.file = fileName;
  const std::string shown = fileName.string();
  if (const Status s = parseScenario(text, shown, &l.scenario); !s) return s;
  Scenario& sc = l.scenario;
  const fs::path dir = fileName.parent_path();

  // The rig: a file beside the scenario, or inline (errors keep the scenario's lines).
  std::string rigName = shown + " (rig)";
  if (const Status s = readRef(dir, sc.rig, &rigName); !s) return {s.code(), shown + ": rig: " + s.reason()};
  if (const Status s = rig::parseRigFile(sc.rig.text, sc.rig.path.empty() ? shown : rigName, &l.rig); !s)
    return s;
  l.rig.forceEmulators();

  // The motion: a built-in, a file, inline, or idle.
  if (!sc.motion.builtin.empty()) {
    const auto t = motion::builtinScriptText(sc.motion.builtin);
    if (!t)
      return {Errc::InvalidArgument, shown + ": motion: no built-in motion '" + sc.motion.builtin +
                                         "' (built-in: " + motion::builtinScriptList() + ")"};
    if (const Status s = motion::MotionScript::parse(*t, &l.motion); !s)
      return {s.code(), shown + ": motion " + sc.motion.builtin + ": " + s.reason()};
  } else if (!sc.motion.script.empty()) {
    std::string name = shown + " (motion)";
    if (const Status s = readRef(dir, sc.motion.script, &name); !s)
      return {s.code(), shown + ": motion: " + s.reason()};
    if (const Status s = motion::MotionScript::parse(sc.motion.script.text, &l.motion); !s)
      return prefixed(sc.motion.script.path.empty() ? shown : name, s);
  } else {
    l.motion = motion::idleMotion();
  }
  l.motion.noise.seed = sc.seed;
  if (!sc.noise) l.motion.hasNoise = false;

  // The transcript file, if the utterances are not inline.
  if (!sc.transcript.path.empty()) {
    std::string name;
    if (const Status s = readRef(dir, sc.transcript, &name); !s)
      return {s.code(), shown + ": transcript: " + s.reason()};
    Status status;
    sc.utterances = control::parseTranscript(sc.transcript.text, status);
    if (!status) return prefixed(name, status);
  }

  // Speech from audio: the recogniser hears the file now (deterministic),
  // and the run delivers each utterance at the instant it was heard.
  if (!sc.speechAudio.empty()) {
    const fs::path p = fs::path(sc.speechAudio).is_absolute() ? fs::path(sc.speechAudio)
                                                              : dir / sc.speechAudio;
    Status status;
    const auto bytes = io::readFile(p, status, speech::kMaxAudioFileBytes);
    if (!status) return {status.code(), shown + ": speech.audio: " + status.reason()};
    const auto name = p.string();
    const auto clip = speech::decodeAudioFile(bytes, name, speech::kSampleRateHz, status);
    if (!status) return prefixed(name, status);
    auto recogniser = speech::Recogniser::create({}, control::commandGrammar(), status);
    if (!recogniser) return prefixed(name, status);
    for (auto& h : speech::decodeClip(*recogniser, clip.samples, kTimeZero)) {
      sc.utterances.push_back(h.utterance);
      sc.heard.push_back({std::move(h.utterance), h.heardAt});
    }
  }

  // The subject: the average subject of the stature, refined by a calibration file.
  const double stature = sc.subject.statureCm.value_or(l.motion.statureCm.value_or(175.0));
  l.calibration = body::SubjectCalibration::nominal(l.rig.body, stature);
  if (!sc.subject.calibration.path.empty()) {
    std::string name;
    if (const Status s = readRef(dir, sc.subject.calibration, &name); !s)
      return {s.code(), shown + ": subject.calibration: " + s.reason()};
    body::SubjectCalibration loaded;
    if (const Status s = body::parseCalibration(sc.subject.calibration.text, l.calibration, &loaded); !s)
      return prefixed(name, s);
    l.calibration = loaded;
  }

  // The segmenter: a segmenter file beside the scenario, or inline.
  if (!sc.segmenter.empty()) {
    std::string name = shown;
    if (const Status s = readRef(dir, sc.segmenter, &name); !s)
      return {s.code(), shown + ": segmenter: " + s.reason()};
    if (const Status s = segment::parseSegmenterFile(sc.segmenter.text, name, &l.segmenter); !s)
      return s;
  }
  *out = std::move(l);
  return Status::ok();
}

Status loadScenario(const fs::path& path, LoadedScenario* out) {
  Status status;
  const std::string text = io::readTextFile(path, status);
  if (!status) return {Errc::InvalidArgument, status.reason()};
  return loadScenarioText(text, path, out);
}

Status replaceRig(const fs::path& rigPath, LoadedScenario* out) {
  Status status;
  const std::string text = io::readTextFile(rigPath, status);
  if (!status) return {Errc::InvalidArgument, status.reason()};
  rig::RigFile rig;
  if (const Status s = rig::parseRigFile(text, rigPath.string(), &rig); !s) return s;
  out->rig = rig;
  out->calibration = body::SubjectCalibration::nominal(rig.body, out->calibration.body.statureCm);
  return Status::ok();
}

}  // namespace director::scenario
