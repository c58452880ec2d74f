// SPDX-License-Identifier: MIT
/// @file
/// @brief The body model as a figure to draw: every segment's two ends in
///        the world frame, from one BodyFrame alone, with each finger's
///        joints and the eye's line of sight.
///
/// The viewer draws the subject from what the body model reports, not from
/// a figure of its own proportions: shoulders, elbows, wrists, palms, crown,
/// eye and torso centre are the frame's points (Appendix B), so the drawing
/// is the measurement. What the frame has no points for is built from its
/// axes and angles:
/// - the base of the neck is the shoulders' midpoint (the model puts it at
///   shoulder height on the spine, docs/body-model.md § The tree);
/// - the hand's length is |palm − wrist| / kPalmCentreOfHand, and the
///   fingers hang off the palm frame (N the back of the hand, A toward the
///   fingers) with drawing proportions of that length (kFingerLengths),
///   bent by their MCP and PIP angles (the DIP follows at 2/3 of the PIP,
///   as the glove model assumes) and spread by the four abductions;
/// - the line of sight is the head frame times gazeDirection(azimuth,
///   elevation) (C.4), from the eye centre.
/// The palm arch is not drawn. A segment whose inputs are not finite (a
/// part a recording does not carry) is marked invalid; one whose part is
/// stale is marked stale and still drawn where it was measured.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/body/geometry.hpp"
#include "core/body/inputs.hpp"
#include "core/body/skeleton.hpp"

namespace director::body {

/// The joint whose motion a segment shows (the segmenter's joint pairs:
/// DataView colours a segment by the energy of the joint that moves it).
enum class FigureJoint : std::uint8_t { None, Shoulder, Elbow, Wrist, Finger };

/// Segments in drawing order: spine, shoulder girdle, head, then per side
/// (left first) upper arm, forearm, palm, thumb 1–3, fore 1–3, middle 1–3,
/// ring 1–3, pinkie 1–3 (1 = proximal).
inline constexpr std::size_t kFigureTrunkSegments = 3;
inline constexpr std::size_t kFigureSideSegments = 18;
inline constexpr std::size_t kFigureSegmentCount = kFigureTrunkSegments + 2 * kFigureSideSegments;

struct FigureSegment {
  Vec3 fromCm = Vec3::Zero();  ///< proximal end, world frame
  Vec3 toCm = Vec3::Zero();    ///< distal end
  double radiusCm = 1.0;       ///< drawing thickness
  bool valid = false;          ///< every input finite
  bool stale = false;          ///< a part it depends on is stale in the frame
};

struct Figure {
  std::array<FigureSegment, kFigureSegmentCount> segments{};
  /// The line of sight: from the eye centre along the gaze (unit vector).
  Vec3 gazeFromCm = Vec3::Zero();
  Vec3 gazeDirection = Vec3::UnitX();
  bool gazeValid = false;
  /// The head frame's N (the face) and A (up), for drawing the head.
  Vec3 headNormal = Vec3::UnitX();
  Vec3 headApproach = Vec3::UnitZ();
};

/// "spine", "shoulders", "head", "left.upperarm", "left.forearm",
/// "left.palm", "left.thumb.1" ... "right.pinkie.3".
[[nodiscard]] std::string_view figureSegmentName(std::size_t segment);
/// The index of a named segment, or kFigureSegmentCount.
[[nodiscard]] std::size_t figureSegmentIndex(std::string_view name);
/// The joint that moves a segment (None for spine, shoulders, head), and
/// its side (Left for the trunk segments).
[[nodiscard]] FigureJoint figureSegmentJoint(std::size_t segment);
[[nodiscard]] Side figureSegmentSide(std::size_t segment);

/// Finger lengths as fractions of the hand length (proximal, middle,
/// distal phalanx), thumb first (metacarpal, proximal, distal): drawing
/// proportions of an average adult hand, not measurements.
inline constexpr std::array<std::array<double, 3>, 5> kFingerLengths{{
    {0.25, 0.18, 0.14},  // thumb
    {0.22, 0.13, 0.10},  // fore
    {0.24, 0.15, 0.10},  // middle
    {0.22, 0.14, 0.10},  // ring
    {0.17, 0.10, 0.09},  // pinkie
}};

/// The figure of one body-model frame.
[[nodiscard]] Figure figureOf(const BodyFrame& frame);

}  // namespace director::body
