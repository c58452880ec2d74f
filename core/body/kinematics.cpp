// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements kinematics.hpp: The joint-segment tree of Figure 3.2 rooted at the torso.
#include "core/body/kinematics.hpp"

namespace director::body {

Posture canonicalPosture(const Posture& in) {
  Posture p = in;
  for (Side side : {Side::Left, Side::Right}) {
    double& e = p.angle(onSide(Dof::LeftShoulderElevation, side));
    double& a = p.angle(onSide(Dof::LeftShoulderAbduction, side));
    if (e < 0) {
      e = -e;
      a += 180.0;
    }
    a = wrapDegAbove(a, kAbductionLowDeg);
    double& t = p.angle(onSide(Dof::LeftShoulderTwist, side));
    t = wrapDeg(t);
    double& et = p.angle(onSide(Dof::LeftElbowTwist, side));
    et = wrapDeg(et);
  }
  p.angle(Dof::NeckTwist) = wrapDeg(p.angle(Dof::NeckTwist));
  return p;
}

Vec3 shoulderInTorso(Side side, const BodyDimensions& d) {
  // Footnote 6: a fixed perpendicular distance from the trunk. Torso y is
  // the subject's left.
  return {0.0, (side == Side::Left ? 1.0 : -1.0) * d.shoulderHalfWidthCm, d.shoulderHeightCm};
}

Vec3 neckBaseInTorso(const BodyDimensions& d) {
  return {0.0, 0.0, d.neckBaseHeightCm};
}

Vec3 eyeInHead(const BodyDimensions& d) {
  return {d.eyeForwardCm, -d.eyeRightCm, d.eyeUpCm};
}

BodyPose forwardKinematics(const Posture& p, const BodyDimensions& d) {
  BodyPose pose;
  const Pose3 T_W_Torso = makePose(torsoRotation(p.torsoEulerDeg), p.torsoPositionCm);
  pose.segment(Segment::Torso) = T_W_Torso;
  pose.point(Point::TorsoCenter) = p.torsoPositionCm;

  for (Side side : {Side::Left, Side::Right}) {
    auto A = [&](Dof left) { return p.angle(onSide(left, side)); };
    // Shoulder: fixed frame on the torso, then the joint's rotation.
    const Vec3 shoulder = T_W_Torso * shoulderInTorso(side, d);
    const Mat3 R_W_Sh = T_W_Torso.linear() * shoulderFixedFrame();
    const Mat3 R_W_UA =
        R_W_Sh * shoulderRotation(side, {A(Dof::LeftShoulderElevation),
                                         A(Dof::LeftShoulderAbduction), A(Dof::LeftShoulderTwist)});
    const Vec3 elbow = shoulder + d.upperArmCm * R_W_UA.col(2);
    const Mat3 R_W_FA = R_W_UA * elbowRotation(side, A(Dof::LeftElbowFlex), A(Dof::LeftElbowTwist));
    const Vec3 wrist = elbow + d.forearmCm * R_W_FA.col(2);
    const Mat3 R_W_Palm =
        R_W_FA * wristRotation(side, A(Dof::LeftWristPitch), A(Dof::LeftWristYaw));
    const Vec3 palm = wrist + d.palmCentreCm * R_W_Palm.col(2);

    pose.segment(onSide(Segment::LeftUpperArm, side)) = makePose(R_W_UA, shoulder);
    pose.segment(onSide(Segment::LeftForearm, side)) = makePose(R_W_FA, elbow);
    pose.segment(onSide(Segment::LeftPalm, side)) = makePose(R_W_Palm, wrist);
    pose.point(onSide(Point::LeftShoulder, side)) = shoulder;
    pose.point(onSide(Point::LeftElbow, side)) = elbow;
    pose.point(onSide(Point::LeftWrist, side)) = wrist;
    pose.point(onSide(Point::LeftPalm, side)) = palm;
  }

  const Vec3 neckBase = T_W_Torso * neckBaseInTorso(d);
  const Mat3 R_W_Head =
      T_W_Torso.linear() * neckRotation({p.angle(Dof::NeckElevation), p.angle(Dof::NeckAbduction),
                                         p.angle(Dof::NeckTwist)});
  const Pose3 T_W_Head = makePose(R_W_Head, neckBase);
  pose.segment(Segment::Head) = T_W_Head;
  pose.point(Point::HeadCrown) = T_W_Head * Vec3(0.0, 0.0, d.headCm);
  pose.point(Point::EyeCenter) = T_W_Head * eyeInHead(d);
  return pose;
}

void fillFrame(const Posture& canonical, const BodyPose& pose, BodyFrame& frame) {
  frame.angleDeg = canonical.angleDeg;
  frame.positionCm = pose.pointCm;
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    frame.axes[s].normal = pose.T_W_Seg[s].linear().col(0);
    frame.axes[s].approach = pose.T_W_Seg[s].linear().col(2);
  }
  frame.torsoEulerDeg = torsoEulerDeg(pose.segment(Segment::Torso).linear());
}

}  // namespace director::body
