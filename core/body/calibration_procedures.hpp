// SPDX-License-Identifier: MIT
/// @file
/// @brief The three calibration procedures of thesis 3.2.2 e — gloves, body,
///        eye — as plans (timed steps with the posture each asks for) and
///        calibrators (timestamped samples in, a calibration out).
///
/// A plan is shared by the one who performs it and the one who measures
/// it: an application prompts the user with each step's instruction at its
/// start instant, and the emulated subject performs the step's posture
/// (core/motion builds its motion script from the same plan). A calibrator
/// is told when the procedure started and keeps the samples that fall in
/// each step's hold window (after its settle time); it never reads a clock.
///
/// - Gloves (C.1): ten poses per glove; each sensor's raw values over the
///   poses are fitted against the angles the poses ask for (least squares),
///   which gives Equation C1's gain and offset; for two poses at a sensor's
///   extremes this is exactly the thesis's range construction.
/// - Body: standing upright facing away from the transmitter, shoulders
///   parallel to its y axis, arms relaxed, head level: the trunk and head
///   birds' rotations are aligned with the torso's and head's frames. Then a
///   T-pose (arms straight out, palms down): each cuff bird's rotation is
///   aligned with its forearm's, and the distance between the wrists is the
///   arm span, scaled by the average proportions (dimensions.hpp) to every
///   segment length.
/// - Eye (C.4): the subject fixates nine targets; the median pupil-minus-CR
///   offset of each fixation fills the table, which must tile (eye.hpp).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/body/calibration.hpp"
#include "core/body/filters.hpp"
#include "core/body/rig.hpp"

namespace director::body {

struct CalibrationStep {
  std::string name;         ///< "flat", "t-pose", "point 4"
  std::string instruction;  ///< what the subject is asked to do
  Duration settle{};        ///< from the step's start: the subject gets there; samples ignored
  Duration hold{};          ///< then: samples used
  /// The posture asked for: left-side DOFs (both sides) or other DOFs with
  /// their angle; every DOF not listed is at 0 (the relaxed standing pose).
  std::vector<std::pair<Dof, double>> pose;
};

struct CalibrationPlan {
  std::string name;  ///< "body", "gloves", "eye"
  std::vector<CalibrationStep> steps;

  [[nodiscard]] Duration stepStart(std::size_t i) const;
  [[nodiscard]] Duration total() const;
  /// The step whose hold window contains `sinceStart`.
  [[nodiscard]] std::optional<std::size_t> holdingAt(Duration sinceStart) const;
  /// The whole posture of step i (both sides), torso upright at the origin.
  [[nodiscard]] std::array<double, kDofCount> stepAngles(std::size_t i) const;
};

[[nodiscard]] CalibrationPlan bodyCalibrationPlan();
/// Ten hand poses; both gloves calibrate at once.
[[nodiscard]] CalibrationPlan gloveCalibrationPlan();
/// Nine fixations in index order 0..8 (row 0 at the top).
[[nodiscard]] CalibrationPlan eyeCalibrationPlan(
    const std::array<Vec2, 9>& targetsDeg = EyeCalibration::grid(kDefaultEyeGridAzimuthDeg,
                                                                 kDefaultEyeGridElevationDeg));

/// Glove calibration (C.1).
class GloveCalibrator {
 public:
  /// A sensor must move at least this much over the poses (as ASR's
  /// calibration demands: cyberglove spec §7).
  static constexpr double kMinRawSpan = 10.0;
  /// A sensor whose fit leaves more than this residual does not follow the poses.
  static constexpr double kMaxResidualDeg = 12.0;

  GloveCalibrator(Side side, int sensors, Instant start,
                  CalibrationPlan plan = gloveCalibrationPlan());
  void add(const GloveSample& sample);
  [[nodiscard]] std::size_t samplesIn(std::size_t step) const { return accumulated_[step].count; }
  /// The calibration, or why it failed. Unmodelled sensors (thumb rotation)
  /// keep `base`'s values for their gain and get the mean raw as offset.
  [[nodiscard]] Status finish(const GloveCalibration& base, GloveCalibration* out) const;
  /// After finish: the r.m.s. fit residual per sensor, degrees.
  [[nodiscard]] const std::array<double, kMaxGloveSensors>& residualDeg() const {
    return residual_;
  }

 private:
  struct Accumulated {
    std::array<double, kMaxGloveSensors> sum{};
    std::size_t count = 0;
  };
  Side side_;
  int sensors_;
  Instant start_;
  CalibrationPlan plan_;
  std::vector<Accumulated> accumulated_;
  std::uint64_t mismatched_ = 0;
  mutable std::array<double, kMaxGloveSensors> residual_{};
};

/// Body calibration: dimensions from the arm span, bird alignment.
class BodyCalibrator {
 public:
  /// Plausible statures; a span outside these means the T-pose was not held.
  static constexpr double kMinStatureCm = 100.0;
  static constexpr double kMaxStatureCm = 230.0;

  BodyCalibrator(Rig rig, Instant start, CalibrationPlan plan = bodyCalibrationPlan());
  void addBird(int unit, const BirdSample& sample);
  /// Writes `base` with the new dimensions and the birds' mount rotations
  /// (offsets keep base's values). Fails, naming the step and bird, if a
  /// bird gave no samples in a step or the T-pose looks wrong.
  [[nodiscard]] Status finish(const SubjectCalibration& base, SubjectCalibration* out) const;
  /// After finish: the wrist-to-wrist distance measured in the T-pose.
  [[nodiscard]] double measuredSpanCm() const { return span_; }

 private:
  Rig rig_;
  Instant start_;
  CalibrationPlan plan_;
  // [step][site]
  std::vector<std::array<BirdFilter, kSiteCount>> filters_;
  mutable double span_ = 0.0;
};

/// Eye calibration (C.4).
class EyeCalibrator {
 public:
  static constexpr std::size_t kMinSamples = 10;
  /// The largest median absolute deviation of a fixation, pixels.
  static constexpr double kMaxSpreadPx = 1.5;

  EyeCalibrator(Instant start, CalibrationPlan plan = eyeCalibrationPlan(),
                std::array<Vec2, 9> targetsDeg = EyeCalibration::grid(kDefaultEyeGridAzimuthDeg,
                                                                      kDefaultEyeGridElevationDeg));
  void add(const EyeSample& sample);
  [[nodiscard]] Status finish(EyeCalibration* out) const;

 private:
  Instant start_;
  CalibrationPlan plan_;
  std::array<Vec2, 9> targets_;
  std::vector<std::vector<Vec2>> samples_;  // per step, valid P−CR offsets
};

}  // namespace director::body
