// SPDX-License-Identifier: MIT
/// @file
/// @brief The body model as drawn (core/body/figure.hpp): segments end at the frame's own points,
///        the hand and fingers hang off the palm frame with the thumb forward, finger angles bend
///        the phalanges toward the palm, the shoulder's elevation is the drawn upper arm's angle
///        from hanging, the gaze follows the eye angles, and missing or stale parts are marked.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/body/dimensions.hpp"
#include "core/body/figure.hpp"
#include "core/body/kinematics.hpp"

namespace director::body {
namespace {

BodyFrame frameOf(const Posture& p) {
  BodyFrame f;
  fillFrame(canonicalPosture(p), forwardKinematics(p, BodyDimensions::fromStature(175.0)), f);
  return f;
}

const FigureSegment& seg(const Figure& fig, std::string_view name) {
  const std::size_t i = figureSegmentIndex(name);
  EXPECT_LT(i, kFigureSegmentCount) << name;
  return fig.segments[std::min(i, kFigureSegmentCount - 1)];
}

double degreesBetween(const Vec3& a, const Vec3& b) {
  return radToDeg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

Posture standing() {
  Posture p;
  p.torsoPositionCm = Vec3(60.0, 0.0, 100.0);
  return p;
}

TEST(Figure, NamesAndJointsRoundTrip) {
  for (std::size_t i = 0; i < kFigureSegmentCount; ++i) {
    EXPECT_EQ(figureSegmentIndex(figureSegmentName(i)), i);
  }
  EXPECT_EQ(figureSegmentIndex("knee"), kFigureSegmentCount);
  EXPECT_EQ(figureSegmentJoint(figureSegmentIndex("spine")), FigureJoint::None);
  EXPECT_EQ(figureSegmentJoint(figureSegmentIndex("right.upperarm")), FigureJoint::Shoulder);
  EXPECT_EQ(figureSegmentJoint(figureSegmentIndex("left.forearm")), FigureJoint::Elbow);
  EXPECT_EQ(figureSegmentJoint(figureSegmentIndex("left.palm")), FigureJoint::Wrist);
  EXPECT_EQ(figureSegmentJoint(figureSegmentIndex("right.pinkie.3")), FigureJoint::Finger);
  EXPECT_EQ(figureSegmentSide(figureSegmentIndex("right.thumb.1")), Side::Right);
  EXPECT_EQ(figureSegmentSide(figureSegmentIndex("left.ring.2")), Side::Left);
}

TEST(Figure, ArmsEndAtTheModelsPoints) {
  const BodyFrame f = frameOf(standing());
  const Figure fig = figureOf(f);
  for (const auto& s : fig.segments) EXPECT_TRUE(s.valid);
  EXPECT_EQ(seg(fig, "left.upperarm").fromCm, f.position(Point::LeftShoulder));
  EXPECT_EQ(seg(fig, "left.upperarm").toCm, f.position(Point::LeftElbow));
  EXPECT_EQ(seg(fig, "right.forearm").toCm, f.position(Point::RightWrist));
  EXPECT_EQ(seg(fig, "spine").fromCm, f.position(Point::TorsoCenter));
  EXPECT_EQ(seg(fig, "head").toCm, f.position(Point::HeadCrown));
  EXPECT_TRUE((seg(fig, "shoulders").fromCm - f.position(Point::LeftShoulder)).isZero());
}

TEST(Figure, TheHandHangsWithTheThumbForwardAndTheFingersDown) {
  const BodyFrame f = frameOf(standing());
  const Figure fig = figureOf(f);
  const double handCm = BodyDimensions::fromStature(175.0).handCm;
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    const Vec3 wrist = seg(fig, s + ".palm").fromCm;
    // Arms hanging, elbow twist 0: the thumb is forward (+X) of the palm.
    EXPECT_GT(seg(fig, s + ".thumb.3").toCm.x(), seg(fig, s + ".palm").toCm.x() + 2.0) << s;
    // The pinkie is behind the fore finger.
    EXPECT_GT(seg(fig, s + ".fore.1").fromCm.x(), seg(fig, s + ".pinkie.1").fromCm.x() + 4.0) << s;
    // The middle fingertip hangs about a hand's length below the wrist
    // (the fingers rest straight in the zero posture).
    const Vec3 tip = seg(fig, s + ".middle.3").toCm;
    EXPECT_NEAR((wrist - tip).norm(), handCm, 0.1 * handCm) << s;
    EXPECT_LT(tip.z(), wrist.z() - 0.8 * handCm) << s;
  }
}

TEST(Figure, FingerAnglesBendThePhalangesTowardThePalm) {
  Posture p = standing();
  p.angle(Dof::LeftForeMcp) = 90.0;
  p.angle(Dof::LeftForePip) = 45.0;
  const BodyFrame f = frameOf(p);
  const Figure fig = figureOf(f);
  const SegmentAxes& palm = f.axes[index(Segment::LeftPalm)];
  const Vec3 proximal = seg(fig, "left.fore.1").toCm - seg(fig, "left.fore.1").fromCm;
  const Vec3 middle = seg(fig, "left.fore.2").toCm - seg(fig, "left.fore.2").fromCm;
  const Vec3 distal = seg(fig, "left.fore.3").toCm - seg(fig, "left.fore.3").fromCm;
  // MCP 90: the proximal phalanx at right angles to the palm, toward its
  // inside (−N, N being the back of the hand).
  EXPECT_NEAR(degreesBetween(proximal, palm.approach), 90.0, 1e-6);
  EXPECT_LT(proximal.normalized().dot(palm.normal), -0.99);
  // PIP 45, DIP 2/3 of it: 135° and 165° from the palm's axis.
  EXPECT_NEAR(degreesBetween(middle, palm.approach), 135.0, 1e-6);
  EXPECT_NEAR(degreesBetween(distal, palm.approach), 165.0, 1e-6);
  // Chained: each phalanx starts where the last one ended.
  EXPECT_TRUE((seg(fig, "left.fore.2").fromCm - seg(fig, "left.fore.1").toCm).isZero(1e-9));
  // The other hand is untouched: its fore finger straight along its palm.
  const Vec3 right = seg(fig, "right.fore.1").toCm - seg(fig, "right.fore.1").fromCm;
  EXPECT_NEAR(degreesBetween(right, f.axes[index(Segment::RightPalm)].approach),
              f.angle(Dof::RightForeMiddleAbduction), 1e-6);
}

TEST(Figure, TheDrawnUpperArmMakesTheShoulderElevationWithTheSpine) {
  for (double elevation : {0.0, 30.0, 90.0, 150.0}) {
    Posture p = standing();
    p.angle(Dof::LeftShoulderElevation) = elevation;
    p.angle(Dof::RightShoulderElevation) = elevation / 2;
    const Figure fig = figureOf(frameOf(p));
    const Vec3 down = seg(fig, "spine").fromCm - seg(fig, "spine").toCm;
    const auto drawn = [&](const char* name) {
      return degreesBetween(seg(fig, name).toCm - seg(fig, name).fromCm, down);
    };
    EXPECT_NEAR(drawn("left.upperarm"), elevation, 1e-6);
    EXPECT_NEAR(drawn("right.upperarm"), elevation / 2, 1e-6);
  }
}

TEST(Figure, TheGazeFollowsTheEyeAngles) {
  Posture p = standing();
  const Figure ahead = figureOf(frameOf(p));
  ASSERT_TRUE(ahead.gazeValid);
  EXPECT_NEAR(ahead.gazeDirection.x(), 1.0, 1e-9);  // the head faces +X
  p.angle(Dof::EyeAzimuth) = 20.0;                  // + to the left (C.4)
  p.angle(Dof::EyeElevation) = -10.0;               // down
  const BodyFrame f = frameOf(p);
  const Figure fig = figureOf(f);
  EXPECT_EQ(fig.gazeFromCm, f.position(Point::EyeCenter));
  EXPECT_NEAR(radToDeg(std::atan2(fig.gazeDirection.y(), fig.gazeDirection.x())), 20.0, 1e-6);
  EXPECT_NEAR(radToDeg(std::asin(fig.gazeDirection.z())), -10.0, 1e-6);
}

TEST(Figure, MissingPartsAreInvalidAndStalePartsAreMarked) {
  BodyFrame f = frameOf(standing());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.position(Point::RightElbow) = Vec3::Constant(nan);
  f.position(Point::EyeCenter) = Vec3::Constant(nan);
  f.stale = kMaskLH;
  const Figure fig = figureOf(f);
  EXPECT_FALSE(seg(fig, "right.upperarm").valid);
  EXPECT_FALSE(seg(fig, "right.forearm").valid);
  EXPECT_TRUE(seg(fig, "left.upperarm").valid);
  EXPECT_FALSE(fig.gazeValid);
  EXPECT_TRUE(seg(fig, "left.middle.2").stale);
  EXPECT_TRUE(seg(fig, "left.palm").stale);
  EXPECT_FALSE(seg(fig, "left.forearm").stale);
  EXPECT_FALSE(seg(fig, "right.middle.2").stale);
}

}  // namespace
}  // namespace director::body
