// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements orientation.hpp: Orientation in the Flock of Birds' own conventions
///        (§5.2-§5.4).
#include "drivers/flock_of_birds/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace director::fob {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

Matrix3 transpose(const Matrix3& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}

Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += a[r * 3 + k] * b[k * 3 + c];
      out[r * 3 + c] = s;
    }
  }
  return out;
}

std::array<double, 3> applyMatrix(const Matrix3& m, const std::array<double, 3>& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

Matrix3 birdMatrixFromAngles(const Angles& a) {
  // §5.3, the manual's Euler form, element by element.
  const double sA = std::sin(a.azimuthDeg * kDeg), cA = std::cos(a.azimuthDeg * kDeg);
  const double sE = std::sin(a.elevationDeg * kDeg), cE = std::cos(a.elevationDeg * kDeg);
  const double sR = std::sin(a.rollDeg * kDeg), cR = std::cos(a.rollDeg * kDeg);
  return {cE * cA,
          cE * sA,
          -sE,
          -cR * sA + sR * sE * cA,
          cR * cA + sR * sE * sA,
          sR * cE,
          sR * sA + cR * sE * cA,
          -sR * cA + cR * sE * sA,
          cR * cE};
}

Matrix3 rotationFromAngles(const Angles& a) {
  return transpose(birdMatrixFromAngles(a));
}

Angles anglesFromRotation(const Matrix3& r) {
  // M = R^T: M13 = -sinE = R31, M12 = cosE sinA = R21, M11 = R11,
  // M23 = sinR cosE = R32, M33 = R33.
  const double sE = std::clamp(-r[6], -1.0, 1.0);
  Angles a;
  a.elevationDeg = std::asin(sE) / kDeg;
  if (std::abs(sE) < 1.0 - 1e-12) {
    a.azimuthDeg = std::atan2(r[3], r[0]) / kDeg;
    a.rollDeg = std::atan2(r[7], r[8]) / kDeg;
  } else {
    // Gimbal lock: put everything into azimuth.
    a.rollDeg = 0.0;
    a.azimuthDeg = std::atan2(-r[1], r[4]) / kDeg;
  }
  return a;
}

Matrix3 matrixFromQuaternion(const Quaternion& q) {
  const double w = q.q0, x = q.q1, y = q.q2, z = q.q3;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Quaternion quaternionFromMatrix(const Matrix3& m) {
  const double m11 = m[0], m12 = m[1], m13 = m[2];
  const double m21 = m[3], m22 = m[4], m23 = m[5];
  const double m31 = m[6], m32 = m[7], m33 = m[8];
  const double trace = m11 + m22 + m33;
  // Shepperd: pick the largest of 4 q0^2, 4 q1^2, 4 q2^2, 4 q3^2.
  const double t0 = 1 + trace, t1 = 1 + m11 - m22 - m33, t2 = 1 - m11 + m22 - m33,
               t3 = 1 - m11 - m22 + m33;
  Quaternion q;
  if (t0 >= t1 && t0 >= t2 && t0 >= t3) {
    const double s = 2 * std::sqrt(t0);  // 4 q0
    q = {s / 4, (m32 - m23) / s, (m13 - m31) / s, (m21 - m12) / s};
  } else if (t1 >= t2 && t1 >= t3) {
    const double s = 2 * std::sqrt(t1);  // 4 q1
    q = {(m32 - m23) / s, s / 4, (m12 + m21) / s, (m13 + m31) / s};
  } else if (t2 >= t3) {
    const double s = 2 * std::sqrt(t2);  // 4 q2
    q = {(m13 - m31) / s, (m12 + m21) / s, s / 4, (m23 + m32) / s};
  } else {
    const double s = 2 * std::sqrt(t3);  // 4 q3
    q = {(m21 - m12) / s, (m13 + m31) / s, (m23 + m32) / s, s / 4};
  }
  if (q.q0 < 0) q = {-q.q0, -q.q1, -q.q2, -q.q3};
  const double norm = std::sqrt(q.q0 * q.q0 + q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3);
  return {q.q0 / norm, q.q1 / norm, q.q2 / norm, q.q3 / norm};
}

Quaternion conjugate(const Quaternion& q) {
  return {q.q0, -q.q1, -q.q2, -q.q3};
}

std::string_view quaternionConventionName(QuaternionConvention c) {
  return c == QuaternionConvention::MatrixQuaternion ? "matrix" : "sensor";
}

std::optional<QuaternionConvention> parseQuaternionConvention(std::string_view name) {
  if (name == "matrix" || name == "b") return QuaternionConvention::MatrixQuaternion;
  if (name == "sensor" || name == "a") return QuaternionConvention::SensorOrientation;
  return std::nullopt;
}

Quaternion birdQuaternion(const Matrix3& rTS, QuaternionConvention convention) {
  // (b): the quaternion of M = R^T; (a): the quaternion of R itself.
  return convention == QuaternionConvention::MatrixQuaternion ? quaternionFromMatrix(transpose(rTS))
                                                              : quaternionFromMatrix(rTS);
}

Matrix3 rotationFromBirdQuaternion(const Quaternion& q, QuaternionConvention convention) {
  const Matrix3 r = matrixFromQuaternion(q);
  return convention == QuaternionConvention::MatrixQuaternion ? transpose(r) : r;
}

}  // namespace director::fob
