// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements joint_segment.hpp: Joint-segments and articulated hierarchies (thesis 3.3.1).
#include "core/creatures/joint_segment.hpp"

#include <numbers>

namespace director::creatures {

Eigen::Matrix3d rotationAbout(Axis axis, double deg) {
  const double r = deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d a = axis == Axis::X   ? Eigen::Vector3d::UnitX()
                            : axis == Axis::Y ? Eigen::Vector3d::UnitY()
                                              : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(r, a).toRotationMatrix();
}

JointSegment makeSegment(std::string name, int parent, Eigen::Vector3d jointCm,
                         Eigen::Vector3d boneCm, std::vector<JointDof> dofs) {
  JointSegment s;
  s.name = std::move(name);
  s.parent = parent;
  s.jointOffsetCm = jointCm;
  s.boneCm = boneCm;
  s.dofs = std::move(dofs);
  return s;
}

int Hierarchy::attach(JointSegment segment) {
  segment.angleDeg.resize(segment.dofs.size(), 0.0);
  segments_.push_back(std::move(segment));
  return static_cast<int>(segments_.size()) - 1;
}

void Hierarchy::updateJointAngles(int segment, std::span<const double> anglesDeg) {
  auto& s = segments_[static_cast<std::size_t>(segment)];
  const std::size_t n = std::min(anglesDeg.size(), s.angleDeg.size());
  for (std::size_t i = 0; i < n; ++i) s.angleDeg[i] = anglesDeg[i];
}

int Hierarchy::find(std::string_view name) const {
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (segments_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Matrix3d Hierarchy::jointRotation(int segment) const {
  const auto& s = segments_[static_cast<std::size_t>(segment)];
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < s.dofs.size(); ++i) {
    r = r * rotationAbout(s.dofs[i].axis, s.dofs[i].sign * s.angleDeg[i]);
  }
  return r;
}

std::vector<Eigen::Isometry3d> Hierarchy::worldTransforms() const {
  std::vector<Eigen::Isometry3d> out(segments_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const auto& s = segments_[i];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = s.jointOffsetCm;
    local.linear() = jointRotation(static_cast<int>(i));
    out[i] = (s.parent < 0 ? rootPose : out[static_cast<std::size_t>(s.parent)]) * local;
  }
  return out;
}

}  // namespace director::creatures
