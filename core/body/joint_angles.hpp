// SPDX-License-Identifier: MIT
/// @file
/// @brief The joints of Table 3.1 in both directions: joint angles → the
///        joint's rotation T_j (what "update transforms" and the forward
///        model use), and Appendix C's closed forms that recover the angles
///        from measured vectors and frames (what "update joint angles" uses).
///
/// Every angle is in degrees with Appendix B's zero and sign; each function
/// names the equation it implements. The left side is the mirror image of
/// the right through the sagittal plane: with the side factor m = +1 for
/// the right and −1 for the left, each formula is written once.
///
/// Frames (docs/body-model.md § Frames): every segment frame has x = N (the
/// Normal of Appendix B), z = A (the Approach, along the segment, proximal
/// to distal) and y = z × x. The shoulder's fixed frame has x forward, y to
/// the subject's right and z straight down (C.3: "the z-axis of the shoulder
/// joint runs straight down in line with the torso").
#pragma once

#include <optional>

#include "core/body/geometry.hpp"
#include "core/body/sides.hpp"

namespace director::body {

/// Below this elevation the upper arm hangs (nearly) straight down and its
/// abduction is undefined (C.3); the model holds the last defined value.
inline constexpr double kAbductionUndefinedBelowDeg = 2.0;
/// Below this elbow flex the arm is (nearly) straight: the shoulder twist
/// and the elbow twist turn the forearm about the same axis and only their
/// sum is observable. The model holds the shoulder twist and gives the rest
/// to the elbow (docs/body-model.md § Singularities).
inline constexpr double kStraightElbowBelowDeg = 8.0;
/// Shoulder abduction is reported in (kAbductionLowDeg, kAbductionLowDeg + 360]:
/// the branch cut points into the chest (medial, where no upper arm can be),
/// so the whole range of motion (−45..180) is continuous.
inline constexpr double kAbductionLowDeg = -90.0;

// --- Torso -------------------------------------------------------------

/// R_W_Torso from Appendix B's "roll, pitch, yaw": Rz(yaw)·Ry(pitch)·Rx(roll).
/// Yaw + turns left, pitch + leans forward, roll + leans to the right.
[[nodiscard]] Mat3 torsoRotation(const Vec3& rollPitchYawDeg);
[[nodiscard]] Vec3 torsoEulerDeg(const Mat3& R_W_Torso);

// --- Shoulder (C.3) ----------------------------------------------------

struct ShoulderAngles {
  double elevationDeg = 0.0;  ///< 0 arm hanging, + up; unsigned angle from the shoulder's z axis
  double abductionDeg = 0.0;  ///< 0 upper arm forward, + away from the body, − across it
  double twistDeg = 0.0;  ///< 0 inside of the elbow forward at rest, + turned away from the body
};

/// R_Torso_Shoulder: the shoulder's fixed frame (x forward, y right, z down).
[[nodiscard]] Mat3 shoulderFixedFrame();
/// The upper arm's direction (shoulder → elbow) in the shoulder's fixed frame.
[[nodiscard]] Vec3 upperArmDirection(Side side, double elevationDeg, double abductionDeg);
/// R_Shoulder_UpperArm = swing(e, a) · Rz(m·twist), where swing(e, a) =
/// Rz(m·a)·Ry(e)·Rz(−m·a) is the minimal rotation from hanging to the arm's
/// direction. Twist is therefore the swing–twist decomposition's axial
/// angle: the thesis's elevation–abduction–twist "broken into its
/// constituent parts" (C.3, [46]), continuous through the hanging arm. A
/// negative elevation is accepted (the arm swung backwards: the same as
/// |e| at abduction a + 180°).
[[nodiscard]] Mat3 shoulderRotation(Side side, const ShoulderAngles& angles);

/// C.3 elevation: the unsigned angle between the upper arm `u` (shoulder
/// frame, unit) and the shoulder's z axis; [0, 180].
[[nodiscard]] double shoulderElevationDeg(const Vec3& u);
/// C.3 abduction: the signed angle of u's projection onto the shoulder's
/// x-y plane from the x axis, in (kAbductionLowDeg, kAbductionLowDeg + 360];
/// nullopt below kAbductionUndefinedBelowDeg of elevation.
[[nodiscard]] std::optional<double> shoulderAbductionDeg(Side side, const Vec3& u);
/// C.3 twist: the upper arm's frame compared with the frame reached by
/// rotating the shoulder frame by the measured elevation and abduction (the
/// minimal swing): the difference is a rotation about the upper arm's z.
[[nodiscard]] double shoulderTwistDeg(Side side, const Mat3& R_Shoulder_UpperArm);
/// All three from a rotation; abduction falls back to `heldAbductionDeg`
/// where undefined. The exact inverse of shoulderRotation for elevation in
/// [0, 180).
[[nodiscard]] ShoulderAngles shoulderAngles(Side side, const Mat3& R_Shoulder_UpperArm,
                                            double heldAbductionDeg = 0.0);

// --- Elbow (C.2) -------------------------------------------------------

/// R_UpperArm_Forearm = Ry(flex) · Rz(m·(90° + twist)): flexion about the
/// upper arm's y axis (the elbow axis), then twist about the forearm's own
/// axis (Table 3.1). At twist 0 the wrist's axis is 90° from the elbow's
/// (thumb up with the elbow bent); + turns the thumb out (supination).
[[nodiscard]] Mat3 elbowRotation(Side side, double flexDeg, double twistDeg);

/// Equation C2 with Appendix B's zero: a, b are unit vectors from the elbow
/// to the wrist and to the shoulder. The thesis writes flex = arcsin(a·b),
/// which is −90° for a straight arm; Appendix B puts the zero there, so
/// flex = 90° + arcsin(a·b) = 180° − ∠(a, b), evaluated as
/// atan2(|a × b|, −a·b) for full precision near a straight arm. [0, 180].
[[nodiscard]] double elbowFlexDeg(const Vec3& a, const Vec3& b);
/// Equation C3: the angle between the wrist normal wn (from the back-of-
/// wrist bird, pointing away from the palm) and the elbow normal
/// en = (a × b) × a, signed about the forearm a and shifted so that 0 is
/// "wrist axis 90° from elbow axis"; (−180, 180]. nullopt for a straight
/// arm (a ∥ b), where en is undefined.
[[nodiscard]] std::optional<double> elbowTwistDeg(Side side, const Vec3& a, const Vec3& b,
                                                  const Vec3& wn);
/// C3 with a given elbow normal `en` (unit, ⟂ a): the form used when the arm
/// is straight and en is taken from the upper arm's held frame.
[[nodiscard]] double elbowTwistFromNormalDeg(Side side, const Vec3& a, const Vec3& en,
                                             const Vec3& wn);

// --- Wrist (C.1 gives the angles; this is the transform) ----------------

/// R_Forearm_Palm = Ry(pitch) · Rx(−m·yaw): pitch + hand up (toward the
/// back of the hand), yaw + fingers away from the thumb (Appendix B).
[[nodiscard]] Mat3 wristRotation(Side side, double pitchDeg, double yawDeg);

// --- Neck (C.3, "a technique similar to the shoulder") ------------------

struct NeckAngles {
  double elevationDeg = 0.0;  ///< 0 spine straight, + head up/back
  double abductionDeg = 0.0;  ///< 0 head in line with the spine, + tilted right
  double twistDeg = 0.0;      ///< 0 nose in line with the bellybutton, + turned right
};

/// The head's up axis (A) in the torso frame for a tilt (elevation, abduction):
/// Rx(abduction)·Ry(−elevation)·z.
[[nodiscard]] Vec3 headUpDirection(double elevationDeg, double abductionDeg);
/// R_Torso_Head = swing(z → up) · Rz(−twist): like the shoulder, the head's
/// main axis gives two angles and the axial remainder is the twist.
[[nodiscard]] Mat3 neckRotation(const NeckAngles& angles);
/// The inverse of neckRotation (exact for |elevation|, |abduction| < 90).
[[nodiscard]] NeckAngles neckAngles(const Mat3& R_Torso_Head);

// --- Eye (C.4 gives the angles from the tiles) --------------------------

/// The line of sight in the head frame: azimuth + to the left, elevation + up.
[[nodiscard]] Vec3 gazeDirection(double azimuthDeg, double elevationDeg);

}  // namespace director::body
