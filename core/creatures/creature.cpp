// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements creature.hpp: What every animated creature is to the animation engine, and
///        the state one animation cycle reports for it.
#include "core/creatures/creature.hpp"

#include <cmath>
#include <limits>

namespace director::creatures {

const SegmentState* CreatureState::segment(std::string_view n) const {
  for (const auto& s : segments) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

double CreatureState::angle(std::string_view segmentName, std::string_view dof) const {
  if (const auto* s = segment(segmentName)) {
    for (const auto& [dofName, deg] : s->dofs) {
      if (dofName == dof) return deg;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

CreatureState describe(std::string name, std::string kind, const Hierarchy& h,
                       const std::vector<double>& colors) {
  CreatureState state;
  state.name = std::move(name);
  state.kind = std::move(kind);
  state.rootCm = h.rootPose.translation();
  state.rootOrientation = Eigen::Quaterniond(h.rootPose.rotation());
  const auto world = h.worldTransforms();
  state.segments.reserve(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    const auto& seg = h.segments()[i];
    SegmentState s;
    s.name = seg.name;
    s.parent = seg.parent;
    s.jointCm = world[i].translation();
    s.endCm = world[i] * seg.boneCm;
    s.orientation = Eigen::Quaterniond(world[i].rotation());
    s.scale = seg.scale;
    for (std::size_t d = 0; d < seg.dofs.size(); ++d)
      s.dofs.emplace_back(seg.dofs[d].name, seg.angleDeg[d]);
    if (i < colors.size()) s.color = colors[i];
    state.segments.push_back(std::move(s));
  }
  return state;
}

}  // namespace director::creatures
