// SPDX-License-Identifier: MIT
/// @file
/// @brief Rotation and frame helpers shared by the body model, its
///        calibration and the forward model, in degrees at the interface.
///
/// Conventions (docs/body-model.md § Frames): column vectors, right-handed
/// frames, `R_A_B` maps coordinates in frame B to frame A (its columns are
/// B's axes seen in A), `T_A_B` is the rigid transform with the same
/// meaning. A segment frame's columns are the thesis's N, O, A vectors
/// (Figure 3.4) and its translation is P.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace director::body {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// A rigid transform T_A_B (rotation R_A_B, translation = B's origin in A).
using Pose3 = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;
[[nodiscard]] constexpr double degToRad(double deg) {
  return deg * (kPi / 180.0);
}
[[nodiscard]] constexpr double radToDeg(double rad) {
  return rad * (180.0 / kPi);
}

/// Right-handed rotations about the x, y and z axes by `deg` degrees.
[[nodiscard]] Mat3 rotX(double deg);
[[nodiscard]] Mat3 rotY(double deg);
[[nodiscard]] Mat3 rotZ(double deg);

/// `deg` wrapped into (−180, 180].
[[nodiscard]] double wrapDeg(double deg);
/// `deg` wrapped into (lo, lo + 360].
[[nodiscard]] double wrapDegAbove(double deg, double lo);

/// R = Rz(z) · Ry(y) · Rx(x): the Z-Y-X Euler form used by the Flock
/// (azimuth, elevation, roll; flock spec §5.2) and by the torso's yaw,
/// pitch, roll.
[[nodiscard]] Mat3 fromZyxDeg(double zDeg, double yDeg, double xDeg);
/// The inverse of fromZyxDeg: (z, y, x) with y in [−90, 90]. At y = ±90
/// (gimbal lock) x is reported as 0 and z carries the whole rotation.
[[nodiscard]] Vec3 toZyxDeg(const Mat3& R);

/// The minimal rotation taking unit vector `from` onto unit vector `to`
/// (about the axis from × to). Exact and continuous everywhere except when
/// `to` = −`from`, where the axis is undefined and a rotation by 180° about
/// an axis perpendicular to `from` is returned.
[[nodiscard]] Mat3 swingRotation(const Vec3& from, const Vec3& to);

/// The signed angle (degrees, (−180, 180]) that rotates `from` onto `to`
/// about `axis` (both are projected onto the plane perpendicular to axis).
[[nodiscard]] double signedAngleDeg(const Vec3& from, const Vec3& to, const Vec3& axis);

/// The rotation nearest to `M` (polar decomposition by SVD).
[[nodiscard]] Mat3 nearestRotation(const Mat3& M);

/// The component of `v` perpendicular to unit `axis`, normalised; zero if v
/// is (numerically) parallel to the axis.
[[nodiscard]] Vec3 perpendicularUnit(const Vec3& v, const Vec3& axis);

[[nodiscard]] Pose3 makePose(const Mat3& R, const Vec3& p);

}  // namespace director::body
