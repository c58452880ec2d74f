// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements gbody.hpp: The graphical body (GBody) of 4.1 and the Body Control System that
///        maps body-model frames onto it.
#include "core/creatures/gbody.hpp"

#include <algorithm>

namespace director::creatures {
namespace {

using body::Dof;

Dof sided(Dof left, int side) {
  return side == 0 ? left : static_cast<Dof>(body::index(left) + body::kSideStride);
}

}  // namespace

std::string_view mapModeName(MapMode mode) {
  switch (mode) {
    case MapMode::Direct:
      return "direct";
    case MapMode::Mirror:
      return "mirror";
    case MapMode::Puppet:
      return "puppet";
  }
  return "direct";
}

GBody::GBody(std::string name) : name_(std::move(name)) {
  // Trunk: torso yaw, pitch, roll (Appendix B's euler angles, applied
  // Z-Y-X), from mid-spine up to the base of the neck.
  trunk =
      h_.attach(makeSegment("trunk", -1, {0, 0, 0}, {0, 0, 30},
                            {{"yaw", Axis::Z, 1}, {"pitch", Axis::Y, 1}, {"roll", Axis::X, 1}}));
  // Head: neck twist about the spine, then elevation (up/back +), then
  // abduction (right +) — Appendix C.3 measures the neck like the shoulder.
  head = h_.attach(
      makeSegment("head", trunk, {0, 0, 30}, {0, 0, 25},
                  {{"twist", Axis::Z, -1}, {"elevation", Axis::Y, -1}, {"abduction", Axis::X, 1}}));
  for (int s = 0; s < 2; ++s) {
    const double sgn = s == 0 ? 1.0 : -1.0;  // left: +Y is away from the body
    const std::string side = s == 0 ? "left." : "right.";
    // Shoulder (Appendix C.3): abduction is the azimuth of the arm about
    // the vertical, elevation the angle from hanging straight down, twist
    // the rotation about the upper arm's own axis — so Z, Y, then Z'.
    upperArm[s] = h_.attach(makeSegment(
        side + "upperarm", trunk, {0, 20 * sgn, 25}, {0, 0, -30},
        {{"abduction", Axis::Z, sgn}, {"elevation", Axis::Y, -1}, {"twist", Axis::Z, sgn}}));
    // Elbow (C.2): flex bends the forearm toward the shoulder, then twist
    // about the forearm.
    forearm[s] = h_.attach(makeSegment(side + "forearm", upperArm[s], {0, 0, -30}, {0, 0, -27},
                                       {{"flex", Axis::Y, -1}, {"twist", Axis::Z, sgn}}));
    // Wrist: pitch (hand up +), then yaw about the pitched hand.
    hand[s] = h_.attach(makeSegment(side + "hand", forearm[s], {0, 0, -27}, {0, 0, -18},
                                    {{"pitch", Axis::Y, -1}, {"yaw", Axis::X, sgn}}));
    thumb[s] = h_.attach(
        makeSegment(side + "thumb", hand[s], {3, 0, -3}, {0, 0, -5}, {{"mcp", Axis::Y, -1}}));
    thumbTip[s] = h_.attach(
        makeSegment(side + "thumb.tip", thumb[s], {0, 0, -5}, {0, 0, -3.5}, {{"ip", Axis::Y, -1}}));
  }
  for (int s = 0; s < 2; ++s) {
    const std::string side = s == 0 ? "left." : "right.";
    // Eyes: azimuth (left +) then elevation (up +); the gaze is the bone.
    eye[s] = h_.attach(makeSegment(side + "eye", head, {9, s == 0 ? 3.0 : -3.0, 13}, {2, 0, 0},
                                   {{"azimuth", Axis::Z, 1}, {"elevation", Axis::Y, -1}}));
  }
  colors_.assign(h_.segments().size(), 0.0);
}

void GBody::setColor(int segment, double intensity) {
  colors_[static_cast<std::size_t>(segment)] = std::clamp(intensity, 0.0, 1.0);
}

void GBody::clearColors() {
  std::fill(colors_.begin(), colors_.end(), 0.0);
}

CreatureState GBody::state() const {
  CreatureState s = describe(name_, "gbody", h_, colors_);
  s.activity = activity_;
  s.visible = visible_;
  return s;
}

void BodyControl::setMode(MapMode mode) {
  if (mode != mode_) origin_.reset();
  mode_ = mode;
}

void BodyControl::map(const body::BodyFrame& frame, GBody& body) {
  if (mode_ == MapMode::Puppet) {
    mapPuppet(frame, body);
  } else {
    mapDirect(frame, body, mode_ == MapMode::Mirror);
  }
}

void BodyControl::mapDirect(const body::BodyFrame& f, GBody& g, bool mirror) {
  Hierarchy& h = g.hierarchy();
  const double flip = mirror ? -1.0 : 1.0;
  // Mirror: the figure's left takes the user's right (left = right), and
  // every sideways angle changes sign, as in a mirror image.
  for (int s = 0; s < 2; ++s) {
    const int from = mirror ? 1 - s : s;
    h.updateJointAngles(g.upperArm[s], {f.angle(sided(Dof::LeftShoulderAbduction, from)),
                                        f.angle(sided(Dof::LeftShoulderElevation, from)),
                                        f.angle(sided(Dof::LeftShoulderTwist, from))});
    h.updateJointAngles(g.forearm[s], {f.angle(sided(Dof::LeftElbowFlex, from)),
                                       f.angle(sided(Dof::LeftElbowTwist, from))});
    h.updateJointAngles(g.hand[s], {f.angle(sided(Dof::LeftWristPitch, from)),
                                    f.angle(sided(Dof::LeftWristYaw, from))});
    h.updateJointAngles(g.thumb[s], {f.angle(sided(Dof::LeftThumbMcp, from))});
    h.updateJointAngles(g.thumbTip[s], {f.angle(sided(Dof::LeftThumbIp, from))});
    h.updateJointAngles(g.eye[s], {flip * f.angle(Dof::EyeAzimuth), f.angle(Dof::EyeElevation)});
  }
  h.updateJointAngles(g.head, {flip * f.angle(Dof::NeckTwist), f.angle(Dof::NeckElevation),
                               flip * f.angle(Dof::NeckAbduction)});
  h.updateJointAngles(
      g.trunk, {flip * f.torsoEulerDeg.z(), f.torsoEulerDeg.y(), flip * f.torsoEulerDeg.x()});
  const Eigen::Vector3d torso = f.position(body::Point::TorsoCenter);
  if (!origin_) origin_ = torso;
  Eigen::Vector3d d = torso - *origin_;
  if (mirror) d.y() = -d.y();
  h.rootPose = Eigen::Isometry3d::Identity();
  h.rootPose.translation() = config_.placementCm + d;
}

void BodyControl::mapPuppet(const body::BodyFrame& f, GBody& g) {
  // The puppet map (Table 4.1 "map left hand onto GBody"): the hand is the
  // figure. Hand travel moves the figure, the wrist tilts and turns its
  // trunk, each finger drives one limb through the normalised ranges
  // (finger 0–90 → the limb joint's full range), the thumb nods the head.
  Hierarchy& h = g.hierarchy();
  const int s = config_.puppetHand == segment::Side::Left ? 0 : 1;
  const auto fin = [&](Dof leftFinger) { return f.angle(sided(leftFinger, s)); };
  const auto drive = [&](Dof fingerLeft, Dof target) {
    const double u = config_.ranges.range(sided(fingerLeft, s)).normalise(fin(fingerLeft));
    return config_.ranges.range(target).denormalise(u);
  };
  for (int side = 0; side < 2; ++side) {
    const Dof mcp = side == 0 ? Dof::LeftForeMcp : Dof::LeftMiddleMcp;
    const Dof pip = side == 0 ? Dof::LeftForePip : Dof::LeftMiddlePip;
    const Dof spread = side == 0 ? Dof::LeftRingMcp : Dof::LeftPinkieMcp;
    h.updateJointAngles(g.upperArm[side],
                        {drive(spread, sided(Dof::LeftShoulderAbduction, side)),
                         drive(mcp, sided(Dof::LeftShoulderElevation, side)), 0.0});
    h.updateJointAngles(g.forearm[side], {drive(pip, sided(Dof::LeftElbowFlex, side)), 0.0});
    h.updateJointAngles(g.hand[side], {0.0, 0.0});
    h.updateJointAngles(g.thumb[side], {0.0});
    h.updateJointAngles(g.thumbTip[side], {0.0});
    h.updateJointAngles(g.eye[side], {0.0, 0.0});
  }
  h.updateJointAngles(g.head, {0.0, drive(Dof::LeftThumbMcp, Dof::NeckElevation),
                               drive(Dof::LeftThumbIp, Dof::NeckAbduction)});
  h.updateJointAngles(
      g.trunk, {f.angle(sided(Dof::LeftWristYaw, s)), f.angle(sided(Dof::LeftWristPitch, s)), 0.0});
  const Eigen::Vector3d palm = f.position(s == 0 ? body::Point::LeftPalm : body::Point::RightPalm);
  if (!origin_) origin_ = palm;
  h.rootPose = Eigen::Isometry3d::Identity();
  h.rootPose.translation() = config_.placementCm + config_.puppetTravel * (palm - *origin_);
}

}  // namespace director::creatures
