// SPDX-License-Identifier: MIT
/// @file
/// @brief The body model: device samples in, a BodyFrame per update out
///        (thesis 3.2.2).
///
/// Samples arrive at each device's own rate through addBird / addGlove /
/// addEye and accumulate in the device layer's filters (filters.hpp). Two
/// ways to update:
///
/// - update(): the thesis's update cycle (3.2.2 f), called at a fixed
///   rate. It takes the filtered samples of every device since the previous
///   cycle, then "updates joint angles" by Appendix C's closed forms and
///   "updates transforms" (the segment frames N, O, A, P). Parts whose
///   devices gave nothing since the previous cycle are marked stale and
///   keep their last values.
/// - updateFed(): on sample. Only the sources fed since the previous update
///   take their filtered value, and only the parts that depend on them are
///   solved again (a glove's sample: that hand; the neck bird: the torso,
///   both arms and the head); the rest keep their values, which are exactly
///   what solving them again would give. Staleness is then the caller's
///   (by time, rig/device_layer.hpp): the model only marks parts whose
///   sources never delivered.
///
/// The computation per update (docs/body-model.md § The update cycle):
///  1. each bird's sensor pose in W: T_W_S = T_W_X · [R_X_S | p_X];
///     each instrumented segment: T_W_Seg = T_W_S · T_Seg_S⁻¹ (the mount);
///  2. torso from the neck-base bird: TorsoCenter, roll/pitch/yaw, N, A;
///  3. per arm (footnote 6): shoulder at its fixed place on the torso; the
///     cuff bird gives the forearm frame, hence the wrist and, one forearm
///     length back along it, the elbow; elevation, abduction, twist (C.3),
///     flex (C2) and elbow twist (C3) follow;
///  4. per hand: glove joints by C1; wrist pitch and yaw likewise; the palm
///     frame is the forearm's turned by the wrist;
///  5. neck like the shoulder, from the head bird relative to the torso;
///     crown and eye centre along the head;
///  6. eye by the nine-point tiles (C.4).
///
/// Part dependencies for staleness: LA/RA on the torso bird, that side's
/// cuff bird and glove (wrist pitch and yaw are glove sensors); LH/RH on the
/// glove and cuff bird; HED on the torso and head birds; EYE on the eye
/// tracker and both of those; TOR on the torso bird.
#pragma once

#include <array>
#include <optional>

#include "core/body/calibration.hpp"
#include "core/body/filters.hpp"
#include "core/body/kinematics.hpp"
#include "core/body/rig.hpp"
#include "core/body/skeleton.hpp"

namespace director::body {

struct BodyModelConfig {
  FilterMode birdFilter = FilterMode::Average;
  FilterMode gloveFilter = FilterMode::Average;
  FilterMode eyeFilter = FilterMode::Average;
};

struct BodyModelCounters {
  std::uint64_t updates = 0;
  std::uint64_t birdSamples = 0;
  std::uint64_t unknownBirdUnits = 0;  ///< samples from a unit the rig does not bind
  std::uint64_t gloveSamples = 0;
  std::uint64_t gloveMismatched = 0;  ///< samples whose sensor count differs from the calibration's
  std::uint64_t eyeSamples = 0;
  std::uint64_t eyeLost = 0;          ///< loss-of-track samples
  std::uint64_t eyeExtrapolated = 0;  ///< updates whose eye sample lay outside the calibrated grid
  std::uint64_t eyeOffScale = 0;      ///< updates whose eye sample lay beyond the margin (not used)
};

class BodyModel {
 public:
  BodyModel(Rig rig, SubjectCalibration calibration, BodyModelConfig config = {});

  /// Replaces the calibration (after a calibration procedure). Fails, and
  /// keeps the old one, if its eye table cannot be tiled or a glove's sensor
  /// count differs from the rig's.
  Status setCalibration(SubjectCalibration calibration);
  [[nodiscard]] const SubjectCalibration& calibration() const { return calibration_; }
  [[nodiscard]] const Rig& rig() const { return rig_; }

  /// A sample from bird `unit` (the rig binds units to sites).
  void addBird(int unit, const BirdSample& sample);
  void addGlove(Side side, const GloveSample& sample);
  void addEye(const EyeSample& sample);

  /// One update cycle at `now`; returns the new frame.
  const BodyFrame& update(Instant now);
  /// An update on sample at `now`: the sources fed since the previous
  /// update, and the parts that depend on them (nothing fed: a new frame
  /// with the same values).
  const BodyFrame& updateFed(Instant now);
  /// The sources fed since the previous update.
  [[nodiscard]] SourceMask fed() const { return fed_; }
  [[nodiscard]] const BodyFrame& frame() const { return frame_; }
  /// The transforms after the last update (T_W_Seg per segment).
  [[nodiscard]] const BodyPose& pose() const { return pose_; }
  [[nodiscard]] const BodyModelCounters& counters() const { return counters_; }
  /// Where the eye sample of the last update fell (Inside, Extrapolated, OffScale).
  [[nodiscard]] EyeRegion eyeRegion() const { return eyeRegion_; }

 private:
  // `cycle`: every source takes its filter's value and every part is
  // solved (update()); otherwise only the fed sources and their parts.
  const BodyFrame& solve(SourceMask changed, bool cycle, Instant now);
  [[nodiscard]] std::optional<Pose3> segmentFromBird(Site site) const;
  void solveArm(Side side, const Pose3& T_W_Torso, const Pose3& T_W_FA);
  void solveHand(Side side, const std::optional<Pose3>& T_W_FA);
  void solveHead(const Pose3& T_W_Torso, const Pose3& T_W_Head);
  void markParts(bool cycle);

  Rig rig_;
  SubjectCalibration calibration_;
  BodyModelConfig config_;
  EyeMap eyeMap_;
  Pose3 T_W_X_ = Pose3::Identity();

  std::array<BirdFilter, kSiteCount> birdFilters_;
  std::array<std::optional<FilteredBird>, kSiteCount> birds_{};
  std::array<GloveFilter, kSideCount> gloveFilters_;
  std::array<std::optional<FilteredGlove>, kSideCount> gloves_{};
  EyeFilter eyeFilter_;
  std::optional<EyeAngles> eye_;
  EyeRegion eyeRegion_ = EyeRegion::Inside;
  /// Which sources the rig has (a part needing an absent one is stale).
  SourceMask present_ = 0;
  SourceMask fed_ = 0;  ///< fed since the previous update

  // Per source (Source order): took a value in this update; ever took one;
  // the span of samples behind its current value.
  std::array<bool, kSourceCount> fresh_{};
  std::array<bool, kSourceCount> delivered_{};
  std::array<std::optional<SampleSpan>, kSourceCount> span_{};
  // The segments the birds give, as last solved (updateFed reuses them).
  std::optional<Pose3> torso_;
  std::array<std::optional<Pose3>, kSideCount> forearm_{};
  std::optional<Pose3> head_;

  // Values held through the singularities (joint_angles.hpp).
  std::array<double, kSideCount> heldAbduction_{};
  std::array<double, kSideCount> heldShoulderTwist_{};

  BodyFrame frame_;
  BodyPose pose_;
  BodyModelCounters counters_;
};

}  // namespace director::body
