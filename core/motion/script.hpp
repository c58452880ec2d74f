// SPDX-License-Identifier: MIT
/// @file
/// @brief Motion scripts: YAML text describing what the emulated subject
///        does over time (docs/motion-scripts.md), and their evaluation into
///        a posture at any instant.
///
/// A script drives channels: the 49 DOFs by their names
/// ("left.elbow.flex") plus the torso's torso.x/y/z (cm, relative to the
/// rig's standing position) and torso.roll/pitch/yaw (degrees). At time t
/// each channel's value is built in this order:
///
///  1. its rest value (`rest:`, default 0: Appendix B's relaxed standing pose);
///  2. replaced by its keyframe curve, if it has one (`keyframes:`);
///  3. blended toward each `holds:` pose that is active, by that hold's ramp;
///  4. plus every `periodic:` term on it: ramp(t) · amplitude · sin(2π f (t − start) + phase).
///
/// Ramps rise and fall as raised cosines over ramp_in / ramp_out. Built-in
/// gestures are scripts too (gestures.hpp); `gestures:` imports one's rest
/// (as a hold), holds and periodic terms — not the gestures it imports
/// itself — shifted to start at `start`, lasting `duration`, with
/// frequencies × `speed` and amplitudes × `amplitude`. Device noise and scripted blinks ride along
/// for the scripted subject (scripted_subject.hpp).
///
/// Parsing checks everything it can and reports the first problem with its
/// line, column and field; values of rest, keyframes and holds must lie in
/// the joint ranges (ranges.hpp; a shoulder elevation may go down to −60: a
/// negative elevation swings the arm backwards) unless `check_ranges: false`.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/body/kinematics.hpp"
#include "core/status.hpp"

namespace director::motion {

using body::Posture;

/// Channel indices: 0..48 the DOFs, then the torso's six.
inline constexpr std::size_t kTorsoX = body::kDofCount;
inline constexpr std::size_t kChannelCount = body::kDofCount + 6;
[[nodiscard]] std::string_view channelName(std::size_t channel);
[[nodiscard]] std::optional<std::size_t> parseChannel(std::string_view name);

inline constexpr double kForever = std::numeric_limits<double>::infinity();

enum class Interpolation : std::uint8_t {
  Step,  ///< hold each key's value until the next key
  Linear,
  Smooth,  ///< ease in and out of every key (zero velocity at the keys)
  Cubic,   ///< Catmull-Rom through the keys (continuous velocity)
};
[[nodiscard]] std::string_view interpolationName(Interpolation i);

struct KeyframeTrack {
  std::size_t channel = 0;
  Interpolation interpolation = Interpolation::Smooth;
  bool repeat = false;  ///< loop the keys with period (last t − first t)
  std::vector<std::pair<double, double>> points;  ///< (t seconds, value), t strictly increasing
  [[nodiscard]] double valueAt(double t) const;
};

/// Active from start to stop with raised-cosine ramps inside that span.
struct Window {
  double start = 0.0;
  double stop = kForever;
  double rampIn = 0.0;
  double rampOut = 0.0;
  /// 0 outside [start, stop], rising over rampIn, falling over rampOut.
  [[nodiscard]] double weight(double t) const;
};

struct PeriodicTerm {
  std::size_t channel = 0;
  double frequencyHz = 1.0;
  double amplitude = 0.0;  ///< degrees, or cm for torso.x/y/z
  double phaseDeg = 0.0;
  Window window;
};

struct Hold {
  Window window;
  std::vector<std::pair<std::size_t, double>> values;  ///< channel → value
};

struct BirdNoise {
  double positionSigmaCm = 0.0;   ///< Gaussian jitter per axis
  double angleSigmaDeg = 0.0;     ///< Gaussian jitter per rotation axis
  double spikeProbability = 0.0;  ///< per sample
  double spikeCm = 0.0;           ///< a spike displaces the position this far in a random direction
};
struct GloveNoise {
  double sigmaRaw = 0.0;          ///< Gaussian jitter, counts (before rounding to a byte)
  double spikeProbability = 0.0;  ///< per sensor per sample
  double spikeRaw = 0.0;          ///< ± counts
};
struct EyeNoise {
  double sigmaPx = 0.0;      ///< Gaussian jitter of pupil and CR, pixels
  double blinkRateHz = 0.0;  ///< random blinks (Poisson) in which tracking is lost
  double blinkSeconds = 0.15;
};
struct NoiseSpec {
  std::uint64_t seed = 1;
  BirdNoise bird;
  GloveNoise glove;
  EyeNoise eye;
};

class MotionScript {
 public:
  MotionScript() { trackOf_.fill(-1); }

  /// Parses script text. Errors name the line, column and field. Text
  /// that is a body-data recording (it starts with the recording's magic
  /// line) is read as recorded motion instead (recorded_motion.hpp).
  [[nodiscard]] static Status parse(std::string_view text, MotionScript* out);

  /// Gives `track.channel` this keyframe track (replacing any it had);
  /// points must be non-empty with strictly increasing times.
  void setKeyframes(KeyframeTrack track);

  /// The posture at `seconds` from the script's start; the torso position
  /// is relative to the standing position (add the rig's standingCm).
  [[nodiscard]] Posture at(double seconds) const;
  /// All channels at `seconds`.
  [[nodiscard]] std::array<double, kChannelCount> channelsAt(double seconds) const;
  /// False inside a scripted blink (`blinks:`).
  [[nodiscard]] bool eyeOpen(double seconds) const;
  /// The script's length; nullopt if it never ends (a periodic term or hold
  /// without stop, a repeating track, or nothing that changes).
  [[nodiscard]] std::optional<double> duration() const;

  std::string name;
  std::string description;
  std::optional<double> statureCm;  ///< `subject: {stature_cm}`
  bool loop = false;                ///< repeat the whole script with period duration()
  std::optional<double> explicitDuration;
  std::array<double, kChannelCount> rest{};
  std::vector<KeyframeTrack> keyframes;
  std::vector<Hold> holds;
  std::vector<PeriodicTerm> periodic;
  std::vector<std::pair<double, double>> blinks;  ///< (start, duration) seconds
  NoiseSpec noise;
  bool hasNoise = false;  ///< the script said `noise:`
  /// torso.x/y/z are the torso centre in the world frame, not offsets from
  /// the rig's standing position (recorded motion).
  bool torsoAbsolute = false;

 private:
  [[nodiscard]] double localTime(double seconds) const;
  std::array<int, kChannelCount> trackOf_{};  ///< index into keyframes, −1 for none
  friend class ScriptParser;
};

/// The emulators' default motion: standing, breathing (gestures.hpp "idle").
[[nodiscard]] MotionScript idleMotion();

}  // namespace director::motion
