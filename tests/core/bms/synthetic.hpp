// SPDX-License-Identifier: MIT
/// @file
/// @brief Synthetic body frames and source facts for BMS tests: every value
///        a known function of the update count, so a test can recompute what
///        any record must hold.
#pragma once

#include <cmath>

#include "core/bms/frame_source.hpp"
#include "core/bms/values.hpp"

namespace director::bms::testing {

inline constexpr Instant kMidnight{Duration{-36'000'000'000'000}};  // steady zero was 10:00:00

inline SourceInfo testInfo() {
  SourceInfo info;
  info.ranges.setAllPositions({-91.44, 91.44});
  for (auto& r : info.ranges.angleDeg) r = {-90, 90};
  info.ranges.angleDeg[body::index(body::Dof::LeftElbowFlex)] = {0, 138};
  info.ranges.torsoEulerDeg.fill({-180, 180});
  info.nominalRateHz = 100;
  info.midnightAt = kMidnight;
  info.rig = "test-rig";
  info.subject = "subject-1";
  return info;
}

inline body::BodyFrame syntheticFrame(std::uint64_t sequence, Instant at) {
  body::BodyFrame f;
  f.sequence = sequence;
  f.updatedAt = at;
  const double s = static_cast<double>(sequence);
  forEachField(body::kMaskAll, [&](body::Part, const body::Field& field) {
    const double base = field.item * 3.0 + field.axis;
    body::setFieldValue(f, field,
                        body::fieldBias(field) > 10 ? std::sin(s * 0.01 + base) : base + s * 0.1);
  });
  return f;
}

/// The values a record of update `sequence` must carry for `mask`.
inline std::vector<std::int16_t> expectedValues(std::uint64_t sequence, body::PartMask mask) {
  std::vector<std::int16_t> q;
  quantizeFrame(syntheticFrame(sequence, Instant{}), mask, q);
  return q;
}

}  // namespace director::bms::testing
