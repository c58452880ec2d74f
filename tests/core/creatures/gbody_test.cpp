// SPDX-License-Identifier: MIT
/// @file
/// @brief The GBody and the Body Control System's mappings (4.1): direct (left = left), mirror
///        (left = right), puppet (one hand is the figure).
#include <gtest/gtest.h>

#include "core/creatures/gbody.hpp"
#include "core/segment/synthetic.hpp"

namespace director::creatures {
namespace {

using body::Dof;

TEST(GBody, HasTheThesisPartsAsJointSegments) {
  GBody g;
  std::vector<std::string> names;
  for (const auto& s : g.hierarchy().segments()) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "trunk", "head", "left.upperarm", "left.forearm", "left.hand", "left.thumb",
                       "left.thumb.tip", "right.upperarm", "right.forearm", "right.hand",
                       "right.thumb", "right.thumb.tip", "left.eye", "right.eye"}));
  EXPECT_EQ(g.hierarchy().segment(g.upperArm[0]).dofs.size(), 3u);
  EXPECT_EQ(g.hierarchy().segment(g.forearm[1]).dofs.size(), 2u);
  EXPECT_EQ(g.hierarchy().segment(g.hand[0]).dofs.size(), 2u);
  EXPECT_EQ(g.hierarchy().segment(g.head).dofs.size(), 3u);
  EXPECT_EQ(g.hierarchy().segment(g.eye[0]).dofs.size(), 2u);
}

TEST(BodyControl, DirectMapPutsTheFigureInTheUsersPosture) {
  body::BodyFrame f = segment::restFrame();
  f.angle(Dof::LeftShoulderElevation) = 90.0;  // left arm forward
  f.angle(Dof::LeftShoulderAbduction) = 0.0;
  f.angle(Dof::LeftElbowFlex) = 0.0;
  f.angle(Dof::RightShoulderElevation) = 90.0;  // right arm sideways
  f.angle(Dof::RightShoulderAbduction) = 90.0;
  f.angle(Dof::RightElbowFlex) = 0.0;
  f.angle(Dof::NeckTwist) = 30.0;
  GBody g;
  BodyControl bcs;
  bcs.map(f, g);
  const auto s = g.state();
  const auto* la = s.segment("left.upperarm");
  const auto* ra = s.segment("right.upperarm");
  const Eigen::Vector3d l = la->endCm - la->jointCm, r = ra->endCm - ra->jointCm;
  EXPECT_NEAR(l.normalized().x(), 1.0, 1e-9);   // forward
  EXPECT_NEAR(r.normalized().y(), -1.0, 1e-9);  // the right side is −Y
  EXPECT_DOUBLE_EQ(s.angle("head", "twist"), 30.0);
  EXPECT_DOUBLE_EQ(s.angle("left.upperarm", "elevation"), 90.0);
  // The figure stands at its placement and follows the torso from there.
  EXPECT_TRUE(s.rootCm.isApprox(Eigen::Vector3d(0, 0, 110)));
  f.position(body::Point::TorsoCenter) += Eigen::Vector3d(5, 2, 0);
  bcs.map(f, g);
  EXPECT_TRUE(g.state().rootCm.isApprox(Eigen::Vector3d(5, 2, 110)));
  bcs.recenter();
  bcs.map(f, g);
  EXPECT_TRUE(g.state().rootCm.isApprox(Eigen::Vector3d(0, 0, 110)));
}

TEST(BodyControl, MirrorMapSwapsSidesAndFlipsSidewaysAngles) {
  body::BodyFrame f = segment::restFrame();
  f.angle(Dof::LeftElbowFlex) = 100.0;
  f.angle(Dof::RightElbowFlex) = 10.0;
  f.angle(Dof::RightWristPitch) = 33.0;
  f.angle(Dof::NeckTwist) = 30.0;
  f.angle(Dof::EyeAzimuth) = -12.0;
  GBody g;
  BodyControl bcs;
  bcs.setMode(MapMode::Mirror);
  bcs.map(f, g);
  const auto s = g.state();
  EXPECT_DOUBLE_EQ(s.angle("left.forearm", "flex"), 10.0);
  EXPECT_DOUBLE_EQ(s.angle("right.forearm", "flex"), 100.0);
  EXPECT_DOUBLE_EQ(s.angle("left.hand", "pitch"), 33.0);
  EXPECT_DOUBLE_EQ(s.angle("head", "twist"), -30.0);
  EXPECT_DOUBLE_EQ(s.angle("left.eye", "azimuth"), 12.0);
  f.position(body::Point::TorsoCenter) += Eigen::Vector3d(0, 4, 0);
  bcs.map(f, g);
  EXPECT_NEAR(g.state().rootCm.y(), -4.0, 1e-9);
}

TEST(BodyControl, PuppetMapLetsTheLeftHandDriveTheWholeFigure) {
  body::BodyFrame f = segment::restFrame();
  GBody g;
  BodyControl bcs;
  bcs.setMode(MapMode::Puppet);
  bcs.map(f, g);
  const Eigen::Vector3d home = g.state().rootCm;
  EXPECT_TRUE(home.isApprox(Eigen::Vector3d(0, 0, 110)));
  // Forefinger fully bent (90 of 0–90) → left shoulder at the top of its
  // range (180); middle pip half bent → right elbow at half of 0–138.
  f.angle(Dof::LeftForeMcp) = 90.0;
  f.angle(Dof::LeftMiddlePip) = 45.0;
  f.angle(Dof::LeftThumbMcp) = 0.0;
  f.angle(Dof::LeftWristPitch) = 20.0;
  // The hand moves 10 cm forward: the figure travels 30 cm.
  f.position(body::Point::LeftPalm) += Eigen::Vector3d(10, 0, 0);
  // The right hand and arms do nothing in puppet mode.
  f.angle(Dof::RightElbowFlex) = 120.0;
  bcs.map(f, g);
  const auto s = g.state();
  EXPECT_DOUBLE_EQ(s.angle("left.upperarm", "elevation"), 180.0);
  EXPECT_DOUBLE_EQ(s.angle("right.forearm", "flex"), 69.0);
  EXPECT_DOUBLE_EQ(s.angle("head", "elevation"), -45.0);  // thumb straight: bottom of neck range
  EXPECT_DOUBLE_EQ(s.angle("trunk", "pitch"), 20.0);
  EXPECT_TRUE(s.rootCm.isApprox(home + Eigen::Vector3d(30, 0, 0)));
}

TEST(GBody, ColorsAreClampedAndReported) {
  GBody g;
  g.setColor(g.forearm[0], 2.0);
  g.setColor(g.hand[1], 0.25);
  const auto s = g.state();
  EXPECT_EQ(s.segment("left.forearm")->color, 1.0);
  EXPECT_EQ(s.segment("right.hand")->color, 0.25);
  g.clearColors();
  EXPECT_EQ(g.state().segment("left.forearm")->color, 0.0);
}

}  // namespace
}  // namespace director::creatures
