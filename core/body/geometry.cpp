// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements geometry.hpp: Rotation and frame helpers shared by the body model, its
///        calibration and the forward model, in degrees at the interface.
#include "core/body/geometry.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace director::body {

Mat3 rotX(double deg) {
  const double c = std::cos(degToRad(deg));
  const double s = std::sin(degToRad(deg));
  Mat3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Mat3 rotY(double deg) {
  const double c = std::cos(degToRad(deg));
  const double s = std::sin(degToRad(deg));
  Mat3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Mat3 rotZ(double deg) {
  const double c = std::cos(degToRad(deg));
  const double s = std::sin(degToRad(deg));
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

double wrapDeg(double deg) {
  return wrapDegAbove(deg, -180.0);
}

double wrapDegAbove(double deg, double lo) {
  double v = std::fmod(deg - lo, 360.0);
  if (v <= 0.0) v += 360.0;
  return v + lo;
}

Mat3 fromZyxDeg(double zDeg, double yDeg, double xDeg) {
  return rotZ(zDeg) * rotY(yDeg) * rotX(xDeg);
}

Vec3 toZyxDeg(const Mat3& R) {
  // R = Rz(z) Ry(y) Rx(x): R(2,0) = −sin y, R(1,0)/R(0,0) = tan z,
  // R(2,1)/R(2,2) = tan x.
  const double cy = std::hypot(R(0, 0), R(1, 0));
  const double y = std::atan2(-R(2, 0), cy);
  double z = 0.0;
  double x = 0.0;
  if (cy > 1e-9) {
    z = std::atan2(R(1, 0), R(0, 0));
    x = std::atan2(R(2, 1), R(2, 2));
  } else {
    // Gimbal lock: only z ∓ x is defined; report x = 0.
    z = std::atan2(-R(0, 1), R(1, 1));
  }
  return {radToDeg(z), radToDeg(y), radToDeg(x)};
}

Mat3 swingRotation(const Vec3& from, const Vec3& to) {
  const Vec3 a = from.normalized();
  const Vec3 b = to.normalized();
  const Vec3 axis = a.cross(b);
  const double s = axis.norm();
  const double c = a.dot(b);
  if (s < 1e-12) {
    if (c > 0) return Mat3::Identity();
    // Opposite vectors: turn 180° about any axis perpendicular to `from`.
    Vec3 p = a.cross(Vec3::UnitX());
    if (p.norm() < 1e-6) p = a.cross(Vec3::UnitY());
    return Eigen::AngleAxisd(kPi, p.normalized()).toRotationMatrix();
  }
  return Eigen::AngleAxisd(std::atan2(s, c), axis / s).toRotationMatrix();
}

double signedAngleDeg(const Vec3& from, const Vec3& to, const Vec3& axis) {
  const Vec3 n = axis.normalized();
  const Vec3 f = from - from.dot(n) * n;
  const Vec3 t = to - to.dot(n) * n;
  return radToDeg(std::atan2(f.cross(t).dot(n), f.dot(t)));
}

Mat3 nearestRotation(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Vec3 perpendicularUnit(const Vec3& v, const Vec3& axis) {
  const Vec3 p = v - v.dot(axis) * axis;
  const double n = p.norm();
  return n < 1e-12 ? Vec3::Zero() : Vec3(p / n);
}

Pose3 makePose(const Mat3& R, const Vec3& p) {
  Pose3 T = Pose3::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

}  // namespace director::body
