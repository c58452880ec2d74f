// SPDX-License-Identifier: MIT
/// @file
/// @brief Left and right: the side factor and the mirrored DOF, point and
///        segment of the other side (skeleton.hpp lays the right side out
///        as the left plus a fixed stride).
#pragma once

#include "core/body/inputs.hpp"
#include "core/body/skeleton.hpp"

namespace director::body {

/// m: +1 for the right side, −1 for the left. Mirror-image formulas are
/// written once with it (joint_angles.hpp).
[[nodiscard]] constexpr double sideFactor(Side side) {
  return side == Side::Right ? 1.0 : -1.0;
}

/// The DOF, point or segment of `left` on `side`.
[[nodiscard]] constexpr Dof onSide(Dof left, Side side) {
  return side == Side::Left ? left : static_cast<Dof>(index(left) + kSideStride);
}
[[nodiscard]] constexpr Point onSide(Point left, Side side) {
  return side == Side::Left ? left : static_cast<Point>(index(left) + 4);
}
[[nodiscard]] constexpr Segment onSide(Segment left, Side side) {
  return side == Side::Left ? left : static_cast<Segment>(index(left) + 3);
}

[[nodiscard]] constexpr std::string_view sideName(Side side) {
  return side == Side::Left ? "left" : "right";
}

}  // namespace director::body
