// SPDX-License-Identifier: MIT
/// @file
/// @brief Orientation in the Flock of Birds' own conventions (§5.2-§5.4):
///        Euler angles, the matrix M and the quaternion, and how they
///        relate to the usual rotation R_T_S (sensor frame expressed in
///        the transmitter frame).
///
/// Everything here is the bird's frame (§5.5: +X out of the screen, +Y
/// left, +Z down). Converting to the thesis's room frame is the body
/// model's job, not the driver's.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace director::fob {

/// Azimuth (about Z), elevation (about Y), roll (about X), degrees (§5.2).
struct Angles {
  double azimuthDeg = 0.0;
  double elevationDeg = 0.0;
  double rollDeg = 0.0;
  friend bool operator==(const Angles&, const Angles&) = default;
};

/// A 3x3 matrix, row-major: m[r * 3 + c] is row r + 1, column c + 1.
using Matrix3 = std::array<double, 9>;

/// q0 (scalar) first, as the bird sends it (§5.4).
struct Quaternion {
  double q0 = 1.0, q1 = 0.0, q2 = 0.0, q3 = 0.0;
  friend bool operator==(const Quaternion&, const Quaternion&) = default;
};

[[nodiscard]] Matrix3 transpose(const Matrix3& m);
[[nodiscard]] Matrix3 multiply(const Matrix3& a, const Matrix3& b);
[[nodiscard]] std::array<double, 3> applyMatrix(const Matrix3& m, const std::array<double, 3>& v);
[[nodiscard]] constexpr Matrix3 identityMatrix() {
  return {1, 0, 0, 0, 1, 0, 0, 0, 1};
}

/// R_T_S = Rz(A) * Ry(E) * Rx(R): the column-vector rotation taking sensor
/// coordinates to transmitter coordinates (§5.3).
[[nodiscard]] Matrix3 rotationFromAngles(const Angles& a);
/// §5.3: the matrix the bird sends, M = R_T_S transposed (row i of M is
/// sensor axis i in transmitter axes).
[[nodiscard]] Matrix3 birdMatrixFromAngles(const Angles& a);
/// The angles of a rotation R_T_S (elevation in [-90, 90]; at +-90 the
/// azimuth/roll split is arbitrary, §9 pitfall 16).
[[nodiscard]] Angles anglesFromRotation(const Matrix3& rTS);

/// Standard (Hamilton, column-vector) rotation matrix of a unit quaternion.
[[nodiscard]] Matrix3 matrixFromQuaternion(const Quaternion& q);
/// The unit quaternion of a rotation matrix, by Shepperd's method (the
/// largest of |q0..q3| is computed first, §5.4), normalised to q0 >= 0.
/// §5.4 UNCERTAIN: whether the bird normalises q0 >= 0 is undocumented; we
/// do, because q and -q are the same rotation and every driver studied
/// treats them alike.
[[nodiscard]] Quaternion quaternionFromMatrix(const Matrix3& r);
[[nodiscard]] Quaternion conjugate(const Quaternion& q);

/// §5.4 UNCERTAIN: which quaternion the bird sends.
enum class QuaternionConvention : std::uint8_t {
  /// Hypothesis (b), the default: the quaternion of M itself, so
  /// R(q) = M = R_T_S^T. Three independent drivers (VR Juggler, VESS,
  /// OpenTracker) conjugate what they receive, which fits this.
  MatrixQuaternion,
  /// Hypothesis (a): the quaternion of the sensor orientation R_T_S.
  SensorOrientation,
};
[[nodiscard]] std::string_view quaternionConventionName(QuaternionConvention c);
[[nodiscard]] std::optional<QuaternionConvention> parseQuaternionConvention(std::string_view name);

/// The quaternion a bird following `convention` sends for orientation R_T_S.
[[nodiscard]] Quaternion birdQuaternion(const Matrix3& rTS, QuaternionConvention convention);
/// R_T_S from a quaternion the bird sent under `convention`.
[[nodiscard]] Matrix3 rotationFromBirdQuaternion(const Quaternion& q,
                                                 QuaternionConvention convention);

}  // namespace director::fob
