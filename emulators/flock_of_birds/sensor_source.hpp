// SPDX-License-Identifier: MIT
/// @file
/// @brief What each emulated bird senses: the seam between a motion model
///        (the body model's forward model, a script, a test) and the
///        device model.
///
/// Plain types only, so the forward model can implement `SensorSource`
/// without knowing the Flock's wire format.
#pragma once

#include <array>
#include <cstdint>
#include <map>

#include "core/time.hpp"
#include "drivers/flock_of_birds/orientation.hpp"

namespace director::fob::emu {

/// One bird's true reading at one instant.
struct BirdReading {
  /// Sensor centre in the transmitter frame, inches (§5.5: +X out of the
  /// screen toward the user, +Y left, +Z down).
  std::array<double, 3> positionIn{};
  /// R_T_S: the sensor frame expressed in the transmitter frame.
  Matrix3 orientation = identityMatrix();
  /// Button byte value (§4.3): 0x00, 0x10, 0x30 or 0x70.
  std::uint8_t buttons = 0;
  /// Metal distortion indicator (§3 METAL): 0..127.
  std::uint8_t metal = 0;
};

/// The world as the birds sense it. `read` is called at each measurement
/// instant of the flock (and for POINT requests with no measurement yet);
/// it must be deterministic in (fbbAddress, t) for reproducible runs.
class SensorSource {
 public:
  virtual ~SensorSource() = default;
  [[nodiscard]] virtual BirdReading read(int fbbAddress, Instant t) = 0;
};

/// Every bird holds a fixed reading (tests).
class StaticSource final : public SensorSource {
 public:
  StaticSource() = default;
  explicit StaticSource(BirdReading all) : fallback_(all) {}
  void set(int fbbAddress, const BirdReading& reading) { readings_[fbbAddress] = reading; }
  BirdReading read(int fbbAddress, Instant) override {
    const auto it = readings_.find(fbbAddress);
    return it == readings_.end() ? fallback_ : it->second;
  }

 private:
  BirdReading fallback_;
  std::map<int, BirdReading> readings_;
};

}  // namespace director::fob::emu
