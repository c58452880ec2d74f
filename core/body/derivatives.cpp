// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements derivatives.hpp: The client's second and third levels of access (thesis 4.1).
#include "core/body/derivatives.hpp"

namespace director::body {

void FrameDerivatives::push(const BodyFrame& frame) {
  if (count_ > 0 && frame.updatedAt <= history_[2].at) return;
  history_[0] = history_[1];
  history_[1] = history_[2];
  history_[2] = {frame.updatedAt, frame.angleDeg, frame.positionCm};
  if (count_ < 3) ++count_;
  if (count_ < 2) return;

  const Sample& s0 = history_[0];
  const Sample& s1 = history_[1];
  const Sample& s2 = history_[2];
  const double dt1 = toSeconds(s2.at - s1.at);
  if (count_ == 2) {
    for (std::size_t i = 0; i < kDofCount; ++i)
      velocity_[i] = wrapDeg(s2.angle[i] - s1.angle[i]) / dt1;
    for (std::size_t p = 0; p < kPointCount; ++p)
      pointVelocity_[p] = (s2.point[p] - s1.point[p]) / dt1;
    return;
  }
  // The quadratic through (t0, x0), (t1, x1), (t2, x2), differentiated at t2.
  const double dt0 = toSeconds(s1.at - s0.at);
  for (std::size_t i = 0; i < kDofCount; ++i) {
    const double slope0 = wrapDeg(s1.angle[i] - s0.angle[i]) / dt0;
    const double slope1 = wrapDeg(s2.angle[i] - s1.angle[i]) / dt1;
    acceleration_[i] = 2.0 * (slope1 - slope0) / (dt0 + dt1);
    velocity_[i] = slope1 + acceleration_[i] * (dt1 / 2.0);
  }
  for (std::size_t p = 0; p < kPointCount; ++p) {
    const Vec3 slope0 = (s1.point[p] - s0.point[p]) / dt0;
    const Vec3 slope1 = (s2.point[p] - s1.point[p]) / dt1;
    pointAcceleration_[p] = 2.0 * (slope1 - slope0) / (dt0 + dt1);
    pointVelocity_[p] = slope1 + pointAcceleration_[p] * (dt1 / 2.0);
  }
}

}  // namespace director::body
