// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements sample.hpp: One bird's record as the driver hands it on.
#include "drivers/flock_of_birds/sample.hpp"

#include <cmath>

namespace director::fob {

std::optional<Matrix3> Sample::rotation() const {
  if (angles) return rotationFromAngles(*angles);
  if (matrix) return transpose(*matrix);  // §5.3: M = R^T
  if (quaternion) {
    Quaternion q = *quaternion;
    const double n = std::sqrt(q.q0 * q.q0 + q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3);
    if (n > 0) q = {q.q0 / n, q.q1 / n, q.q2 / n, q.q3 / n};
    return rotationFromBirdQuaternion(q, convention);
  }
  return std::nullopt;
}

Sample makeSample(const DecodedRecord& record, double fs, QuaternionConvention convention) {
  Sample s;
  s.address = record.address;
  s.format = record.shape.format;
  s.words = record.words;
  s.button = record.button;
  s.metal = record.metal;
  s.convention = convention;
  s.timing.firstByte = record.firstByte;
  s.timing.lastByte = record.lastByte;
  const RecordLayout& layout = record.shape.layout();
  const RecordValues v = scale(layout, record.words, fs);
  if (layout.hasPosition) {
    s.positionIn = v.positionIn;
    s.positionCm = std::array<double, 3>{v.positionIn[0] * kCmPerInch, v.positionIn[1] * kCmPerInch,
                                         v.positionIn[2] * kCmPerInch};
  }
  switch (layout.orientation) {
    case OrientationKind::Angles:
      s.angles = v.angles;
      break;
    case OrientationKind::Matrix:
      s.matrix = v.matrix;
      break;
    case OrientationKind::Quaternion:
      s.quaternion = v.quaternion;
      break;
    case OrientationKind::None:
      break;
  }
  return s;
}

}  // namespace director::fob
