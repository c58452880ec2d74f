// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements glove.hpp: The glove's sensors as the model sees them.
#include "core/body/glove.hpp"

#include "core/body/sides.hpp"

namespace director::body {
namespace {

using K = GloveSensorKind;

// cyberglove spec §5.2: the 22-sensor glove adds a DIP after each finger's PIP.
constexpr std::array<GloveSensor, 22> kGlove22 = {{
    {"thumb.rotation", K::Unmodelled, Dof::LeftThumbMcp},
    {"thumb.mcp", K::Joint, Dof::LeftThumbMcp},
    {"thumb.ip", K::Joint, Dof::LeftThumbIp},
    {"abduction.thumb-fore", K::Joint, Dof::LeftThumbForeAbduction},
    {"fore.mcp", K::Joint, Dof::LeftForeMcp},
    {"fore.pip", K::Joint, Dof::LeftForePip},
    {"fore.dip", K::Dip, Dof::LeftForePip},
    {"middle.mcp", K::Joint, Dof::LeftMiddleMcp},
    {"middle.pip", K::Joint, Dof::LeftMiddlePip},
    {"middle.dip", K::Dip, Dof::LeftMiddlePip},
    {"abduction.fore-middle", K::Joint, Dof::LeftForeMiddleAbduction},
    {"ring.mcp", K::Joint, Dof::LeftRingMcp},
    {"ring.pip", K::Joint, Dof::LeftRingPip},
    {"ring.dip", K::Dip, Dof::LeftRingPip},
    {"abduction.middle-ring", K::Joint, Dof::LeftMiddleRingAbduction},
    {"pinkie.mcp", K::Joint, Dof::LeftPinkieMcp},
    {"pinkie.pip", K::Joint, Dof::LeftPinkiePip},
    {"pinkie.dip", K::Dip, Dof::LeftPinkiePip},
    {"abduction.ring-pinkie", K::Joint, Dof::LeftRingPinkieAbduction},
    {"palm.arch", K::Joint, Dof::LeftPalmArch},
    {"wrist.pitch", K::Joint, Dof::LeftWristPitch},
    {"wrist.yaw", K::Joint, Dof::LeftWristYaw},
}};

// cyberglove spec §5.1: the 18-sensor glove is the same in the same order
// without the DIPs (its default mask 0x7BBB3F lacks bits 6, 10, 14, 18).
constexpr std::array<GloveSensor, 18> withoutDips() {
  std::array<GloveSensor, 18> out{};
  std::size_t n = 0;
  for (const GloveSensor& s : kGlove22) {
    if (s.kind != K::Dip) out[n++] = s;
  }
  return out;
}
constexpr std::array<GloveSensor, 18> kGlove18 = withoutDips();

}  // namespace

std::span<const GloveSensor> gloveSensors(int count) {
  if (count == 18) return kGlove18;
  if (count == 22) return kGlove22;
  return {};
}

double sensorAngleDeg(const GloveSensor& sensor, Side side,
                      const std::array<double, kDofCount>& angleDeg) {
  switch (sensor.kind) {
    case K::Joint:
      return angleDeg[index(onSide(sensor.dof, side))];
    case K::Dip:
      return kDipPerPip * angleDeg[index(onSide(sensor.dof, side))];
    case K::Unmodelled:
      return kThumbRotationRange.min;
  }
  return 0.0;
}

Range sensorRange(const GloveSensor& sensor) {
  switch (sensor.kind) {
    case K::Joint:
      return dofRange(sensor.dof);
    case K::Dip: {
      const Range r = dofRange(sensor.dof);
      return {kDipPerPip * r.min, kDipPerPip * r.max};
    }
    case K::Unmodelled:
      return kThumbRotationRange;
  }
  return {};
}

SensorCalibration sensorFromRange(double rawAtMin, double rawAtMax, Range angle) {
  SensorCalibration c;
  c.gainDegPerCount = angle.span() / (rawAtMax - rawAtMin);
  c.offset = rawAtMin - angle.min / c.gainDegPerCount;
  return c;
}

}  // namespace director::body
