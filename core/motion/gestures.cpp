// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements gestures.hpp: The built-in motions, as motion-script text.
#include "core/motion/gestures.hpp"

#include <algorithm>
#include <map>

#include "core/body/text.hpp"
#include "core/motion/script.hpp"

namespace director::motion {
namespace {

namespace text = body::text;

// Mild sensor noise for the built-ins: the Flock's quoted static accuracy
// is well below this jitter's visible level, so it reads as live data
// without disturbing a test.
constexpr const char* kDefaultNoise = R"(noise:
  seed: 1
  bird: {position_sigma_cm: 0.02, angle_sigma_deg: 0.03}
  glove: {sigma_raw: 0.3}
  eye: {sigma_px: 0.05, blink_rate_hz: 0.2, blink_seconds: 0.15}
)";

constexpr const char* kIdle = R"(name: idle
description: Standing relaxed and breathing; the eyes wander. The emulators' default motion.
rest:
  left.shoulder.elevation: 6
  left.shoulder.abduction: 20
  left.elbow.flex: 15
  left.fore.mcp: 15
  left.fore.pip: 20
  left.middle.mcp: 18
  left.middle.pip: 22
  left.ring.mcp: 20
  left.ring.pip: 24
  left.pinkie.mcp: 22
  left.pinkie.pip: 26
  left.thumb.mcp: 10
  left.thumb.ip: 10
  left.palm.arch: 5
  left.abduction.thumb-fore: 8
  left.abduction.fore-middle: 4
  left.abduction.middle-ring: 4
  left.abduction.ring-pinkie: 5
  right.shoulder.elevation: 6
  right.shoulder.abduction: 20
  right.elbow.flex: 15
  right.fore.mcp: 15
  right.fore.pip: 20
  right.middle.mcp: 18
  right.middle.pip: 22
  right.ring.mcp: 20
  right.ring.pip: 24
  right.pinkie.mcp: 22
  right.pinkie.pip: 26
  right.thumb.mcp: 10
  right.thumb.ip: 10
  right.palm.arch: 5
  right.abduction.thumb-fore: 8
  right.abduction.fore-middle: 4
  right.abduction.middle-ring: 4
  right.abduction.ring-pinkie: 5
periodic:
  # Breathing at 15 breaths a minute: the chest rises and the trunk leans
  # back a little on the in-breath, the shoulders lift with it.
  - {channel: torso.z, frequency_hz: 0.25, amplitude: 0.4}
  - {channel: torso.pitch, frequency_hz: 0.25, amplitude: -0.6}
  - {channel: left.shoulder.elevation, frequency_hz: 0.25, amplitude: 1.0}
  - {channel: right.shoulder.elevation, frequency_hz: 0.25, amplitude: 1.0}
  - {channel: neck.elevation, frequency_hz: 0.25, amplitude: 0.5}
  # Slow postural sway and gaze wandering.
  - {channel: torso.y, frequency_hz: 0.07, amplitude: 0.5}
  - {channel: torso.yaw, frequency_hz: 0.05, amplitude: 1.0}
  - {channel: eye.azimuth, frequency_hz: 0.1, amplitude: 4}
  - {channel: eye.elevation, frequency_hz: 0.13, amplitude: 2, phase_deg: 60}
)";

constexpr const char* kFlapArms = R"(name: flap-arms
description: Flapping both arms from the shoulders like wings, the bee's flight ("fly like this").
gestures: [{name: idle}]
holds:
  - ramp_in: 0.6
    pose:
      left.shoulder.elevation: 75
      left.shoulder.abduction: 90
      left.shoulder.twist: 0
      left.elbow.flex: 10
      right.shoulder.elevation: 75
      right.shoulder.abduction: 90
      right.shoulder.twist: 0
      right.elbow.flex: 10
periodic:
  - {channel: left.shoulder.elevation, frequency_hz: 2.0, amplitude: 30, start: 0.6, ramp_in: 0.5}
  - {channel: right.shoulder.elevation, frequency_hz: 2.0, amplitude: 30, start: 0.6, ramp_in: 0.5}
)";

constexpr const char* kFlapWrists = R"(name: flap-wrists
description: Forearms held forward, palms down, flapping both wrists ("fly like this", thesis 4.2.3).
gestures: [{name: idle}]
holds:
  - ramp_in: 0.6
    pose:
      left.shoulder.elevation: 15
      left.shoulder.abduction: 30
      left.elbow.flex: 90
      left.elbow.twist: -60
      right.shoulder.elevation: 15
      right.shoulder.abduction: 30
      right.elbow.flex: 90
      right.elbow.twist: -60
periodic:
  - {channel: left.wrist.pitch, frequency_hz: 3.0, amplitude: 35, start: 0.6, ramp_in: 0.4}
  - {channel: right.wrist.pitch, frequency_hz: 3.0, amplitude: 35, start: 0.6, ramp_in: 0.4}
)";

constexpr const char* kFlapFingers = R"(name: flap-fingers
description: The right hand held in front of the chest stands for the bee and its fingers flap (observer viewpoint).
gestures: [{name: idle}]
holds:
  - ramp_in: 0.6
    pose:
      right.shoulder.elevation: 35
      right.shoulder.abduction: 15
      right.elbow.flex: 100
      right.elbow.twist: -60
      right.fore.mcp: 35
      right.middle.mcp: 35
      right.ring.mcp: 35
      right.pinkie.mcp: 35
      right.fore.pip: 10
      right.middle.pip: 10
      right.ring.pip: 10
      right.pinkie.pip: 10
periodic:
  - {channel: right.fore.mcp, frequency_hz: 4.0, amplitude: 30, start: 0.6, ramp_in: 0.3}
  - {channel: right.middle.mcp, frequency_hz: 4.0, amplitude: 30, start: 0.6, ramp_in: 0.3}
  - {channel: right.ring.mcp, frequency_hz: 4.0, amplitude: 30, start: 0.6, ramp_in: 0.3}
  - {channel: right.pinkie.mcp, frequency_hz: 4.0, amplitude: 30, start: 0.6, ramp_in: 0.3}
)";

constexpr const char* kSwingArms = R"(name: swing-arms
description: Elbows bent at a right angle, the arms swing forward and back in turn, as in walking.
gestures: [{name: idle}]
holds:
  - ramp_in: 0.6
    pose:
      left.shoulder.elevation: 0
      left.shoulder.abduction: 0
      left.elbow.flex: 90
      left.elbow.twist: 0
      right.shoulder.elevation: 0
      right.shoulder.abduction: 0
      right.elbow.flex: 90
      right.elbow.twist: 0
periodic:
  # A negative elevation swings the arm backwards (docs/motion-scripts.md).
  - {channel: left.shoulder.elevation, frequency_hz: 1.0, amplitude: 30, phase_deg: 180, start: 0.6, ramp_in: 0.5}
  - {channel: right.shoulder.elevation, frequency_hz: 1.0, amplitude: 30, start: 0.6, ramp_in: 0.5}
)";

constexpr const char* kHeadNod = R"(name: head-nod
description: Nods (the head dips and comes back up) three times, then idles.
gestures: [{name: idle}]
holds:
  - {start: 0.5, stop: 2.5, ramp_in: 0.3, ramp_out: 0.3, pose: {neck.elevation: -8}}
periodic:
  - {channel: neck.elevation, frequency_hz: 1.5, amplitude: 12, phase_deg: 90, start: 0.5, stop: 2.5, ramp_in: 0.3, ramp_out: 0.3}
)";

struct Builtin {
  std::string_view name;
  const char* text;  // nullptr: generated
};

constexpr std::array<Builtin, 9> kBuiltins = {{
    {"idle", kIdle},
    {"flap-arms", kFlapArms},
    {"flap-wrists", kFlapWrists},
    {"flap-fingers", kFlapFingers},
    {"swing-arms", kSwingArms},
    {"head-nod", kHeadNod},
    {"calibrate-body", nullptr},
    {"calibrate-gloves", nullptr},
    {"calibrate-eye", nullptr},
}};

}  // namespace

std::optional<std::string> builtinScriptText(std::string_view name) {
  for (const Builtin& b : kBuiltins) {
    if (b.name != name) continue;
    if (b.text) return std::string(b.text) + kDefaultNoise;
    if (name == "calibrate-body") return calibrationScriptText(body::bodyCalibrationPlan());
    if (name == "calibrate-gloves") return calibrationScriptText(body::gloveCalibrationPlan());
    return calibrationScriptText(body::eyeCalibrationPlan());
  }
  return std::nullopt;
}

std::vector<std::string_view> builtinScriptNames() {
  std::vector<std::string_view> names;
  for (const Builtin& b : kBuiltins) names.push_back(b.name);
  return names;
}

std::string builtinScriptList() {
  std::string s;
  for (const Builtin& b : kBuiltins) s += (s.empty() ? "" : ", ") + std::string(b.name);
  return s;
}

std::string calibrationScriptText(const body::CalibrationPlan& plan) {
  // The value of every channel the plan moves, per step (a left-side DOF
  // moves both sides: CalibrationPlan::stepAngles).
  std::map<std::size_t, std::vector<double>> values;
  for (const body::CalibrationStep& step : plan.steps) {
    for (const auto& pose : step.pose) {
      const std::size_t c = body::index(pose.first);
      values[c];
      if (c < body::kSideStride) values[c + body::kSideStride];
    }
  }
  for (auto& [channel, v] : values) {
    for (std::size_t k = 0; k < plan.steps.size(); ++k) v.push_back(plan.stepAngles(k)[channel]);
  }
  std::string s = "name: calibrate-" + plan.name + "\n";
  s += "description: The subject performs the " + plan.name + " calibration (" +
       std::to_string(plan.steps.size()) + " steps, generated from its plan).\n";
  s += "duration: " + text::number(toSeconds(plan.total())) + "\n";
  s += values.empty() ? "keyframes: []\n" : "keyframes:\n";
  for (const auto& [channel, v] : values) {
    s += "  - channel: " + std::string(channelName(channel)) +
         "\n    interpolation: smooth\n    points: [[0, " + text::number(v[0]) + "]";
    for (std::size_t k = 1; k < plan.steps.size(); ++k) {
      if (v[k] == v[k - 1]) continue;
      const double start = toSeconds(plan.stepStart(k));
      const double transition = std::min(0.7 * toSeconds(plan.steps[k].settle), 0.8);
      s += ", [" + text::number(start) + ", " + text::number(v[k - 1]) + "], [" +
           text::number(start + transition) + ", " + text::number(v[k]) + "]";
    }
    s += "]\n";
  }
  return s;
}

}  // namespace director::motion
