// SPDX-License-Identifier: MIT
/// @file
/// @brief Each Appendix C formula against cases worked by hand, and each joint's sign convention
///        against Appendix B's words.
#include <gtest/gtest.h>

#include <cmath>

#include "core/body/eye.hpp"
#include "core/body/glove.hpp"
#include "core/body/joint_angles.hpp"
#include "core/body/kinematics.hpp"

namespace director::body {
namespace {

const Vec3 kForward = Vec3::UnitX();
const Vec3 kLeft = Vec3::UnitY();
const Vec3 kUp = Vec3::UnitZ();

// --- C.1 ---------------------------------------------------------------

TEST(EquationC1, TheWorkedExampleOfTheGloveSpec) {
  // cyberglove spec §7: reads 46 flat and 164 in a 90° fist.
  const SensorCalibration c = sensorFromRange(46.0, 164.0, {0.0, 90.0});
  EXPECT_DOUBLE_EQ(c.gainDegPerCount, 90.0 / 118.0);
  EXPECT_DOUBLE_EQ(c.offset, 46.0);
  EXPECT_NEAR(angleFromRaw(100.0, c), 41.186, 1e-3);
  EXPECT_DOUBLE_EQ(rawFromAngle(angleFromRaw(100.0, c), c), 100.0);
}

TEST(EquationC1, OffsetIsMinRawMinusMinAngleOverGain) {
  // gain = (angular range)/(sensor range) = 90/180 = 0.5;
  // offset = min sensor value − min angle/gain = 40 − (−20)/0.5 = 80.
  const SensorCalibration c = sensorFromRange(40.0, 220.0, {-20.0, 70.0});
  EXPECT_DOUBLE_EQ(c.gainDegPerCount, 0.5);
  EXPECT_DOUBLE_EQ(c.offset, 80.0);
  EXPECT_DOUBLE_EQ(angleFromRaw(40.0, c), -20.0);
  EXPECT_DOUBLE_EQ(angleFromRaw(220.0, c), 70.0);
}

TEST(EquationC1, ASensorThatReadsDownwardsHasANegativeGain) {
  const SensorCalibration c = sensorFromRange(200.0, 50.0, {0.0, 30.0});
  EXPECT_DOUBLE_EQ(c.gainDegPerCount, -0.2);
  EXPECT_DOUBLE_EQ(angleFromRaw(200.0, c), 0.0);
  EXPECT_DOUBLE_EQ(angleFromRaw(125.0, c), 15.0);
}

// --- C.2 ---------------------------------------------------------------

TEST(EquationC2, FlexIsNinetyPlusArcsineOfTheDotProduct) {
  // Upper arm hanging: the shoulder is straight up from the elbow.
  const Vec3 b = kUp;
  EXPECT_NEAR(elbowFlexDeg(-kUp, b), 0.0, 1e-12);       // straight arm
  EXPECT_NEAR(elbowFlexDeg(kForward, b), 90.0, 1e-12);  // forearm forward
  const Vec3 a45 = Vec3(std::sin(degToRad(45)), 0, -std::cos(degToRad(45)));
  EXPECT_NEAR(elbowFlexDeg(a45, b), 45.0, 1e-12);
  EXPECT_NEAR(elbowFlexDeg(a45, b), 90.0 + radToDeg(std::asin(a45.dot(b))), 1e-12);
  const Vec3 a120 = Vec3(std::sin(degToRad(120)), 0, -std::cos(degToRad(120)));
  EXPECT_NEAR(elbowFlexDeg(a120, b), 120.0, 1e-12);
}

TEST(EquationC2, FullPrecisionNearAStraightArm) {
  const Vec3 b = kUp;
  const Vec3 a = Vec3(std::sin(degToRad(0.01)), 0, -std::cos(degToRad(0.01)));
  EXPECT_NEAR(elbowFlexDeg(a, b), 0.01, 1e-9);
}

// --- C.3 (elbow twist) -------------------------------------------------

TEST(EquationC3, ElbowTwistOfTheRightArm) {
  // Elbow bent 90° in front of the body: a forward, b up; en = (a×b)×a = up.
  const Vec3 a = kForward, b = kUp;
  EXPECT_NEAR(*elbowTwistDeg(Side::Right, a, b, -kLeft), 0.0,
              1e-12);                                                 // thumb up, back of wrist out
  EXPECT_NEAR(*elbowTwistDeg(Side::Right, a, b, -kUp), 90.0, 1e-12);  // palm up: thumb out, +
  EXPECT_NEAR(*elbowTwistDeg(Side::Right, a, b, kUp), -90.0, 1e-12);  // palm down: thumb in, −
  const Vec3 w30 = (-kLeft * std::cos(degToRad(30)) - kUp * std::sin(degToRad(30)));
  EXPECT_NEAR(*elbowTwistDeg(Side::Right, a, b, w30), 30.0, 1e-12);
  // Beyond 90° of supination (the thesis range reaches 107°).
  const Vec3 w107 = (-kLeft * std::cos(degToRad(107)) - kUp * std::sin(degToRad(107)));
  EXPECT_NEAR(*elbowTwistDeg(Side::Right, a, b, w107), 107.0, 1e-12);
}

TEST(EquationC3, ElbowTwistOfTheLeftArmMirrors) {
  const Vec3 a = kForward, b = kUp;
  EXPECT_NEAR(*elbowTwistDeg(Side::Left, a, b, kLeft), 0.0, 1e-12);
  EXPECT_NEAR(*elbowTwistDeg(Side::Left, a, b, -kUp), 90.0, 1e-12);
  EXPECT_NEAR(*elbowTwistDeg(Side::Left, a, b, kUp), -90.0, 1e-12);
}

TEST(EquationC3, UndefinedForAStraightArm) {
  EXPECT_FALSE(elbowTwistDeg(Side::Right, -kUp, kUp, kLeft).has_value());
}

// --- C.3 (shoulder) ----------------------------------------------------

// Directions in the shoulder's fixed frame: x forward, y right, z down.
const Vec3 kShForward = Vec3::UnitX();
const Vec3 kShRight = Vec3::UnitY();
const Vec3 kShDown = Vec3::UnitZ();

TEST(ShoulderC3, ElevationIsTheUnsignedAngleFromStraightDown) {
  EXPECT_NEAR(shoulderElevationDeg(kShDown), 0.0, 1e-12);
  EXPECT_NEAR(shoulderElevationDeg(kShForward), 90.0, 1e-12);
  EXPECT_NEAR(shoulderElevationDeg(-kShDown), 180.0, 1e-12);
  EXPECT_NEAR(shoulderElevationDeg((kShDown + kShForward).normalized()), 45.0, 1e-12);
}

TEST(ShoulderC3, AbductionIsAwayFromTheBodyPositive) {
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Right, kShForward), 0.0, 1e-12);
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Right, kShRight), 90.0,
              1e-12);  // right arm out to the right
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Left, -kShRight), 90.0,
              1e-12);  // left arm out to the left
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Right, (kShForward - kShRight).normalized()), -45.0,
              1e-12);  // across
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Left, (kShForward + kShRight).normalized()), -45.0,
              1e-12);
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Right, -kShForward), 180.0, 1e-12);  // straight back
  // Behind and slightly inwards (a hand behind the back) stays continuous past 180.
  const Vec3 behindIn = (-kShForward - 0.2 * kShRight).normalized();
  EXPECT_NEAR(*shoulderAbductionDeg(Side::Right, behindIn), 180.0 + radToDeg(std::atan(0.2)), 1e-9);
  EXPECT_FALSE(shoulderAbductionDeg(Side::Right, kShDown).has_value());
}

TEST(ShoulderC3, TwistIsTheAxialRotationLeftByTheSwing) {
  // Hanging arm turned outwards by 30°: the inside of the elbow faces away
  // from the body, which is + (Appendix B).
  EXPECT_NEAR(shoulderTwistDeg(Side::Right, rotZ(30.0)), 30.0, 1e-12);
  EXPECT_NEAR(shoulderTwistDeg(Side::Left, rotZ(-30.0)), 30.0, 1e-12);
  // Raised forward without turning: the inside of the elbow faces up, twist 0.
  EXPECT_NEAR(shoulderTwistDeg(Side::Right, rotY(90.0)), 0.0, 1e-12);
  // Raised sideways without turning: the inside of the elbow faces forward, twist 0.
  const Mat3 sideways = shoulderRotation(Side::Right, {90.0, 90.0, 0.0});
  EXPECT_NEAR(sideways.col(0).dot(kShForward), 1.0, 1e-12);
  EXPECT_NEAR(shoulderTwistDeg(Side::Right, sideways), 0.0, 1e-12);
}

TEST(ShoulderC3, TheTwistDoesNotJumpWhenTheHangingArmSwings) {
  // The thesis's discontinuity: with Euler twist, swinging the hanging arm
  // forward then backward makes twist jump 0 → 180. The swing-twist twist
  // stays at 0 through the hanging position.
  for (double e : {-10.0, -1.0, -0.01, 0.0, 0.01, 1.0, 10.0}) {
    const Mat3 R = shoulderRotation(Side::Right, {e, 0.0, 0.0});
    EXPECT_NEAR(shoulderTwistDeg(Side::Right, R), 0.0, 1e-9) << e;
  }
}

TEST(ShoulderC3, AnglesInvertTheRotation) {
  for (Side side : {Side::Left, Side::Right}) {
    for (double e : {5.0, 45.0, 90.0, 135.0, 175.0}) {
      for (double a : {-45.0, 0.0, 60.0, 120.0, 180.0, 250.0}) {
        for (double t : {-70.0, 0.0, 45.0, 90.0}) {
          const ShoulderAngles s = shoulderAngles(side, shoulderRotation(side, {e, a, t}));
          EXPECT_NEAR(s.elevationDeg, e, 1e-9);
          EXPECT_NEAR(s.abductionDeg, a, 1e-9);
          EXPECT_NEAR(s.twistDeg, t, 1e-9);
        }
      }
    }
  }
}

// --- Neck ----------------------------------------------------------------

TEST(Neck, AnglesFollowAppendixB) {
  // Tilted back: the head's up axis leans backwards.
  NeckAngles n = neckAngles(rotY(-20.0));
  EXPECT_NEAR(n.elevationDeg, 20.0, 1e-12);
  EXPECT_NEAR(n.abductionDeg, 0.0, 1e-12);
  EXPECT_NEAR(n.twistDeg, 0.0, 1e-12);
  // Tilted to the right: the top of the head moves to −Y.
  n = neckAngles(rotX(15.0));
  EXPECT_NEAR(n.abductionDeg, 15.0, 1e-12);
  EXPECT_LT((rotX(15.0) * kUp).y(), 0.0);
  // Turned right: the nose turns to −Y.
  n = neckAngles(rotZ(-30.0));
  EXPECT_NEAR(n.twistDeg, 30.0, 1e-12);
  for (double e : {-40.0, 0.0, 30.0}) {
    for (double a : {-40.0, 10.0, 45.0}) {
      for (double t : {-60.0, 0.0, 55.0}) {
        const NeckAngles back = neckAngles(neckRotation({e, a, t}));
        EXPECT_NEAR(back.elevationDeg, e, 1e-9);
        EXPECT_NEAR(back.abductionDeg, a, 1e-9);
        EXPECT_NEAR(back.twistDeg, t, 1e-9);
      }
    }
  }
}

// --- C.4 -----------------------------------------------------------------

// A tracker whose offset is an exact affine function of the angles: every
// tile recovers it exactly, inside and (extrapolated) outside the grid.
EyeCalibration affineTable() {
  EyeCalibration c;
  c.targetDeg = EyeCalibration::grid(20.0, 15.0);
  for (std::size_t j = 0; j < 9; ++j) {
    const Vec2 t = c.targetDeg[j];
    c.rawPx[j] = Vec2(-1.5 * t.x() + 0.1 * t.y() + 2.0, -1.2 * t.y() + 0.05 * t.x() - 1.0);
  }
  return c;
}

TEST(EyeC4, TheTargetsComeBackExactly) {
  EyeMap map;
  ASSERT_TRUE(EyeMap::build(affineTable(), &map).isOk());
  const EyeCalibration c = affineTable();
  for (std::size_t j = 0; j < 9; ++j) {
    const EyeAngles a = map.lookup(c.rawPx[j]);
    EXPECT_NEAR(a.azimuthDeg, c.targetDeg[j].x(), 1e-9) << j;
    EXPECT_NEAR(a.elevationDeg, c.targetDeg[j].y(), 1e-9) << j;
    EXPECT_EQ(a.region, EyeRegion::Inside);
  }
}

TEST(EyeC4, HandComputedInterpolation) {
  // Points 4 (centre) and 5 (azimuth +20, elevation 0) and 2 (20, 15):
  // halfway between 4 and 5 in raw space is halfway in angle.
  EyeCalibration c;
  c.targetDeg = EyeCalibration::grid(20.0, 15.0);
  // raw = (az, el) except point 8 pushed outwards: tiles that do not use
  // point 8 must not notice.
  for (std::size_t j = 0; j < 9; ++j) c.rawPx[j] = c.targetDeg[j];
  c.rawPx[8] = Vec2(26.0, -19.0);
  EyeMap map;
  ASSERT_TRUE(EyeMap::build(c, &map).isOk());
  EyeAngles a = map.lookup(Vec2(10.0, 0.0));
  EXPECT_NEAR(a.azimuthDeg, 10.0, 1e-12);
  EXPECT_NEAR(a.elevationDeg, 0.0, 1e-12);
  a = map.lookup(Vec2(15.0, 10.0));  // in tile (4, 2, 5): identity there
  EXPECT_NEAR(a.azimuthDeg, 15.0, 1e-12);
  EXPECT_NEAR(a.elevationDeg, 10.0, 1e-12);
  // Tile 3 = (4, 5, 8): raw (13, −9.5) is the midpoint of 4 and 8 → angles (10, −7.5).
  a = map.lookup(Vec2(13.0, -9.5));
  EXPECT_EQ(a.tile, 3);
  EXPECT_NEAR(a.azimuthDeg, 10.0, 1e-12);
  EXPECT_NEAR(a.elevationDeg, -7.5, 1e-12);
}

TEST(EyeC4, OutsideTheGridExtrapolatesThenGoesOffScale) {
  EyeMap map;
  ASSERT_TRUE(EyeMap::build(affineTable(), &map).isOk());
  // 20 % beyond the right edge: extrapolated, still exact for an affine tracker.
  auto rawAt = [&](double az, double el) {
    return Vec2(-1.5 * az + 0.1 * el + 2.0, -1.2 * el + 0.05 * az - 1.0);
  };
  EyeAngles a = map.lookup(rawAt(24.0, 3.0));
  EXPECT_EQ(a.region, EyeRegion::Extrapolated);
  EXPECT_NEAR(a.azimuthDeg, 24.0, 1e-9);
  EXPECT_NEAR(a.elevationDeg, 3.0, 1e-9);
  // Twice as far out as the grid's edge: λ₄ = −1 < −0.5, off scale.
  a = map.lookup(rawAt(40.0, 0.0));
  EXPECT_EQ(a.region, EyeRegion::OffScale);
  // The inverse draws the same boundary.
  const Vec2 r = map.inverse(24.0, 3.0);
  EXPECT_NEAR((r - rawAt(24.0, 3.0)).norm(), 0.0, 1e-9);
}

TEST(EyeC4, BadTablesAreRefusedWithThePointsToRetake) {
  EyeCalibration c = affineTable();
  c.rawPx[5] = c.rawPx[4];  // tiles 2 and 3 collapse
  EyeMap map;
  Status s = EyeMap::build(c, &map);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("re-take point"), std::string::npos) << s.reason();
  c = affineTable();
  std::swap(c.rawPx[1], c.rawPx[7]);  // top and bottom swapped: folded
  s = EyeMap::build(c, &map);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("folded"), std::string::npos) << s.reason();
}

TEST(EyeC4, AMirroredCameraWorks) {
  EyeCalibration c = affineTable();
  for (auto& r : c.rawPx) r.x() = -r.x();  // every tile's orientation flips
  EyeMap map;
  ASSERT_TRUE(EyeMap::build(c, &map).isOk());
  const EyeAngles a = map.lookup(c.rawPx[2]);
  EXPECT_NEAR(a.azimuthDeg, c.targetDeg[2].x(), 1e-9);
  EXPECT_NEAR(a.elevationDeg, c.targetDeg[2].y(), 1e-9);
}

// --- Sign conventions through the kinematic tree (Appendix B) --------------

struct Tree {
  BodyDimensions d = BodyDimensions::fromStature(175.0);
  BodyPose pose(const Posture& p) const { return forwardKinematics(p, d); }
};

TEST(AppendixBSigns, ArmJoints) {
  Tree tree;
  Posture rest;
  const BodyPose r = tree.pose(rest);
  // At rest the arms hang: wrist below elbow below shoulder.
  EXPECT_NEAR((r.point(Point::RightElbow) - r.point(Point::RightShoulder)).normalized().dot(-kUp),
              1.0, 1e-12);
  // Upper arm N (inside of the elbow) faces forward; forearm N (back of the
  // wrist) faces out; the thumb is forward (the forearm's O points back for
  // the right arm); the palm's A points down.
  EXPECT_NEAR(r.segment(Segment::RightUpperArm).linear().col(0).dot(kForward), 1.0, 1e-12);
  EXPECT_NEAR(r.segment(Segment::RightForearm).linear().col(0).dot(-kLeft), 1.0, 1e-12);
  EXPECT_NEAR(r.segment(Segment::LeftForearm).linear().col(0).dot(kLeft), 1.0, 1e-12);
  EXPECT_NEAR(r.segment(Segment::RightPalm).linear().col(2).dot(-kUp), 1.0, 1e-12);

  Posture p;
  p.angle(Dof::RightShoulderElevation) = 90;  // arm forward
  EXPECT_NEAR((tree.pose(p).point(Point::RightElbow) - r.point(Point::RightShoulder))
                  .normalized()
                  .dot(kForward),
              1.0, 1e-12);
  p.angle(Dof::RightShoulderAbduction) = 90;  // arm out to the right
  EXPECT_NEAR((tree.pose(p).point(Point::RightElbow) - r.point(Point::RightShoulder))
                  .normalized()
                  .dot(-kLeft),
              1.0, 1e-12);
  p = Posture{};
  p.angle(Dof::LeftShoulderElevation) = 90;
  p.angle(Dof::LeftShoulderAbduction) = -30;  // across the body: toward −Y for the left arm
  EXPECT_LT((tree.pose(p).point(Point::LeftElbow) - r.point(Point::LeftShoulder)).y(), 0.0);

  p = Posture{};
  p.angle(Dof::RightElbowFlex) = 90;  // wrist toward the shoulder: forearm forward
  const BodyPose flexed = tree.pose(p);
  EXPECT_NEAR((flexed.point(Point::RightWrist) - flexed.point(Point::RightElbow))
                  .normalized()
                  .dot(kForward),
              1.0, 1e-12);
  // Elbow twist 0 with the elbow bent: thumb up, back of the wrist out.
  EXPECT_NEAR(flexed.segment(Segment::RightForearm).linear().col(0).dot(-kLeft), 1.0, 1e-12);
  p.angle(Dof::RightElbowTwist) = 90;  // thumb out: palm up, back of the wrist down
  EXPECT_NEAR(tree.pose(p).segment(Segment::RightForearm).linear().col(0).dot(-kUp), 1.0, 1e-12);

  p = Posture{};
  p.angle(Dof::RightShoulderTwist) = 90;  // inside of the elbow away from the body
  EXPECT_NEAR(tree.pose(p).segment(Segment::RightUpperArm).linear().col(0).dot(-kLeft), 1.0, 1e-12);

  p = Posture{};
  p.angle(Dof::RightWristPitch) = 90;  // hand up = toward the back of the hand (out)
  EXPECT_NEAR(tree.pose(p).segment(Segment::RightPalm).linear().col(2).dot(-kLeft), 1.0, 1e-12);
  p = Posture{};
  p.angle(Dof::RightWristYaw) = 30;  // away from the thumb (the thumb is forward)
  EXPECT_LT(tree.pose(p).segment(Segment::RightPalm).linear().col(2).x(), 0.0);
  p.angle(Dof::RightWristYaw) = -20;  // toward the thumb
  EXPECT_GT(tree.pose(p).segment(Segment::RightPalm).linear().col(2).x(), 0.0);
}

TEST(AppendixBSigns, HeadAndEye) {
  Tree tree;
  Posture p;
  const BodyPose r = tree.pose(p);
  EXPECT_NEAR(r.segment(Segment::Head).linear().col(0).dot(kForward), 1.0, 1e-12);  // N: the face
  EXPECT_NEAR(r.segment(Segment::Head).linear().col(2).dot(kUp), 1.0, 1e-12);       // A: head up
  EXPECT_NEAR(r.point(Point::HeadCrown).z(), tree.d.neckBaseHeightCm + tree.d.headCm, 1e-12);
  EXPECT_LT(r.point(Point::EyeCenter).y(), 0.0);  // the right eye
  p.angle(Dof::NeckElevation) = 20;               // up/back
  EXPECT_GT(tree.pose(p).segment(Segment::Head).linear().col(0).z(), 0.0);
  p = Posture{};
  p.angle(Dof::NeckAbduction) = 20;  // right
  EXPECT_LT(tree.pose(p).point(Point::HeadCrown).y(), 0.0);
  p = Posture{};
  p.angle(Dof::NeckTwist) = 30;  // nose to the right
  EXPECT_LT(tree.pose(p).segment(Segment::Head).linear().col(0).y(), 0.0);
  EXPECT_GT(gazeDirection(20.0, 0.0).y(), 0.0);  // azimuth + to the left
  EXPECT_GT(gazeDirection(0.0, 10.0).z(), 0.0);  // elevation + up
}

TEST(AppendixBSigns, TorsoEuler) {
  EXPECT_GT((torsoRotation({0, 0, 30}) * kForward).y(), 0.0);  // yaw + turns left
  EXPECT_LT((torsoRotation({0, 20, 0}) * kForward).z(), 0.0);  // pitch + leans forward
  EXPECT_GT((torsoRotation({20, 0, 0}) * kLeft).z(), 0.0);     // roll +: the left side rises
  const Vec3 e = torsoEulerDeg(torsoRotation({10, -20, 150}));
  EXPECT_NEAR(e.x(), 10, 1e-9);
  EXPECT_NEAR(e.y(), -20, 1e-9);
  EXPECT_NEAR(e.z(), 150, 1e-9);
}

TEST(AppendixBSigns, NegativeElevationIsTheArmSwungBack) {
  Tree tree;
  Posture back;
  back.angle(Dof::LeftShoulderElevation) = -30;
  back.angle(Dof::LeftShoulderAbduction) = 0;
  back.angle(Dof::LeftElbowFlex) = 90;
  const Posture canonical = canonicalPosture(back);
  EXPECT_DOUBLE_EQ(canonical.angle(Dof::LeftShoulderElevation), 30.0);
  EXPECT_DOUBLE_EQ(canonical.angle(Dof::LeftShoulderAbduction), 180.0);
  const BodyPose a = tree.pose(back);
  const BodyPose b = tree.pose(canonical);
  for (std::size_t i = 0; i < kPointCount; ++i)
    EXPECT_NEAR((a.pointCm[i] - b.pointCm[i]).norm(), 0.0, 1e-9);
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    EXPECT_NEAR((a.T_W_Seg[s].linear() - b.T_W_Seg[s].linear()).norm(), 0.0, 1e-9);
  }
  EXPECT_LT(a.point(Point::LeftElbow).x(), 0.0);  // behind the torso
}

}  // namespace
}  // namespace director::body
