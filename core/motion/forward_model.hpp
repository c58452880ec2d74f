// SPDX-License-Identifier: MIT
/// @file
/// @brief The forward model: a posture → what each device reports, the
///        exact inverse of the body model's path (docs/body-model.md §
///        Forward model).
///
/// - birds: the posture's segment frames (kinematics.hpp) carry each bird
///   on its mount (T_W_S = T_W_Seg · T_Seg_S), expressed in the transmitter
///   frame (T_X_S = T_W_X⁻¹ · T_W_S): position in inches, rotation R_X_S.
///   Unquantised; the Flock emulator encodes them in whatever output format
///   the host selected (flock spec §4, §5).
/// - gloves: every sensor's angle (glove.hpp's table) through the inverse of
///   its C1 calibration, rounded to a byte and clamped to 1..254.
/// - eye: the eye angles through the inverse tiles of the subject's
///   nine-point table give the pupil-minus-CR offset; the corneal
///   reflection sits at a fixed spot of the eye image and the pupil is
///   offset from it. Unquantised (the eye-tracker codec rounds to 0.1 px).
///
/// The subject is a SubjectCalibration: the true dimensions, mountings and
/// sensor responses of the emulated person.
#pragma once

#include <optional>
#include <vector>

#include "core/body/calibration.hpp"
#include "core/body/inputs.hpp"
#include "core/body/kinematics.hpp"
#include "core/body/rig.hpp"

namespace director::motion {

using body::BirdSample;
using body::EyeSample;
using body::GloveSample;
using body::Posture;
using body::Side;

/// Where the corneal reflection sits in the eye camera's image, pixels
/// (the eyetracker spec's worked example, §2.8).
inline const body::Vec2 kCornealReflectionPx{250.0, 118.0};

struct DeviceReadings {
  std::vector<std::pair<int, BirdSample>> birds;  ///< (unit, sample) in the rig's order
  std::array<std::optional<GloveSample>, body::kSideCount> gloves{};
  std::optional<EyeSample> eye;
};

class ForwardModel {
 public:
  /// Fails (valid() false) only if the subject's eye table cannot be tiled.
  ForwardModel(body::Rig rig, body::SubjectCalibration subject);
  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] bool valid() const { return status_.isOk(); }
  [[nodiscard]] const body::Rig& rig() const { return rig_; }
  [[nodiscard]] const body::SubjectCalibration& subject() const { return subject_; }

  [[nodiscard]] body::BodyPose pose(const Posture& posture) const;

  /// The bird on `binding` for a pose, measured at `t`.
  [[nodiscard]] BirdSample bird(const body::BirdBinding& binding, const body::BodyPose& pose,
                                Instant t) const;
  /// Bird `unit`; nullopt if the rig has no such bird.
  [[nodiscard]] std::optional<BirdSample> bird(int unit, const Posture& posture, Instant t) const;

  /// Every sensor's raw value before rounding (record order).
  [[nodiscard]] std::array<double, body::kMaxGloveSensors> gloveExact(Side side,
                                                                      const Posture& posture) const;
  /// The glove record: raw bytes; nullopt if the rig has no such glove.
  [[nodiscard]] std::optional<GloveSample> glove(Side side, const Posture& posture,
                                                 Instant t) const;

  /// The pupil-minus-CR offset for the posture's eye angles.
  [[nodiscard]] body::Vec2 eyeOffset(const Posture& posture) const;
  /// The tracker's sample; with `open` false a loss-of-track sample (all
  /// zero, tracking false: eyetracker spec §2.6). nullopt without a tracker.
  [[nodiscard]] std::optional<EyeSample> eye(const Posture& posture, Instant t,
                                             bool open = true) const;

  /// Everything at once (shares the kinematics between the birds).
  [[nodiscard]] DeviceReadings evaluate(const Posture& posture, Instant t) const;

 private:
  body::Rig rig_;
  body::SubjectCalibration subject_;
  body::EyeMap eyeMap_;
  body::Pose3 T_X_W_ = body::Pose3::Identity();
  Status status_;
};

}  // namespace director::motion
