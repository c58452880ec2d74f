// SPDX-License-Identifier: MIT
/// @file
/// @brief The forward model wired into the emulators: what each emulated
///        device senses is what a motion::ScriptedSubject's posture gives
///        through the forward model (core/motion/forward_model.hpp).
///
/// - Flock: `subject.bird(unit, t)` is in the transmitter frame; a unit the
///   rig does not bind reads a fixed pose 30 in in front of the transmitter.
/// - glove: the subject's record-order bytes go to the glove's mask slots
///   (cyberglove spec §5: record order = ascending bits of the hardware mask).
/// - eye: pupil and corneal reflection in eye-image pixels; a blink is a
///   loss of track (eyetracker spec §2.6).
#pragma once

#include "core/motion/scripted_subject.hpp"
#include "emulators/cyberglove/sensor_source.hpp"
#include "emulators/eyetracker/sensor_source.hpp"
#include "emulators/flock_of_birds/sensor_source.hpp"

namespace director::rig {

class SubjectBirdSource final : public fob::emu::SensorSource {
 public:
  explicit SubjectBirdSource(const motion::ScriptedSubject& subject) : subject_(&subject) {}
  [[nodiscard]] fob::emu::BirdReading read(int fbbAddress, Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
};

class SubjectGloveSource final : public glove::SensorSource {
 public:
  SubjectGloveSource(const motion::ScriptedSubject& subject, body::Side side)
      : subject_(&subject), side_(side) {}
  [[nodiscard]] glove::SensorFrame read(Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
  body::Side side_;
};

class SubjectEyeSource final : public eye::EyeSensorSource {
 public:
  explicit SubjectEyeSource(const motion::ScriptedSubject& subject) : subject_(&subject) {}
  [[nodiscard]] eye::EyeReading readingAt(Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
};

/// A built-in motion script by name (`director motion list`).
[[nodiscard]] Status builtinMotion(std::string_view name, motion::MotionScript* out);

}  // namespace director::rig
