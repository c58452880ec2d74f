// SPDX-License-Identifier: MIT
/// @file
/// @brief The glove's sensors as the model sees them: which joint each raw
///        byte measures (one table, in the glove's record order), and
///        Equation C1 that turns a raw value into that joint's angle.
///
/// Record order: cyberglove spec §5.1 (18 sensors) and §5.2 (22). Every
/// thesis hand DOF (15 per hand) plus wrist pitch and yaw has a sensor. Two
/// kinds of sensor have no DOF in the 49: the thumb rotation (TMJ roll
/// across the palm), which the model does not use; and on the 22-sensor
/// glove the four DIP sensors, which follow their finger's PIP by the usual
/// coupling DIP ≈ ⅔ PIP (C. Rijpkema & M. Girard, "Computer animation of
/// knowledge-based human grasping", SIGGRAPH 1991) so that the forward
/// model can emit realistic values and the calibration can fit them.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "core/body/inputs.hpp"
#include "core/body/ranges.hpp"

namespace director::body {

enum class GloveSensorKind : std::uint8_t {
  Joint,       ///< measures `dof` directly
  Dip,         ///< follows `dof` (a PIP) by kDipPerPip
  Unmodelled,  ///< no DOF in the model (thumb rotation)
};
inline constexpr double kDipPerPip = 2.0 / 3.0;
/// The angular range given to the unmodelled thumb-rotation sensor.
inline constexpr Range kThumbRotationRange{0.0, 90.0};

struct GloveSensor {
  std::string_view name;  ///< "thumb.rotation", "fore.pip", "wrist.pitch"
  GloveSensorKind kind;
  Dof dof;  ///< left-side DOF (Joint, Dip); unused for Unmodelled
};

/// The sensors of an 18- or 22-sensor glove in record order; empty for any
/// other count.
[[nodiscard]] std::span<const GloveSensor> gloveSensors(int count);

/// The angle a sensor stands for, given the posture's angles (the
/// forward direction of the table: Joint → the DOF, Dip → ⅔ of the PIP,
/// Unmodelled → the low end of its range).
[[nodiscard]] double sensorAngleDeg(const GloveSensor& sensor, Side side,
                                    const std::array<double, kDofCount>& angleDeg);
/// The range a sensor's angle spans (the DOF's range, ⅔ of it for a DIP).
[[nodiscard]] Range sensorRange(const GloveSensor& sensor);

/// One sensor's calibration: Equation C1, angle = (raw − offset) × gain.
struct SensorCalibration {
  double offset = 0.0;  ///< raw counts at angle 0
  double gainDegPerCount =
      1.0;  ///< may be negative (a sensor that reads lower as the joint flexes)
  friend bool operator==(const SensorCalibration&, const SensorCalibration&) = default;
};

/// Equation C1.
[[nodiscard]] constexpr double angleFromRaw(double raw, const SensorCalibration& c) {
  return (raw - c.offset) * c.gainDegPerCount;
}
/// Equation C1 inverted: the raw value a sensor reads at `angleDeg` (the
/// forward model's direction; unquantised).
[[nodiscard]] constexpr double rawFromAngle(double angleDeg, const SensorCalibration& c) {
  return angleDeg / c.gainDegPerCount + c.offset;
}
/// The thesis's construction of C1 from a sensor's range:
/// gain = (angular range) / (sensor range), offset = min raw − min angle / gain,
/// where the raw value `rawAtMin` is read at `angleMin` and `rawAtMax` at
/// `angleMax`. rawAtMin ≠ rawAtMax.
[[nodiscard]] SensorCalibration sensorFromRange(double rawAtMin, double rawAtMax, Range angle);

/// One glove's calibration: every sensor in record order.
struct GloveCalibration {
  int sensors = 18;
  std::array<SensorCalibration, kMaxGloveSensors> sensor{};
  friend bool operator==(const GloveCalibration&, const GloveCalibration&) = default;
};

/// Raw bytes clamp to 1..254 on the wire (cyberglove spec §4.2: 0 is the
/// terminator; 255 is uncertain, so the emulator avoids it).
inline constexpr int kGloveRawMin = 1;
inline constexpr int kGloveRawMax = 254;

}  // namespace director::body
