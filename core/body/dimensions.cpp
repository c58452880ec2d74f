// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements dimensions.hpp: The subject's body dimensions, and the average proportions
///        that turn a measured arm span into all of them (thesis 3.2.2 e).
#include "core/body/dimensions.hpp"

#include <cmath>

namespace director::body {
namespace {

// Lengths to the nearest 10 nm: no loss that matters, and the calibration
// file shows 24.192 rather than 24.192000000000004.
double tidy(double cm) {
  return std::round(cm * 1e6) / 1e6;
}

}  // namespace

BodyDimensions BodyDimensions::fromStature(double H) {
  namespace p = proportions;
  H = tidy(H);
  BodyDimensions d;
  d.statureCm = H;
  d.shoulderHalfWidthCm = tidy(p::kShoulderWidth / 2.0 * H);
  d.shoulderHeightCm = tidy((p::kShoulderHeight - p::kTorsoCentreHeight) * H);
  d.neckBaseHeightCm = tidy((p::kShoulderHeight - p::kTorsoCentreHeight) * H);
  d.headCm = tidy((1.0 - p::kShoulderHeight) * H);
  d.upperArmCm = tidy(p::kUpperArm * H);
  d.forearmCm = tidy(p::kForearm * H);
  d.handCm = tidy(p::kHand * H);
  d.palmCentreCm = tidy(p::kPalmCentreOfHand * p::kHand * H);
  d.eyeForwardCm = tidy(p::kEyeForward * H);
  d.eyeRightCm = tidy(p::kEyeLateral * H);
  d.eyeUpCm = tidy((p::kEyeHeight - p::kShoulderHeight) * H);
  return d;
}

double BodyDimensions::wristSpanPerStature() {
  namespace p = proportions;
  return p::kShoulderWidth + 2.0 * (p::kUpperArm + p::kForearm);
}

}  // namespace director::body
