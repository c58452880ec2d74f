// SPDX-License-Identifier: MIT
/// @file
/// @brief The subject's body dimensions, and the average proportions that
///        turn a measured arm span into all of them (thesis 3.2.2 e).
///
/// Segment lengths as fractions of stature H are those of Drillis & Contini
/// (1966), "Body segment parameters", Report 1166-03, New York University,
/// as reproduced in D. A. Winter, *Biomechanics and Motor Control of Human
/// Movement*, 4th ed., Wiley 2009, Figure 4.1 (the thesis cites the same
/// kind of table: Diffrient, Tilley & Bardagjy, *Humanscale*, MIT Press
/// 1974, its reference [41]). Where a length the model needs is not in
/// that figure the constant says how it was derived.
#pragma once

#include "core/body/geometry.hpp"

namespace director::body {

/// Fractions of stature H (Drillis & Contini 1966, via Winter 2009 Fig. 4.1).
namespace proportions {
inline constexpr double kShoulderWidth = 0.259;   ///< between the shoulder joints
inline constexpr double kShoulderHeight = 0.818;  ///< floor to shoulder
inline constexpr double kHipHeight = 0.530;       ///< floor to hip joint (greater trochanter)
inline constexpr double kEyeHeight = 0.936;       ///< floor to eye
inline constexpr double kUpperArm = 0.186;        ///< shoulder to elbow
inline constexpr double kForearm = 0.146;         ///< elbow to wrist
inline constexpr double kHand = 0.108;            ///< wrist to fingertip
/// Mid-torso (Appendix B's "centre of spine at mid-torso") is taken half way
/// between shoulder and hip height; the base of the neck at shoulder height.
inline constexpr double kTorsoCentreHeight = (kShoulderHeight + kHipHeight) / 2.0;
/// Right eye 31.5 mm right of the midline at H = 175 cm: half the mean adult
/// interpupillary distance of 63 mm (N. A. Dodgson, "Variation and extrema
/// of human interpupillary distance", Proc. SPIE 5291, 2004).
inline constexpr double kEyeLateral = 3.15 / 175.0;
/// Eye centre 8 cm in front of the neck's axis at H = 175 cm: a model
/// estimate (about half the head's length), not from the tables.
inline constexpr double kEyeForward = 8.0 / 175.0;
/// The palm point (Appendix B "palm X, Y, Z") a quarter of the hand length
/// from the wrist, i.e. the middle of the metacarpals: a model convention.
inline constexpr double kPalmCentreOfHand = 0.25;
}  // namespace proportions

/// Every length the model uses, in centimetres. The fields are stored (and
/// written to the calibration file) individually, so a measured length can
/// replace a proportional one by hand.
struct BodyDimensions {
  double statureCm = 175.0;
  double shoulderHalfWidthCm = 0;  ///< torso midline to each shoulder joint (footnote 6)
  double shoulderHeightCm = 0;     ///< shoulder joints above the torso centre
  double neckBaseHeightCm = 0;     ///< base of the neck above the torso centre
  double headCm = 0;               ///< base of the neck to the top of the crown
  double upperArmCm = 0;
  double forearmCm = 0;
  double handCm = 0;
  double palmCentreCm = 0;  ///< wrist to the palm point along the palm
  double eyeForwardCm = 0;  ///< right eye centre from the base of the neck, head frame
  double eyeRightCm = 0;
  double eyeUpCm = 0;

  /// All lengths from stature by the proportions above.
  [[nodiscard]] static BodyDimensions fromStature(double statureCm);
  /// Wrist-to-wrist distance in a perfect T-pose: the arm span the body
  /// calibration measures between the wrist birds.
  [[nodiscard]] double wristSpanCm() const {
    return 2.0 * (shoulderHalfWidthCm + upperArmCm + forearmCm);
  }
  /// Wrist span per unit stature under the proportions: span = k · H.
  [[nodiscard]] static double wristSpanPerStature();

  friend bool operator==(const BodyDimensions&, const BodyDimensions&) = default;
};

}  // namespace director::body
