// SPDX-License-Identifier: MIT
/// @file
/// @brief Shared pieces of the motion tests: random postures within the joint ranges, subjects
///        whose mountings and sensors differ from the rig's nominal ones, error statistics, and a
///        loop that feeds a body model from the forward model through the devices' quantisation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/body/body_model.hpp"
#include "core/body/ranges.hpp"
#include "core/motion/forward_model.hpp"
#include "core/random.hpp"
#include "tests/core/motion/device_quantise.hpp"

namespace director::motion::testing {

using namespace director::body;

inline double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform01();
}
inline double uniformIn(Rng& rng, Range r) {
  return uniform(rng, r.min, r.max);
}

/// A posture anywhere in the joint ranges, away from the documented
/// singularities (docs/body-model.md § Singularities): shoulder elevation
/// 10..160° (abduction is undefined with the arm hanging, the swing–twist
/// split with the arm straight up), elbow flex ≥ 15° (the twists' split is
/// unobservable with the arm straight), eye within the calibrated grid or
/// just outside it.
inline Posture randomPosture(Rng& rng, const Vec3& standingCm) {
  Posture p;
  for (std::size_t i = 0; i < kDofCount; ++i)
    p.angleDeg[i] = uniformIn(rng, dofRange(static_cast<Dof>(i)));
  for (Side side : {Side::Left, Side::Right}) {
    p.angle(onSide(Dof::LeftShoulderElevation, side)) = uniform(rng, 10, 160);
    p.angle(onSide(Dof::LeftElbowFlex, side)) = uniform(rng, 15, 138);
  }
  p.angle(Dof::EyeAzimuth) = uniform(rng, -24, 24);
  p.angle(Dof::EyeElevation) = uniform(rng, -18, 18);
  p.torsoPositionCm =
      standingCm + Vec3(uniform(rng, -15, 15), uniform(rng, -15, 15), uniform(rng, -10, 5));
  p.torsoEulerDeg = Vec3(uniform(rng, -15, 15), uniform(rng, -10, 30), uniform(rng, -60, 60));
  return p;
}

/// A subject unlike the rig's nominal one: another stature, every bird
/// mounted at a different angle and offset, every glove sensor with its own
/// offset and gain, a perturbed eye table.
inline SubjectCalibration unusualSubject(const Rig& rig, double statureCm, std::uint64_t seed) {
  Rng rng(seed);
  SubjectCalibration s = SubjectCalibration::nominal(rig, statureCm);
  s.subject = "unusual";
  for (Mount& m : s.mounts) {
    m.R_Seg_S =
        fromZyxDeg(uniform(rng, -40, 40), uniform(rng, -30, 30), uniform(rng, -40, 40)) * m.R_Seg_S;
    m.offsetCm += Vec3(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
  }
  for (GloveCalibration& g : s.gloves) {
    for (SensorCalibration& c : g.sensor) {
      c.offset += uniform(rng, -8, 8);
      c.gainDegPerCount *= uniform(rng, 0.85, 1.15);
    }
  }
  for (Vec2& r : s.eye.rawPx) r += Vec2(uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5));
  return s;
}

/// Distribution of absolute errors.
struct Errors {
  std::string what;
  std::vector<double> values;
  void add(double e) { values.push_back(std::abs(e)); }
  [[nodiscard]] double quantile(double q) const {
    if (values.empty()) return 0.0;
    std::vector<double> v = values;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  [[nodiscard]] double max() const {
    return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  }
  void print(const char* unit) const {
    std::printf("  %-28s n=%-6zu median %.4f  p95 %.4f  p99 %.4f  max %.4f %s\n", what.c_str(),
                values.size(), quantile(0.5), quantile(0.95), quantile(0.99), max(), unit);
  }
};

/// The devices' readings of `p` pushed through their wire formats into `model`.
inline void feed(BodyModel& model, const ForwardModel& fm, const Posture& p, Instant t,
                 FlockFormat format) {
  const DeviceReadings r = fm.evaluate(p, t);
  for (const auto& [unit, bird] : r.birds) {
    model.addBird(unit, throughFlock(bird, format, fm.rig().transmitter.fullScaleInch));
  }
  for (Side side : {Side::Left, Side::Right}) {
    if (const auto& g = r.gloves[static_cast<std::size_t>(side)]) model.addGlove(side, *g);
  }
  if (r.eye) model.addEye(throughIscan(*r.eye));
}

/// The frame a perfect body model reports for `p`.
inline BodyFrame expectedFrame(const ForwardModel& fm, const Posture& p) {
  BodyFrame f;
  fillFrame(canonicalPosture(p), fm.pose(p), f);
  return f;
}

}  // namespace director::motion::testing
