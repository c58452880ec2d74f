// SPDX-License-Identifier: MIT
/// @file
/// @brief The vocabulary of the 49-DOF upper-body model: degrees of freedom,
///        points, segments, body parts and the body frame every stage
///        passes along (body model → server → clients → segmenter →
///        creatures).
///
/// Source: thesis 3.2.2 (Table 3.1, 49 DOF) and Appendix B (names, signs,
/// part masks, data order). Coordinates are the thesis's: origin at the
/// transmitter cube, X toward the screen, Y to the user's left, Z up;
/// centimetres and degrees.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "core/time.hpp"

namespace director::body {

/// The 49 joint angles (Table 3.1): per side shoulder 3, elbow 2, wrist 2,
/// hand 15 (palm arch, thumb mcp/ip, four fingers mcp/pip, four
/// abductions); neck 3; eye 2. Angle meanings and signs: Appendix B.
enum class Dof : std::uint8_t {
  LeftShoulderElevation, LeftShoulderAbduction, LeftShoulderTwist,
  LeftElbowFlex, LeftElbowTwist,
  LeftWristPitch, LeftWristYaw,
  LeftPalmArch,
  LeftThumbMcp, LeftThumbIp,
  LeftForeMcp, LeftForePip,
  LeftMiddleMcp, LeftMiddlePip,
  LeftRingMcp, LeftRingPip,
  LeftPinkieMcp, LeftPinkiePip,
  LeftThumbForeAbduction, LeftForeMiddleAbduction, LeftMiddleRingAbduction, LeftRingPinkieAbduction,
  RightShoulderElevation, RightShoulderAbduction, RightShoulderTwist,
  RightElbowFlex, RightElbowTwist,
  RightWristPitch, RightWristYaw,
  RightPalmArch,
  RightThumbMcp, RightThumbIp,
  RightForeMcp, RightForePip,
  RightMiddleMcp, RightMiddlePip,
  RightRingMcp, RightRingPip,
  RightPinkieMcp, RightPinkiePip,
  RightThumbForeAbduction, RightForeMiddleAbduction, RightMiddleRingAbduction, RightRingPinkieAbduction,
  NeckElevation, NeckAbduction, NeckTwist,
  EyeElevation, EyeAzimuth,
};
inline constexpr std::size_t kDofCount = 49;
/// Per side, the hand and arm DOFs are laid out identically; the right
/// side's DOF is the left side's + kSideStride.
inline constexpr std::size_t kSideStride = 22;

/// Points whose positions the model reports (Appendix B).
enum class Point : std::uint8_t {
  LeftShoulder, LeftElbow, LeftWrist, LeftPalm,
  RightShoulder, RightElbow, RightWrist, RightPalm,
  HeadCrown,   ///< top of the crown
  EyeCenter,   ///< centre of the (right) eye
  TorsoCenter, ///< centre of the spine at mid-torso
};
inline constexpr std::size_t kPointCount = 11;

/// Segments whose Normal and Approach unit vectors the model reports.
enum class Segment : std::uint8_t {
  LeftUpperArm, LeftForearm, LeftPalm,
  RightUpperArm, RightForearm, RightPalm,
  Head, Torso,
};
inline constexpr std::size_t kSegmentCount = 8;

/// Body parts a client can ask for, with Appendix B's mask bits.
enum class Part : std::uint8_t { LeftArm, LeftHand, RightArm, RightHand, Eye, Head, Torso };
inline constexpr std::size_t kPartCount = 7;
using PartMask = std::uint32_t;
[[nodiscard]] constexpr PartMask maskOf(Part p) { return PartMask{1} << static_cast<unsigned>(p); }
inline constexpr PartMask kMaskLA = 0x01, kMaskLH = 0x02, kMaskRA = 0x04, kMaskRH = 0x08,
                          kMaskEYE = 0x10, kMaskHED = 0x20, kMaskTOR = 0x40, kMaskAll = 0x7F;

/// "left.shoulder.elevation", "right.pinkie.pip", "neck.twist", "eye.azimuth".
[[nodiscard]] std::string_view dofName(Dof dof);
[[nodiscard]] std::optional<Dof> parseDof(std::string_view name);
[[nodiscard]] std::string_view pointName(Point point);    ///< "left.wrist", "head.crown"
[[nodiscard]] std::string_view segmentName(Segment s);    ///< "left.forearm", "torso"
[[nodiscard]] std::string_view partName(Part part);       ///< Appendix B: "LA", "LH", ... "TOR"
[[nodiscard]] std::optional<Part> parsePart(std::string_view name);
/// "LA,RA,TOR" → mask; nullopt on an unknown name.
[[nodiscard]] std::optional<PartMask> parsePartList(std::string_view list);
/// The part a DOF belongs to (wrist DOFs belong to the arm, as Appendix B
/// lists wrist pitch and yaw with the arm).
[[nodiscard]] Part partOf(Dof dof);

/// What the parts take their values from (docs/body-model.md § The update
/// cycle): a bird site, a glove, the eye tracker. The birds come in
/// body::Site order (core/body/rig.hpp), so Source(site) is the site's.
enum class Source : std::uint8_t {
  LeftCuff,
  RightCuff,
  NeckBase,
  HeadBand,
  LeftGlove,
  RightGlove,
  Eye,
};
inline constexpr std::size_t kSourceCount = 7;
using SourceMask = std::uint32_t;
[[nodiscard]] constexpr SourceMask maskOf(Source s) {
  return SourceMask{1} << static_cast<unsigned>(s);
}
inline constexpr SourceMask kAllSources = (SourceMask{1} << kSourceCount) - 1;
/// The sources a part's values depend on: LA/RA on the torso bird, that
/// side's cuff bird and glove (wrist pitch and yaw are glove sensors);
/// LH/RH on the glove and cuff bird; HED on the torso and head birds; EYE
/// on the eye tracker and both of those; TOR on the torso bird.
[[nodiscard]] std::span<const Source> partSources(Part part);

template <typename E>
[[nodiscard]] constexpr std::size_t index(E e) {
  return static_cast<std::size_t>(e);
}

/// A segment's orientation as Appendix B reports it.
struct SegmentAxes {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();    ///< perpendicular to the segment
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  ///< along the segment's main axis
};

/// One update of the body model: everything a client can ask for.
struct BodyFrame {
  std::uint64_t sequence = 0;  ///< update count, from 1
  Instant updatedAt{};         ///< the update cycle that produced this frame
  std::array<double, kDofCount> angleDeg{};
  std::array<Eigen::Vector3d, kPointCount> positionCm{};
  std::array<SegmentAxes, kSegmentCount> axes{};
  /// Torso roll, pitch, yaw (Appendix B: "the euler angles"), degrees.
  Eigen::Vector3d torsoEulerDeg = Eigen::Vector3d::Zero();
  /// Parts whose source devices delivered nothing fresh for this update
  /// (a device that went silent or is being reset): clients see them stale.
  PartMask stale = 0;
  /// The oldest device sample instant that went into this frame, per part
  /// (for end-to-end latency); unset if the part had no sample.
  std::array<std::optional<Instant>, kPartCount> oldestSampleAt{};
  /// Per source, the newest sample behind its values: when it was measured
  /// (its first byte at the host where the device gives no instant), and
  /// when its last byte reached the host. Unset before its first sample.
  /// The newest sample behind a part is the newest of its sources'.
  std::array<std::optional<Instant>, kSourceCount> newestSampleAt{};
  std::array<std::optional<Instant>, kSourceCount> newestArrivedAt{};

  [[nodiscard]] double angle(Dof d) const { return angleDeg[index(d)]; }
  double& angle(Dof d) { return angleDeg[index(d)]; }
  [[nodiscard]] const Eigen::Vector3d& position(Point p) const { return positionCm[index(p)]; }
  Eigen::Vector3d& position(Point p) { return positionCm[index(p)]; }
};

}  // namespace director::body
