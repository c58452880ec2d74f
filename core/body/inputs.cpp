// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements inputs.hpp: What the body model consumes from the device layer, and what the
///        forward model produces for the emulators.
#include "core/body/inputs.hpp"

namespace director::body {

Vec3 BirdSample::flockAnglesDeg() const {
  return toZyxDeg(R_X_S);
}

BirdSample BirdSample::fromAngles(const Vec3& position, LengthUnit unit, double azDeg, double elDeg,
                                  double rollDeg, Instant measuredAt) {
  BirdSample s;
  s.position = position;
  s.unit = unit;
  s.R_X_S = fromZyxDeg(azDeg, elDeg, rollDeg);
  s.measuredAt = measuredAt;
  return s;
}

BirdSample BirdSample::fromFlockMatrix(const Vec3& position, LengthUnit unit, const Mat3& M,
                                       Instant measuredAt) {
  BirdSample s;
  s.position = position;
  s.unit = unit;
  // The words are 14-bit and +1.0 saturates to 0x7FFF (§5.3): snap the
  // transposed matrix back onto a rotation.
  s.R_X_S = nearestRotation(M.transpose());
  s.measuredAt = measuredAt;
  return s;
}

}  // namespace director::body
