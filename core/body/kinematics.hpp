// SPDX-License-Identifier: MIT
/// @file
/// @brief The joint-segment tree of Figure 3.2 rooted at the torso: a
///        posture (49 joint angles + the torso's pose) and the body's
///        dimensions → every segment frame T_W_Seg and every reported point.
///
/// Each joint-segment unit composes as T_d = T_p · T_j (Figure 3.5): the
/// distal segment's frame is the proximal one's, moved to the joint by a
/// static offset, times the joint's rotation from its angles
/// (joint_angles.hpp). World W is the thesis's frame: X toward the screen,
/// Y to the user's left, Z up, centimetres. The forward model uses this to
/// place the sensors; the body model uses it to "update transforms" after
/// it has solved the angles.
#pragma once

#include <array>

#include "core/body/dimensions.hpp"
#include "core/body/joint_angles.hpp"
#include "core/body/skeleton.hpp"

namespace director::body {

/// A whole posture: what a motion script produces at an instant.
struct Posture {
  std::array<double, kDofCount> angleDeg{};  ///< Appendix B angles
  Vec3 torsoPositionCm = Vec3::Zero();       ///< TorsoCenter in W
  Vec3 torsoEulerDeg = Vec3::Zero();         ///< roll, pitch, yaw (torsoRotation)

  [[nodiscard]] double angle(Dof d) const { return angleDeg[index(d)]; }
  double& angle(Dof d) { return angleDeg[index(d)]; }
};

/// The posture in the form the body model reports: shoulder elevation
/// ≥ 0 (a negative elevation becomes |e| at abduction + 180°), abduction in
/// (kAbductionLowDeg, +360], twists in (−180, 180]. Same pose, same sensors.
[[nodiscard]] Posture canonicalPosture(const Posture& posture);

/// Where every segment is ("update transforms").
struct BodyPose {
  std::array<Pose3, kSegmentCount> T_W_Seg{};  ///< columns N, O, A; translation P (proximal end)
  std::array<Vec3, kPointCount> pointCm{};

  [[nodiscard]] const Pose3& segment(Segment s) const { return T_W_Seg[index(s)]; }
  Pose3& segment(Segment s) { return T_W_Seg[index(s)]; }
  [[nodiscard]] const Vec3& point(Point p) const { return pointCm[index(p)]; }
  Vec3& point(Point p) { return pointCm[index(p)]; }
};

/// Static offsets of the tree, in the parent segment's frame.
[[nodiscard]] Vec3 shoulderInTorso(Side side, const BodyDimensions& dims);
[[nodiscard]] Vec3 neckBaseInTorso(const BodyDimensions& dims);
[[nodiscard]] Vec3 eyeInHead(const BodyDimensions& dims);

/// The whole tree for a posture.
[[nodiscard]] BodyPose forwardKinematics(const Posture& posture, const BodyDimensions& dims);

/// Fills the frame's angles (canonical form), positions, N/A vectors and
/// torso Euler angles from a posture and its pose.
void fillFrame(const Posture& canonical, const BodyPose& pose, BodyFrame& frame);

}  // namespace director::body
