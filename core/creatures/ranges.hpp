// SPDX-License-Identifier: MIT
/// @file
/// @brief Joint ranges of the 49 DOFs: what "normalised by the joint's
///        range" (4.2.2) and the puppet map divide by.
///
/// The defaults are the body model's (core/body/ranges.hpp: the thesis's
/// elbow values of 3.2.3, Appendix B's finger ranges, AAOS adult ranges
/// for the rest, cited there), which the Body Model Server also sends in
/// its calibration block. A client that receives a calibration block
/// passes its ranges instead (JointRanges::set).
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "core/body/skeleton.hpp"

namespace director::creatures {

struct JointRange {
  double minDeg = 0.0;
  double maxDeg = 90.0;
  /// (value − min)/(max − min), clamped to 0..1.
  [[nodiscard]] double normalise(double deg) const;
  /// min + u·(max − min) (u not clamped).
  [[nodiscard]] double denormalise(double u) const { return minDeg + u * (maxDeg - minDeg); }
  [[nodiscard]] double span() const { return maxDeg - minDeg; }
};

class JointRanges {
 public:
  JointRanges();  ///< the defaults described above
  [[nodiscard]] const JointRange& range(body::Dof dof) const { return dof_[body::index(dof)]; }
  void set(body::Dof dof, JointRange r) { dof_[body::index(dof)] = r; }
  /// A segmenter channel name: a DOF name or "left.finger.flex" /
  /// "right.finger.flex" (0–90, like the finger joints it averages).
  [[nodiscard]] std::optional<JointRange> channel(std::string_view name) const;

 private:
  std::array<JointRange, body::kDofCount> dof_{};
};

}  // namespace director::creatures
