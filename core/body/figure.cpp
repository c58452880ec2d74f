// SPDX-License-Identifier: MIT
/// @file
/// @brief Segment ends in the world frame from one BodyFrame: the kinematic chains walked from the
///        trunk out, each finger's joints, the eye's line of sight (figure.hpp).
#include "core/body/figure.hpp"

#include <cmath>
#include <span>

#include "core/body/dimensions.hpp"
#include "core/body/joint_angles.hpp"
#include "core/body/sides.hpp"

namespace director::body {
// File-local helpers live in figure_detail (every body source is one unity
// translation unit, where anonymous namespaces merge).
namespace figure_detail {
namespace {

constexpr std::array<std::string_view, kFigureSegmentCount> kNames{
    "spine",          "shoulders",      "head",           "left.upperarm",  "left.forearm",
    "left.palm",      "left.thumb.1",   "left.thumb.2",   "left.thumb.3",   "left.fore.1",
    "left.fore.2",    "left.fore.3",    "left.middle.1",  "left.middle.2",  "left.middle.3",
    "left.ring.1",    "left.ring.2",    "left.ring.3",    "left.pinkie.1",  "left.pinkie.2",
    "left.pinkie.3",  "right.upperarm", "right.forearm",  "right.palm",     "right.thumb.1",
    "right.thumb.2",  "right.thumb.3",  "right.fore.1",   "right.fore.2",   "right.fore.3",
    "right.middle.1", "right.middle.2", "right.middle.3", "right.ring.1",   "right.ring.2",
    "right.ring.3",   "right.pinkie.1", "right.pinkie.2", "right.pinkie.3",
};

// Offsets within one side's block.
constexpr std::size_t kUpperArm = 0, kForearm = 1, kPalm = 2, kDigits = 3;

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Part arm(Side side) {
  return side == Side::Left ? Part::LeftArm : Part::RightArm;
}
Part hand(Side side) {
  return side == Side::Left ? Part::LeftHand : Part::RightHand;
}

bool isStale(const BodyFrame& f, Part p) {
  return (f.stale & maskOf(p)) != 0;
}

void set(FigureSegment& s, const Vec3& from, const Vec3& to, double radius, bool stale) {
  s.fromCm = from;
  s.toCm = to;
  s.radiusCm = radius;
  s.valid = finite(from) && finite(to);
  s.stale = stale;
}

/// A unit vector, or nullopt-like zero when the input is degenerate.
Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 1e-9 && std::isfinite(n) ? Vec3(v / n) : fallback;
}

/// One digit: three phalanges from `base`, starting along `direction`,
/// bending toward `palmSide` by the cumulative joint angles.
void digit(std::span<FigureSegment, 3> out, const Vec3& base, const Vec3& direction,
           const Vec3& palmSide, const std::array<double, 3>& lengthsCm,
           const std::array<double, 3>& cumulativeFlexDeg, double radius, bool stale) {
  // The bending axis is perpendicular to both, so every phalanx stays in the
  // plane of (direction, palmSide).
  const Vec3 toward = unitOr(palmSide - palmSide.dot(direction) * direction, palmSide);
  Vec3 at = base;
  for (std::size_t k = 0; k < 3; ++k) {
    const double a = degToRad(cumulativeFlexDeg[k]);
    const Vec3 d = std::cos(a) * direction + std::sin(a) * toward;
    const Vec3 next = at + lengthsCm[k] * d;
    set(out[k], at, next, radius * (1.0 - 0.12 * static_cast<double>(k)), stale);
    at = next;
  }
}

void drawHand(const BodyFrame& f, Side side, std::span<FigureSegment, kFigureSideSegments> out) {
  const Vec3& wrist = f.position(onSide(Point::LeftWrist, side));
  const Vec3& palm = f.position(onSide(Point::LeftPalm, side));
  const SegmentAxes& axes = f.axes[index(onSide(Segment::LeftPalm, side))];
  const bool stale = isStale(f, arm(side)) || isStale(f, hand(side));
  const double handCm = (palm - wrist).norm() / proportions::kPalmCentreOfHand;
  const Vec3 A = unitOr(axes.approach, -Vec3::UnitZ());
  const Vec3 N = unitOr(axes.normal - axes.normal.dot(A) * A, Vec3::UnitX());
  const Vec3 O = A.cross(N);
  // With N the back of the hand and A toward the fingers, O = A × N points
  // to the thumb for a left hand and away from it for a right hand (a hand
  // hanging at the side, back outward: the thumb is forward).
  const Vec3 thumbward = side == Side::Left ? O : Vec3(-O);
  const Vec3 palmSide = -N;
  const Vec3 knuckles = wrist + 2.0 * proportions::kPalmCentreOfHand * handCm * A;
  set(out[kPalm], wrist, knuckles, 0.16 * handCm, stale);
  if (!std::isfinite(handCm) || handCm <= 0) {
    for (std::size_t k = kDigits; k < kFigureSideSegments; ++k) out[k].valid = false;
    return;
  }
  const auto angle = [&](Dof left) { return f.angle(onSide(left, side)); };
  const auto spread = [&](double deg) {
    const double a = degToRad(deg);
    return Vec3(std::cos(a) * A + std::sin(a) * thumbward);
  };
  const double radius = 0.045 * handCm;
  // Thumb: from near the wrist on the thumb side, angled out of the palm's
  // plane toward the palm by 30°, spread from the fore finger by the
  // thumb–fore abduction (35° at 0: its resting angle to the fingers).
  {
    const Vec3 base = wrist + 0.10 * handCm * A + 0.18 * handCm * thumbward;
    const double t = degToRad(30.0);
    const Vec3 dir =
        std::cos(t) * spread(35.0 + angle(Dof::LeftThumbForeAbduction)) + std::sin(t) * palmSide;
    const double mcp = angle(Dof::LeftThumbMcp);
    const double ip = angle(Dof::LeftThumbIp);
    std::array<double, 3> lengths{};
    for (std::size_t k = 0; k < 3; ++k) lengths[k] = kFingerLengths[0][k] * handCm;
    digit(out.subspan<kDigits, 3>(), base, dir, palmSide, lengths, {0.0, mcp, mcp + ip},
          radius * 1.15, stale);
  }
  // Fingers: bases along the knuckle line, 0.11 hand lengths apart; the
  // middle finger points along A, the others spread by the abductions
  // between neighbours.
  const double foreMiddle = angle(Dof::LeftForeMiddleAbduction);
  const double middleRing = angle(Dof::LeftMiddleRingAbduction);
  const double ringPinkie = angle(Dof::LeftRingPinkieAbduction);
  struct Finger {
    Dof mcp, pip;
    double offset;  ///< along thumbward, in knuckle spacings
    double spreadDeg;
  };
  const std::array<Finger, 4> fingers{{
      {Dof::LeftForeMcp, Dof::LeftForePip, 1.5, foreMiddle},
      {Dof::LeftMiddleMcp, Dof::LeftMiddlePip, 0.5, 0.0},
      {Dof::LeftRingMcp, Dof::LeftRingPip, -0.5, -middleRing},
      {Dof::LeftPinkieMcp, Dof::LeftPinkiePip, -1.5, -(middleRing + ringPinkie)},
  }};
  const double spacing = 0.11 * handCm;
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const Finger& g = fingers[i];
    const double mcp = angle(g.mcp);
    const double pip = angle(g.pip);
    std::array<double, 3> lengths{};
    for (std::size_t k = 0; k < 3; ++k) lengths[k] = kFingerLengths[i + 1][k] * handCm;
    // The DIP follows the PIP at two thirds (docs/body-model.md § Gloves).
    digit(out.subspan(kDigits + 3 * (i + 1), 3).first<3>(),
          knuckles + g.offset * spacing * thumbward, spread(g.spreadDeg), palmSide, lengths,
          {mcp, mcp + pip, mcp + pip * 5.0 / 3.0}, radius, stale);
  }
}

}  // namespace
}  // namespace figure_detail

std::string_view figureSegmentName(std::size_t segment) {
  return segment < figure_detail::kNames.size() ? figure_detail::kNames[segment]
                                                : std::string_view{};
}

std::size_t figureSegmentIndex(std::string_view name) {
  for (std::size_t i = 0; i < figure_detail::kNames.size(); ++i) {
    if (figure_detail::kNames[i] == name) return i;
  }
  return kFigureSegmentCount;
}

FigureJoint figureSegmentJoint(std::size_t segment) {
  if (segment < kFigureTrunkSegments || segment >= kFigureSegmentCount) return FigureJoint::None;
  const std::size_t k = (segment - kFigureTrunkSegments) % kFigureSideSegments;
  switch (k) {
    case figure_detail::kUpperArm:
      return FigureJoint::Shoulder;
    case figure_detail::kForearm:
      return FigureJoint::Elbow;
    case figure_detail::kPalm:
      return FigureJoint::Wrist;
    default:
      return FigureJoint::Finger;
  }
}

Side figureSegmentSide(std::size_t segment) {
  if (segment < kFigureTrunkSegments) return Side::Left;
  return (segment - kFigureTrunkSegments) / kFigureSideSegments == 0 ? Side::Left : Side::Right;
}

Figure figureOf(const BodyFrame& f) {
  Figure fig;
  const Vec3& ls = f.position(Point::LeftShoulder);
  const Vec3& rs = f.position(Point::RightShoulder);
  const Vec3 neckBase = 0.5 * (ls + rs);
  const bool trunkStale = figure_detail::isStale(f, Part::Torso) ||
                          figure_detail::isStale(f, Part::LeftArm) ||
                          figure_detail::isStale(f, Part::RightArm);
  figure_detail::set(fig.segments[0], f.position(Point::TorsoCenter), neckBase, 9.0, trunkStale);
  figure_detail::set(fig.segments[1], ls, rs, 4.0, trunkStale);
  const SegmentAxes& head = f.axes[index(Segment::Head)];
  fig.headNormal = figure_detail::unitOr(head.normal, Vec3::UnitX());
  fig.headApproach = figure_detail::unitOr(head.approach, Vec3::UnitZ());
  const Vec3& crown = f.position(Point::HeadCrown);
  // The head from the base of the neck to the crown; where the shoulders
  // are missing, an average head's length (175 cm stature) below the crown.
  const Vec3 headBase =
      figure_detail::finite(neckBase)
          ? neckBase
          : Vec3(crown - BodyDimensions::fromStature(175.0).headCm * fig.headApproach);
  figure_detail::set(fig.segments[2], headBase, crown, 8.5, figure_detail::isStale(f, Part::Head));
  for (Side side : {Side::Left, Side::Right}) {
    const std::size_t base = kFigureTrunkSegments + (side == Side::Left ? 0 : kFigureSideSegments);
    std::span<FigureSegment, kFigureSideSegments> out(fig.segments.data() + base,
                                                      kFigureSideSegments);
    const bool stale = figure_detail::isStale(f, figure_detail::arm(side));
    const bool left = side == Side::Left;
    figure_detail::set(out[figure_detail::kUpperArm], left ? ls : rs,
                       f.position(left ? Point::LeftElbow : Point::RightElbow), 4.5, stale);
    figure_detail::set(out[figure_detail::kForearm],
                       f.position(left ? Point::LeftElbow : Point::RightElbow),
                       f.position(left ? Point::LeftWrist : Point::RightWrist), 3.5, stale);
    figure_detail::drawHand(f, side, out);
  }
  // C.4: the line of sight in the head frame, turned into the world.
  const Vec3 N = fig.headNormal;
  const Vec3 A =
      figure_detail::unitOr(fig.headApproach - fig.headApproach.dot(N) * N, Vec3::UnitZ());
  Mat3 R_W_Head;
  R_W_Head.col(0) = N;
  R_W_Head.col(1) = A.cross(N);
  R_W_Head.col(2) = A;
  fig.gazeFromCm = f.position(Point::EyeCenter);
  fig.gazeDirection =
      R_W_Head * gazeDirection(f.angle(Dof::EyeAzimuth), f.angle(Dof::EyeElevation));
  fig.gazeValid = figure_detail::finite(fig.gazeFromCm) &&
                  figure_detail::finite(fig.gazeDirection) && figure_detail::finite(head.normal) &&
                  figure_detail::finite(head.approach);
  return fig;
}

}  // namespace director::body
