// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements joint_angles.hpp: The joints of Table 3.1 in both directions.
#include "core/body/joint_angles.hpp"

#include <cmath>

namespace director::body {

Mat3 torsoRotation(const Vec3& rpy) {
  return fromZyxDeg(rpy[2], rpy[1], rpy[0]);
}

Vec3 torsoEulerDeg(const Mat3& R) {
  const Vec3 zyx = toZyxDeg(R);
  return {zyx[2], zyx[1], zyx[0]};
}

Mat3 shoulderFixedFrame() {
  return rotX(180.0);
}

Vec3 upperArmDirection(Side side, double e, double a) {
  const double m = sideFactor(side);
  const double se = std::sin(degToRad(e));
  return {se * std::cos(degToRad(m * a)), se * std::sin(degToRad(m * a)), std::cos(degToRad(e))};
}

Mat3 shoulderRotation(Side side, const ShoulderAngles& s) {
  const double m = sideFactor(side);
  const Mat3 swing = rotZ(m * s.abductionDeg) * rotY(s.elevationDeg) * rotZ(-m * s.abductionDeg);
  return swing * rotZ(m * s.twistDeg);
}

double shoulderElevationDeg(const Vec3& u) {
  return radToDeg(std::atan2(std::hypot(u.x(), u.y()), u.z()));
}

std::optional<double> shoulderAbductionDeg(Side side, const Vec3& u) {
  if (shoulderElevationDeg(u) < kAbductionUndefinedBelowDeg) return std::nullopt;
  const double m = sideFactor(side);
  return wrapDegAbove(m * radToDeg(std::atan2(u.y(), u.x())), kAbductionLowDeg);
}

double shoulderTwistDeg(Side side, const Mat3& R) {
  const Vec3 u = R.col(2);
  const Mat3 twist = swingRotation(Vec3::UnitZ(), u).transpose() * R;  // = Rz(m·twist)
  return wrapDeg(sideFactor(side) * radToDeg(std::atan2(twist(1, 0), twist(0, 0))));
}

ShoulderAngles shoulderAngles(Side side, const Mat3& R, double heldAbductionDeg) {
  const Vec3 u = R.col(2);
  ShoulderAngles s;
  s.elevationDeg = shoulderElevationDeg(u);
  s.abductionDeg = shoulderAbductionDeg(side, u).value_or(heldAbductionDeg);
  s.twistDeg = shoulderTwistDeg(side, R);
  return s;
}

Mat3 elbowRotation(Side side, double flexDeg, double twistDeg) {
  return rotY(flexDeg) * rotZ(sideFactor(side) * (90.0 + twistDeg));
}

double elbowFlexDeg(const Vec3& a, const Vec3& b) {
  return radToDeg(std::atan2(a.cross(b).norm(), -a.dot(b)));
}

double elbowTwistFromNormalDeg(Side side, const Vec3& a, const Vec3& en, const Vec3& wn) {
  const double phi = radToDeg(std::atan2(en.cross(wn).dot(a), en.dot(wn)));
  return wrapDeg(sideFactor(side) * phi - 90.0);
}

std::optional<double> elbowTwistDeg(Side side, const Vec3& a, const Vec3& b, const Vec3& wn) {
  const Vec3 en = a.cross(b).cross(a);
  const double n = en.norm();
  if (n < 1e-9) return std::nullopt;
  return elbowTwistFromNormalDeg(side, a, en / n, wn);
}

Mat3 wristRotation(Side side, double pitchDeg, double yawDeg) {
  return rotY(pitchDeg) * rotX(-sideFactor(side) * yawDeg);
}

Vec3 headUpDirection(double e, double a) {
  return rotX(a) * rotY(-e) * Vec3::UnitZ();
}

Mat3 neckRotation(const NeckAngles& n) {
  return swingRotation(Vec3::UnitZ(), headUpDirection(n.elevationDeg, n.abductionDeg)) *
         rotZ(-n.twistDeg);
}

NeckAngles neckAngles(const Mat3& R) {
  // up = (−sin e, −cos e · sin a, cos e · cos a).
  const Vec3 up = R.col(2);
  NeckAngles n;
  n.elevationDeg = radToDeg(std::atan2(-up.x(), std::hypot(up.y(), up.z())));
  n.abductionDeg = radToDeg(std::atan2(-up.y(), up.z()));
  const Mat3 twist = swingRotation(Vec3::UnitZ(), up).transpose() * R;  // = Rz(−twist)
  n.twistDeg = wrapDeg(-radToDeg(std::atan2(twist(1, 0), twist(0, 0))));
  return n;
}

Vec3 gazeDirection(double az, double el) {
  return rotZ(az) * rotY(-el) * Vec3::UnitX();
}

}  // namespace director::body
