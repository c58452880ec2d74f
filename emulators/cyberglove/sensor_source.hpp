// SPDX-License-Identifier: MIT
/// @file
/// @brief What the emulated glove senses: raw sensor readings plus the
///        glove's plug and wrist-switch state, at an instant.
///
/// The device model asks its source at the instant it samples (the start of
/// each record's digitising, §6.2). A source can be a raw-value script
/// (raw_script.hpp, `director emulate glove --raw-motion`), a constant, or
/// the body model's forward model (posture → ideal sensor readings:
/// rig::SubjectGloveSource in rig/devices/glove.hpp, `--motion`).
#pragma once

#include <array>
#include <cstdint>

#include "core/time.hpp"
#include "drivers/cyberglove/protocol.hpp"

namespace director::glove {

/// One reading of the whole glove.
struct SensorFrame {
  /// Raw readings indexed by mask bit (`Sensor`, spec §5): slot 0 is the
  /// thumb rotation sensor, slot 21 wrist pitch, and so on. Any byte value;
  /// the device clamps to 1..254 before sending (§4.2). Slots the glove does
  /// not have are ignored.
  std::array<std::uint8_t, kMaskBits> raw{};
  bool plugged = true;         ///< the glove's cable is in the CGIU
  bool switchPressed = false;  ///< the wrist switch is held down (each press toggles it)
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /// The reading at `t`. Called on the executor's thread, at most once per
  /// record plus once per status query; must not block.
  [[nodiscard]] virtual SensorFrame read(Instant t) = 0;
};

/// A glove held still: the same frame forever.
class ConstantSource final : public SensorSource {
 public:
  explicit ConstantSource(SensorFrame frame = {}) : frame_(frame) {}
  /// Every sensor reads `value`.
  static ConstantSource uniform(std::uint8_t value) {
    SensorFrame f;
    f.raw.fill(value);
    return ConstantSource(f);
  }
  [[nodiscard]] SensorFrame read(Instant) override { return frame_; }
  void set(const SensorFrame& frame) { frame_ = frame; }

 private:
  SensorFrame frame_;
};

}  // namespace director::glove
