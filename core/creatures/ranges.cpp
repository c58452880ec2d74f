// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements ranges.hpp: Joint ranges of the 49 DOFs.
#include "core/creatures/ranges.hpp"

#include <algorithm>

#include "core/body/ranges.hpp"
#include "core/segment/attention.hpp"

namespace director::creatures {

double JointRange::normalise(double deg) const {
  const double s = span();
  if (s <= 0.0) return 0.0;
  return std::clamp((deg - minDeg) / s, 0.0, 1.0);
}

JointRanges::JointRanges() {
  // The ranges the Body Model Server serves in its calibration block
  // (core/body/ranges.hpp, sources cited there): one table, so a bee
  // driven in-process and one driven by a BMS client normalise alike.
  for (std::size_t i = 0; i < body::kDofCount; ++i) {
    const body::Range r = body::dofRange(static_cast<body::Dof>(i));
    dof_[i] = JointRange{r.min, r.max};
  }
}

std::optional<JointRange> JointRanges::channel(std::string_view name) const {
  if (const auto dof = body::parseDof(name)) return range(*dof);
  if (const auto pair = segment::parsePairChannel(name)) {
    if (pair->first == segment::JointPair::Finger) return JointRange{0.0, 90.0};
    return range(*segment::pairDof(pair->first, pair->second));
  }
  return std::nullopt;
}

}  // namespace director::creatures
