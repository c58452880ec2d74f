// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove adapter's public parts: its row's factory, the
///        emulator configuration a rig's glove asks for, and what an
///        emulated glove senses.
#pragma once

#include <memory>
#include <vector>

#include "core/motion/scripted_subject.hpp"
#include "emulators/cyberglove/device.hpp"
#include "emulators/cyberglove/sensor_source.hpp"
#include "rig/device_adapter.hpp"

namespace director::rig {

/// The table row's factory: one adapter per glove of `rig`, left first.
[[nodiscard]] std::vector<std::unique_ptr<DeviceAdapter>> gloveAdapters(const RigFile& rig);

/// "glove-left", "glove-right".
[[nodiscard]] std::string gloveName(body::Side side);
/// The line the CGIU starts at.
[[nodiscard]] link::LineSettings gloveLine(const GloveSpec& spec);
/// The emulator configuration a rig's glove asks for.
[[nodiscard]] glove::DeviceConfig gloveConfig(const GloveSpec& spec, std::uint64_t seed);

/// What an emulated glove senses: the scripted subject's record-order
/// bytes in the glove's mask slots (cyberglove spec §5: record order =
/// ascending bits of the hardware mask).
class SubjectGloveSource final : public glove::SensorSource {
 public:
  SubjectGloveSource(const motion::ScriptedSubject& subject, body::Side side)
      : subject_(&subject), side_(side) {}
  [[nodiscard]] glove::SensorFrame read(Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
  body::Side side_;
};

}  // namespace director::rig
