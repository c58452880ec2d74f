// SPDX-License-Identifier: MIT
/// @file
/// @brief Scenario files (docs/scenarios.md): a whole bench run as data —
///        the rig, the subject, the motion, timed utterances, faults, the
///        duration and seed, and the assertions that judge the run.
///
/// parseScenario() reads the text handed to it and opens nothing: files the
/// scenario names (a rig file, a motion script, a transcript, a calibration)
/// stay paths here, relative to the scenario file, for loadScenario()
/// (scenario_load.hpp) to read. Errors name the file, the line, the column
/// and the field: "default.yaml: line 12, column 5: assertions[2].rate.tolerance:
/// expected a number".
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/director/utterance.hpp"
#include "core/device/faults.hpp"
#include "core/link/faults.hpp"
#include "core/segment/attention.hpp"
#include "core/status.hpp"

namespace director::scenario {

/// A piece of text given either as a file (relative to the scenario) or inline.
struct TextRef {
  std::string path;      ///< empty when inline
  std::string text;      ///< the inline text (or, after loading, the file's text)
  int firstLine = 1;     ///< the scenario line the inline text starts on (for errors)
  [[nodiscard]] bool empty() const { return path.empty() && text.empty(); }
};

struct SubjectSpec {
  std::optional<double> statureCm;  ///< the average subject of this stature (default: the script's, or 175)
  TextRef calibration;              ///< a calibration file to load (docs/body-model.md § Calibration file)
};

/// The motion the scripted subject performs: a built-in name
/// (core/motion/gestures.hpp), a script file, or an inline script.
struct MotionSpec {
  std::string builtin;
  TextRef script;
};

/// One fault, fired at `fault.at` from the start of the run: a device
/// fault (device::Fault, core/device/faults.hpp) on a device, or a line
/// fault on a link.
struct FaultSpec {
  /// What and when: the kind is a row of the one fault table (shared,
  /// line, or a device's own); `for` defaults to 1 s for the kinds that
  /// take it.
  device::Fault fault;
  /// Line fault: the rig's link name. Device fault: the device name.
  std::string link;
  std::string device;
  link::Direction direction = link::Direction::DeviceToHost;  ///< line faults
  std::string label;  ///< for the report; default "<kind> on <target> at <t> s"
  int line = 0;       ///< where it was written, for messages
  [[nodiscard]] bool isLineFault() const { return !link.empty(); }
  /// Its row in the fault table (nullptr for an unknown kind).
  [[nodiscard]] const device::FaultKindInfo* kindInfo() const;
};

enum class CheckKind : std::uint8_t {
  Rate,        ///< delivered rate per device within a tolerance of nominal
  Loss,        ///< records lost equal to what the faults explain (none without faults)
  Latency,     ///< a stage's percentile below a bound
  Recovery,    ///< after each fault, the device delivers again within a bound
  Angles,      ///< body-model angles against the scripted posture
  Segment,     ///< a kept segment of a pair starting inside a window
  Command,     ///< a bee command line sent inside a window
  Commands,    ///< exactly this list of bee command lines, in order
  LineBudget,  ///< the rig's line budget: "ok" or "exceeded" (detected and reported)
};
[[nodiscard]] std::string_view checkKindName(CheckKind kind);

/// One assertion as written; what each field means depends on the kind.
struct CheckSpec {
  CheckKind kind = CheckKind::Rate;
  std::string device = "all";     ///< Rate, Loss, Recovery, Latency: a device name or "all"
  double tolerance = 0.05;        ///< Rate: relative (0.05 = ±5 %)
  std::string stage = "end-to-end";  ///< Latency: a stage name (docs/scenarios.md)
  double percentile = 99.0;       ///< Latency
  double maxMs = 0.0;             ///< Latency: the bound
  double maxSeconds = 2.0;        ///< Recovery
  double maxErrorDeg = 5.0;       ///< Angles: the largest |recovered − scripted|
  std::vector<std::string> dofs;  ///< Angles: DOF names; empty = the DOFs the script moves
  segment::JointPair pair = segment::JointPair::Finger;  ///< Segment
  double fromSeconds = 0.0;       ///< Segment start / Command sent: window
  double toSeconds = 0.0;
  double minLengthSeconds = 0.0;  ///< Segment
  std::string send;               ///< Command
  std::vector<std::string> sends; ///< Commands
  bool budgetExceeded = false;    ///< LineBudget
  int line = 0;
};

struct Scenario {
  std::string name;         ///< `name:`, default the file's stem
  std::string description;
  std::string fileName;     ///< as given to the parser
  TextRef rig;              ///< a rig file (rig/rig_file.hpp), by path or inline
  SubjectSpec subject;
  MotionSpec motion;
  std::vector<control::Utterance> utterances;
  TextRef transcript;       ///< `transcript:` a transcript file, parsed at load
  /// `speech: {audio: FILE}`: a WAV (or .raw 16 kHz) file the recogniser
  /// hears at load, its first sample at the run's start; each utterance is
  /// delivered at the instant the recogniser decided (`heard`).
  std::string speechAudio;
  std::vector<control::TimedUtterance> heard;
  double recognitionLatencySeconds = 0.3;
  bool beeMode = false;     ///< start in bee mode
  std::vector<FaultSpec> faults;
  double durationSeconds = 10.0;
  std::uint64_t seed = 1;
  bool noise = true;        ///< the script's sensor noise
  std::vector<CheckSpec> checks;
};

/// Parses scenario text. `fileName` prefixes every error.
[[nodiscard]] Status parseScenario(std::string_view text, std::string_view fileName,
                                   Scenario* out);

}  // namespace director::scenario
