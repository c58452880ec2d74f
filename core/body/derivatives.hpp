// SPDX-License-Identifier: MIT
/// @file
/// @brief The client's second and third levels of access (thesis 4.1):
///        per-DOF velocity and acceleration, and those of every point,
///        derived from successive body frames.
///
/// With three frames at t₀ < t₁ < t₂ the derivatives at t₂ are those of the
/// quadratic through the three values (exact for motion with constant
/// acceleration, second-order accurate otherwise, and causal: no look-
/// ahead); with two frames the velocity is the backward difference and the
/// acceleration is not yet known. Angle differences are wrapped into
/// (−180°, 180°], so an angle crossing its branch cut (abduction at 270°,
/// a twist at ±180°) does not produce a spike. A frame whose updatedAt is
/// not later than the previous one is ignored.
#pragma once

#include <array>

#include "core/body/geometry.hpp"
#include "core/body/skeleton.hpp"

namespace director::body {

class FrameDerivatives {
 public:
  void push(const BodyFrame& frame);
  void reset() { *this = FrameDerivatives(); }

  [[nodiscard]] bool hasVelocity() const { return count_ >= 2; }
  [[nodiscard]] bool hasAcceleration() const { return count_ >= 3; }

  [[nodiscard]] const std::array<double, kDofCount>& velocityDegPerS() const { return velocity_; }
  [[nodiscard]] const std::array<double, kDofCount>& accelerationDegPerS2() const {
    return acceleration_;
  }
  [[nodiscard]] double velocity(Dof d) const { return velocity_[index(d)]; }
  [[nodiscard]] double acceleration(Dof d) const { return acceleration_[index(d)]; }
  [[nodiscard]] const std::array<Vec3, kPointCount>& pointVelocityCmPerS() const {
    return pointVelocity_;
  }
  [[nodiscard]] const std::array<Vec3, kPointCount>& pointAccelerationCmPerS2() const {
    return pointAcceleration_;
  }

 private:
  struct Sample {
    Instant at{};
    std::array<double, kDofCount> angle{};
    std::array<Vec3, kPointCount> point{};
  };
  std::array<Sample, 3> history_{};  // [0] oldest … [2] newest (of count_)
  std::size_t count_ = 0;
  std::array<double, kDofCount> velocity_{};
  std::array<double, kDofCount> acceleration_{};
  std::array<Vec3, kPointCount> pointVelocity_{};
  std::array<Vec3, kPointCount> pointAcceleration_{};
};

}  // namespace director::body
