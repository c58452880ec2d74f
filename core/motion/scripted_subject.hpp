// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated subject: a motion script performed by a subject of
///        known dimensions and sensor responses, read out per device at any
///        instant, with the script's sensor noise. This is the sensor source
///        each emulator asks "what does my device sense at time t?".
///
/// Noise is a pure function of (seed, device, instant): the same instant
/// always gives the same reading whatever the order or number of calls, so
/// a run is reproducible from its seed (core/random.hpp) and devices never
/// share a random stream.
///
/// - birds: Gaussian jitter on each position axis (cm) and a small random
///   rotation (Gaussian per axis, degrees); with the spike probability, the
///   position jumps by the spike distance in a random direction.
/// - gloves: Gaussian jitter in counts before rounding; each sensor spikes
///   by ± the spike size with the spike probability.
/// - eye: Gaussian jitter of pupil and CR; blinks (loss of track) as a
///   Poisson process of the given rate and length, plus the script's own
///   `blinks:`.
///
/// The posture and body pose of the last instant asked about are kept, so
/// the devices sampled at one instant (four birds of a flock) share one
/// evaluation. Not thread-safe: use it from the executor's thread.
#pragma once

#include "core/motion/forward_model.hpp"
#include "core/motion/script.hpp"

namespace director::motion {

class ScriptedSubject {
 public:
  /// `start` is the instant the script's time 0 falls on.
  ScriptedSubject(body::Rig rig, body::SubjectCalibration subject, MotionScript script,
                  Instant start = kTimeZero);
  /// The average subject of the script's stature (or 175 cm) on `rig`.
  [[nodiscard]] static ScriptedSubject nominal(const body::Rig& rig, MotionScript script,
                                               Instant start = kTimeZero);

  /// Turns the script's noise off (or back on) without changing the motion.
  void setNoise(bool enabled) { noise_ = enabled; }
  void setStart(Instant start) {
    start_ = start;
    cache_.reset();
  }

  /// The posture at `t`, torso at the rig's standing position plus the script's offsets.
  [[nodiscard]] Posture postureAt(Instant t) const;
  /// Bird `unit` at `t`; nullopt if the rig has no such bird.
  [[nodiscard]] std::optional<BirdSample> bird(int unit, Instant t) const;
  [[nodiscard]] std::optional<GloveSample> glove(Side side, Instant t) const;
  [[nodiscard]] std::optional<EyeSample> eye(Instant t) const;
  /// False while a blink (scripted or random) hides the pupil.
  [[nodiscard]] bool eyeOpen(Instant t) const;

  [[nodiscard]] const MotionScript& script() const { return script_; }
  [[nodiscard]] const ForwardModel& model() const { return model_; }
  [[nodiscard]] Instant start() const { return start_; }

 private:
  [[nodiscard]] double seconds(Instant t) const { return toSeconds(t - start_); }
  // The posture and pose at t, from the one-instant cache.
  struct Evaluated {
    Instant at{};
    Posture posture;
    body::BodyPose pose;
  };
  [[nodiscard]] const Evaluated& evaluated(Instant t) const;

  ForwardModel model_;
  MotionScript script_;
  Instant start_;
  bool noise_ = true;
  mutable std::optional<Evaluated> cache_;
};

}  // namespace director::motion
