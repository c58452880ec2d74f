// SPDX-License-Identifier: MIT
/// @file
/// @brief Joint-segments (3.3.1): rotations applied to a joint's DOFs in order.
#include <gtest/gtest.h>

#include "core/creatures/joint_segment.hpp"

namespace director::creatures {
namespace {

constexpr double kEps = 1e-9;

Hierarchy arm() {
  Hierarchy h;
  JointSegment upper;
  upper.name = "upper";
  upper.jointOffsetCm = {0, 20, 0};
  upper.boneCm = {0, 0, -30};
  upper.dofs = {{"abduction", Axis::Z, 1}, {"elevation", Axis::Y, -1}, {"twist", Axis::Z, 1}};
  const int u = h.attach(upper);
  JointSegment fore;
  fore.name = "fore";
  fore.parent = u;
  fore.jointOffsetCm = {0, 0, -30};
  fore.boneCm = {0, 0, -27};
  fore.dofs = {{"flex", Axis::Y, -1}};
  h.attach(fore);
  return h;
}

Eigen::Vector3d end(const Hierarchy& h, int i) {
  return h.worldTransforms()[static_cast<std::size_t>(i)] * h.segment(i).boneCm;
}

TEST(JointSegment, UpdateJointAnglesTakesOneValuePerDofInOrder) {
  Hierarchy h = arm();
  const int u = h.find("upper");
  h.updateJointAngles(u, {90.0, 90.0});  // twist keeps its angle
  EXPECT_EQ(h.segment(u).angleDeg, (std::vector<double>{90.0, 90.0, 0.0}));
  h.updateJointAngles(u, {1.0, 2.0, 3.0, 4.0});  // extra values ignored
  EXPECT_EQ(h.segment(u).angleDeg, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(h.find("nope"), -1);
}

TEST(JointSegment, RotationOrderIsAzimuthThenElevation) {
  Hierarchy h = arm();
  const int u = h.find("upper");
  // Elevation 90 alone: the arm points forward.
  h.updateJointAngles(u, {0.0, 90.0, 0.0});
  EXPECT_TRUE(end(h, u).isApprox(Eigen::Vector3d(30, 20, 0), kEps)) << end(h, u).transpose();
  // Abduction 90 then elevation 90: sideways (+Y), away from the body.
  h.updateJointAngles(u, {90.0, 90.0, 0.0});
  EXPECT_TRUE(end(h, u).isApprox(Eigen::Vector3d(0, 50, 0), kEps)) << end(h, u).transpose();
  // The other order would give a different pose: elevation about Y first
  // then abduction about the already-rotated Z leaves the arm forward.
  const Eigen::Matrix3d swapped = rotationAbout(Axis::Y, -90) * rotationAbout(Axis::Z, 90);
  EXPECT_FALSE((swapped * Eigen::Vector3d(0, 0, -30)).isApprox(Eigen::Vector3d(0, 30, 0), 1e-6));
  // Twist turns about the arm's own axis: the end does not move, the
  // forearm (flexed) does.
  const int f = h.find("fore");
  h.updateJointAngles(f, {90.0});
  h.updateJointAngles(u, {0.0, 90.0, 0.0});
  const Eigen::Vector3d before = end(h, f);
  EXPECT_TRUE(before.isApprox(Eigen::Vector3d(30, 20, 27), kEps)) << before.transpose();
  h.updateJointAngles(u, {0.0, 90.0, 90.0});
  EXPECT_TRUE(end(h, u).isApprox(Eigen::Vector3d(30, 20, 0), kEps));
  EXPECT_FALSE(end(h, f).isApprox(before, 1e-6));
}

TEST(JointSegment, RootPoseMovesTheWholeHierarchy) {
  Hierarchy h = arm();
  h.rootPose.translation() = Eigen::Vector3d(100, 0, 50);
  EXPECT_TRUE(end(h, h.find("fore")).isApprox(Eigen::Vector3d(100, 20, -7), kEps));
}

}  // namespace
}  // namespace director::creatures
