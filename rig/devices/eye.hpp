// SPDX-License-Identifier: MIT
/// @file
/// @brief The eye-tracker adapter's public parts: its row's factory, the
///        emulator configuration a rig's `eye:` asks for, and what an
///        emulated tracker senses.
#pragma once

#include <memory>
#include <vector>

#include "core/motion/scripted_subject.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/eyetracker/sensor_source.hpp"
#include "rig/device_adapter.hpp"

namespace director::rig {

/// The table row's factory: the eye tracker of `rig`, if it has one.
[[nodiscard]] std::vector<std::unique_ptr<DeviceAdapter>> eyeAdapters(const RigFile& rig);

/// The line the tracker's UART runs at (the protocol's default unless set).
[[nodiscard]] link::LineSettings eyeLine(const EyeSpec& spec);
/// The emulator configuration a rig's eye tracker asks for.
[[nodiscard]] eye::EyeDeviceConfig eyeConfig(const EyeSpec& spec, std::uint64_t seed);

/// What an emulated tracker senses: pupil and corneal reflection in
/// eye-image pixels; a blink is a loss of track (eyetracker spec §2.6).
class SubjectEyeSource final : public eye::EyeSensorSource {
 public:
  explicit SubjectEyeSource(const motion::ScriptedSubject& subject) : subject_(&subject) {}
  [[nodiscard]] eye::EyeReading readingAt(Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
};

}  // namespace director::rig
