// SPDX-License-Identifier: MIT
/// @file
/// @brief The rig as data: where the transmitter stands in the thesis's
///        world frame, which bird sits on which body site with what nominal
///        mounting, which gloves and whether an eye tracker is worn
///        (thesis Figure 3.3). Parsed from and written to YAML text.
///
/// World frame W (the thesis's, Appendix B): X toward the screen, Y to the
/// user's left, Z up, centimetres. Transmitter frame X (the Flock's, flock
/// spec §5.5): +X out of the screen toward the user, +Y to the user's left,
/// +Z down. With the transmitter mounted as the manual describes, the two
/// differ by a half turn about Y: R_W_X = diag(−1, 1, −1). The rig adds the
/// cube's position in W and any further rotation of its mounting:
///
///   T_W_X = [ Rz(rz)·Ry(ry)·Rx(rx) · diag(−1, 1, −1) | position ]
///
/// A bird's site is a point on a segment (its anchor: the wrist on the
/// forearm for a glove cuff, the base of the neck on the torso, the crown on
/// the head) and its mounting is the sensor's offset from that anchor and
/// the rotation of its axes, both in the segment's frame:
///
///   T_Seg_S = [ R_Seg_S | anchor + offset ].
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/body/dimensions.hpp"
#include "core/body/inputs.hpp"
#include "core/body/skeleton.hpp"
#include "core/status.hpp"

namespace YAML {
class Node;
}

namespace director::body {

enum class Site : std::uint8_t {
  LeftCuff,   ///< back of the left glove's cuff, above the wrist (Figure 3.3 a)
  RightCuff,  ///< (b)
  NeckBase,   ///< jacket liner at the base of the neck (c)
  HeadBand,   ///< the eye tracker's headband (d)
};
inline constexpr std::size_t kSiteCount = 4;

[[nodiscard]] std::string_view siteName(
    Site site);  ///< "left.cuff", "right.cuff", "neck.base", "head.band"
[[nodiscard]] std::optional<Site> parseSite(std::string_view name);
/// The segment a site is on, and its anchor in that segment's frame.
[[nodiscard]] Segment siteSegment(Site site);
[[nodiscard]] Vec3 siteAnchor(Site site, const BodyDimensions& dims);
[[nodiscard]] constexpr Site cuffOf(Side side) {
  return side == Side::Left ? Site::LeftCuff : Site::RightCuff;
}

struct Mount {
  Vec3 offsetCm = Vec3::Zero();     ///< from the site's anchor, segment frame
  Mat3 R_Seg_S = Mat3::Identity();  ///< sensor axes in the segment frame
};
/// T_Seg_S for a mount at a site on a body of the given dimensions.
[[nodiscard]] Pose3 mountPose(Site site, const Mount& mount, const BodyDimensions& dims);

struct BirdBinding {
  int unit = 1;  ///< the bird's number as the driver reports it (FBB address or sensor index)
  Site site = Site::NeckBase;
  Mount mount;  ///< nominal; a subject's calibration refines the rotation
};

/// HEMISPHERE settings of the Flock (flock spec §5.5).
enum class Hemisphere : std::uint8_t { Forward, Aft, Upper, Lower, Left, Right };
[[nodiscard]] std::string_view hemisphereName(Hemisphere h);
[[nodiscard]] std::optional<Hemisphere> parseHemisphere(std::string_view name);

struct Transmitter {
  Vec3 positionCm = Vec3::Zero();   ///< the cube in W
  Vec3 rotationDeg = Vec3::Zero();  ///< extra (rz, ry, rx) beyond the standard mounting
  double fullScaleInch = 72.0;      ///< position scaling to configure (36, 72 or 144; §5.1)
  /// The hemisphere the body occupies, for the driver to select: with the
  /// default placement the subject stands at −X of the transmitter (AFT).
  Hemisphere hemisphere = Hemisphere::Aft;

  /// The standard mounting's axis change, diag(−1, 1, −1).
  [[nodiscard]] static Mat3 standardAxes();
  [[nodiscard]] Pose3 T_W_X() const;
};

struct GloveBinding {
  Side side = Side::Left;
  int sensors = 18;  ///< 18 or 22
};

struct Rig {
  std::string name = "default";
  Transmitter transmitter;
  /// Where the torso centre is when the subject stands in the calibration
  /// pose (W); motion scripts move the torso relative to it.
  Vec3 standingCm = Vec3(60.0, 0.0, 0.0);
  std::vector<BirdBinding> birds;
  std::vector<GloveBinding> gloves;
  bool eyeTracker = true;

  [[nodiscard]] const BirdBinding* birdAt(Site site) const;
  [[nodiscard]] const BirdBinding* birdUnit(int unit) const;
  [[nodiscard]] const GloveBinding* glove(Side side) const;
};

/// The thesis's rig: birds 1..4 on the neck base, left cuff, right cuff and
/// headband; two 18-sensor gloves; the eye tracker; the transmitter 60 cm
/// behind the subject's mid-torso (who faces away from it, toward the
/// screen), at 72" full scale in the aft hemisphere.
[[nodiscard]] Rig defaultRig();

/// Parses rig YAML (docs/body-model.md § Rig files). Errors name the line
/// and field. Missing sections keep the default rig's values.
[[nodiscard]] Status parseRig(std::string_view text, Rig* out);
/// The same from an already loaded YAML map (a section of a larger file,
/// e.g. a device rig file's `body:`); errors keep that file's line numbers.
[[nodiscard]] Status parseRig(const YAML::Node& root, Rig* out);
/// Writes rig YAML that parseRig reads back to the same rig.
[[nodiscard]] std::string formatRig(const Rig& rig);

}  // namespace director::body
