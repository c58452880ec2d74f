// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements attention.hpp: What the segmenter looks at.
#include "core/segment/attention.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace director::segment {
namespace {

constexpr std::array<std::string_view, kJointPairCount> kPairNames = {"shoulder", "elbow", "wrist",
                                                                      "finger"};
constexpr std::array<std::string_view, 4> kModelNames = {"kinetic-energy", "momentum", "power",
                                                         "position-kinetic-energy"};

body::Dof sided(body::Dof left, Side side) {
  return side == Side::Left ? left : static_cast<body::Dof>(body::index(left) + body::kSideStride);
}

}  // namespace

std::string_view jointPairName(JointPair pair) {
  return kPairNames[static_cast<std::size_t>(pair)];
}

std::optional<JointPair> parseJointPair(std::string_view name) {
  for (std::size_t i = 0; i < kJointPairCount; ++i) {
    if (kPairNames[i] == name) return static_cast<JointPair>(i);
  }
  // Plural and the thesis's alternatives ("fingers", "wrists", "arms").
  if (name == "shoulders" || name == "arm" || name == "arms") return JointPair::Shoulder;
  if (name == "elbows") return JointPair::Elbow;
  if (name == "wrists" || name == "hand" || name == "hands") return JointPair::Wrist;
  if (name == "fingers") return JointPair::Finger;
  return std::nullopt;
}

std::optional<body::Dof> pairDof(JointPair pair, Side side) {
  switch (pair) {
    case JointPair::Shoulder:
      return sided(body::Dof::LeftShoulderElevation, side);
    case JointPair::Elbow:
      return sided(body::Dof::LeftElbowFlex, side);
    case JointPair::Wrist:
      return sided(body::Dof::LeftWristPitch, side);
    case JointPair::Finger:
      return std::nullopt;
  }
  return std::nullopt;
}

double fingerFlexDeg(const body::BodyFrame& frame, Side side) {
  const std::size_t first = body::index(sided(body::Dof::LeftForeMcp, side));
  double sum = 0.0;
  for (std::size_t i = 0; i < 8; ++i) sum += frame.angleDeg[first + i];  // fore..pinkie mcp, pip
  return sum / 8.0;
}

double pairAngleDeg(const body::BodyFrame& frame, JointPair pair, Side side) {
  if (const auto dof = pairDof(pair, side)) return frame.angle(*dof);
  return fingerFlexDeg(frame, side);
}

body::Part pairPart(JointPair pair, Side side) {
  if (pair == JointPair::Finger)
    return side == Side::Left ? body::Part::LeftHand : body::Part::RightHand;
  return side == Side::Left ? body::Part::LeftArm : body::Part::RightArm;
}

std::string_view pairChannelName(JointPair pair, Side side) {
  if (const auto dof = pairDof(pair, side)) return body::dofName(*dof);
  return side == Side::Left ? "left.finger.flex" : "right.finger.flex";
}

std::optional<std::pair<JointPair, Side>> parsePairChannel(std::string_view name) {
  for (std::size_t p = 0; p < kJointPairCount; ++p) {
    for (const Side side : {Side::Left, Side::Right}) {
      if (pairChannelName(static_cast<JointPair>(p), side) == name) {
        return std::pair{static_cast<JointPair>(p), side};
      }
    }
  }
  return std::nullopt;
}

std::string_view attentionModelName(AttentionModel model) {
  return kModelNames[static_cast<std::size_t>(model)];
}

std::optional<AttentionModel> parseAttentionModel(std::string_view name) {
  for (std::size_t i = 0; i < kModelNames.size(); ++i) {
    if (kModelNames[i] == name) return static_cast<AttentionModel>(i);
  }
  return std::nullopt;
}

LowPass::LowPass(double cutoffHz) {
  // Cascade of two equal poles at fp: |H(fc)|² = 1/(1 + (fc/fp)²)² = 1/2
  // ⇒ fc/fp = sqrt(√2 − 1).
  const double sectionHz = cutoffHz / std::sqrt(std::numbers::sqrt2 - 1.0);
  tau_ = 1.0 / (2.0 * std::numbers::pi * sectionHz);
}

double LowPass::step(double x, Duration dt) {
  const double a = 1.0 - std::exp(-toSeconds(dt) / tau_);
  s1_ += a * (x - s1_);
  s2_ += a * (s1_ - s2_);
  return s2_;
}

double LowPass::stepResponse(double seconds) const {
  if (seconds <= 0.0) return 0.0;
  const double u = seconds / tau_;
  return 1.0 - (1.0 + u) * std::exp(-u);
}

double LowPass::crossingAfterStep(double level, double height) const {
  // Bisection on the monotonic step response.
  const double target = level / height;
  if (target <= 0.0) return 0.0;
  if (target >= 1.0) return INFINITY;
  double lo = 0.0, hi = 50.0 * tau_;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stepResponse(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace director::segment
