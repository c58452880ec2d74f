// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/body/geometry.hpp: Rotation and frame helpers shared by the body model,
///        its calibration and the forward model, in degrees at the interface.
#include <gtest/gtest.h>

#include "core/body/derivatives.hpp"
#include "core/body/dimensions.hpp"
#include "core/body/geometry.hpp"
#include "core/body/glove.hpp"
#include "core/body/inputs.hpp"
#include "core/body/ranges.hpp"
#include "core/random.hpp"

namespace director::body {
namespace {

TEST(Geometry, ZyxEulerRoundTripsAndMatchesTheFlockMatrix) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const double z = rng.uniform01() * 360 - 180, y = rng.uniform01() * 178 - 89,
                 x = rng.uniform01() * 360 - 180;
    const Vec3 back = toZyxDeg(fromZyxDeg(z, y, x));
    EXPECT_NEAR(wrapDeg(back[0] - z), 0.0, 1e-9);
    EXPECT_NEAR(back[1], y, 1e-9);
    EXPECT_NEAR(wrapDeg(back[2] - x), 0.0, 1e-9);
  }
  // flock spec §10.3: az 90, el 0, roll −45 has M = [[0,1,0],[−.7071,0,−.7071],[−.7071,0,.7071]].
  const BirdSample s =
      BirdSample::fromAngles(Vec3::Zero(), LengthUnit::Inch, 90, 0, -45, kTimeZero);
  Mat3 M;
  const double h = std::sqrt(0.5);
  M << 0, 1, 0, -h, 0, -h, -h, 0, h;
  EXPECT_NEAR((s.flockMatrix() - M).norm(), 0.0, 1e-12);
  const BirdSample fromM =
      BirdSample::fromFlockMatrix(Vec3::Zero(), LengthUnit::Inch, M, kTimeZero);
  EXPECT_NEAR((fromM.flockAnglesDeg() - Vec3(90, 0, -45)).norm(), 0.0, 1e-9);
}

TEST(Geometry, SwingIsMinimalAndWrapsAreHalfOpen) {
  const Vec3 a = Vec3(1, 2, 3).normalized();
  const Vec3 b = Vec3(-2, 0.5, 1).normalized();
  const Mat3 R = swingRotation(a, b);
  EXPECT_NEAR((R * a - b).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R * a.cross(b).normalized() - a.cross(b).normalized()).norm(), 0.0,
              1e-12);  // axis fixed
  EXPECT_NEAR((swingRotation(a, -a) * a + a).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(wrapDeg(180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapDeg(-180.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapDeg(540.0), 180.0);
  EXPECT_DOUBLE_EQ(wrapDegAbove(-90.0, -90.0), 270.0);
  EXPECT_DOUBLE_EQ(wrapDegAbove(-100.0, -90.0), 260.0);
  EXPECT_NEAR(signedAngleDeg(Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()), 90.0, 1e-12);
  EXPECT_NEAR(signedAngleDeg(Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitZ()), -90.0, 1e-12);
}

TEST(Inputs, BirdUnitsConvert) {
  BirdSample s;
  s.position = Vec3(10, -5, 3.5);
  EXPECT_NEAR(s.positionCm().x(), 25.4, 1e-12);
  s.unit = LengthUnit::Centimetre;
  EXPECT_NEAR(s.positionInch().x(), 10 / 2.54, 1e-12);
}

TEST(Dimensions, ProportionsOfStature) {
  const BodyDimensions d = BodyDimensions::fromStature(180.0);
  EXPECT_NEAR(d.upperArmCm, 0.186 * 180, 1e-12);
  EXPECT_NEAR(d.forearmCm, 0.146 * 180, 1e-12);
  EXPECT_NEAR(2 * d.shoulderHalfWidthCm, 0.259 * 180, 1e-12);
  EXPECT_NEAR(d.wristSpanCm(), BodyDimensions::wristSpanPerStature() * 180,
              1e-5);  // lengths kept to 1e-6 cm
  EXPECT_NEAR(d.neckBaseHeightCm + d.headCm, 180.0 * (1.0 - (0.818 + 0.530) / 2.0), 1e-5);
}

TEST(Ranges, ThesisValuesAndEveryDofHasARange) {
  EXPECT_EQ(dofRange(Dof::LeftElbowFlex), (Range{0, 138}));
  EXPECT_EQ(dofRange(Dof::RightElbowTwist), (Range{-65, 107}));
  EXPECT_EQ(dofRange(Dof::RightForePip), (Range{0, 90}));
  EXPECT_EQ(dofRange(Dof::LeftRingPinkieAbduction), (Range{0, 30}));
  for (std::size_t i = 0; i < kDofCount; ++i) {
    const Range r = dofRange(static_cast<Dof>(i));
    EXPECT_LT(r.min, r.max) << dofName(static_cast<Dof>(i));
    if (i < kSideStride) {
      EXPECT_EQ(r, dofRange(static_cast<Dof>(i + kSideStride)));
    }
  }
  // Every Appendix B field has a range a client can use.
  const BodyDimensions d = BodyDimensions::fromStature(175);
  for (std::size_t p = 0; p < kPartCount; ++p) {
    for (const Field& f : partLayout(static_cast<Part>(p))) {
      const Range r = fieldRange(f, d, Vec3(60, 0, 0));
      EXPECT_LT(r.min, r.max) << fieldName(static_cast<Part>(p), f);
    }
  }
  const PositionRange wrist = pointRange(Point::LeftWrist, d, Vec3(60, 0, 0));
  EXPECT_GT(wrist.maxCm.x() - 60, d.upperArmCm + d.forearmCm);
}

TEST(GloveTable, EveryHandDofHasExactlyOneSensor) {
  for (int count : {18, 22}) {
    const auto sensors = gloveSensors(count);
    ASSERT_EQ(sensors.size(), static_cast<std::size_t>(count));
    std::array<int, kDofCount> seen{};
    for (const GloveSensor& s : sensors) {
      if (s.kind == GloveSensorKind::Joint) ++seen[index(s.dof)];
    }
    for (std::size_t d = index(Dof::LeftWristPitch); d <= index(Dof::LeftRingPinkieAbduction);
         ++d) {
      EXPECT_EQ(seen[d], 1) << count << " " << dofName(static_cast<Dof>(d));
    }
  }
  // cyberglove spec §5.1/§5.2 record positions.
  EXPECT_EQ(gloveSensors(18)[3].name, "abduction.thumb-fore");
  EXPECT_EQ(gloveSensors(18)[15].name, "palm.arch");
  EXPECT_EQ(gloveSensors(18)[17].name, "wrist.yaw");
  EXPECT_EQ(gloveSensors(22)[6].name, "fore.dip");
  EXPECT_EQ(gloveSensors(22)[18].name, "abduction.ring-pinkie");
  EXPECT_EQ(gloveSensors(22)[20].name, "wrist.pitch");
  EXPECT_TRUE(gloveSensors(20).empty());
  std::array<double, kDofCount> a{};
  a[index(Dof::RightForePip)] = 60;
  EXPECT_DOUBLE_EQ(sensorAngleDeg(gloveSensors(22)[6], Side::Right, a), 40.0);
}

TEST(Derivatives, ExactForConstantAccelerationAtUnevenSteps) {
  FrameDerivatives d;
  BodyFrame f;
  const double times[] = {0.0, 0.010, 0.025, 0.031};
  for (int k = 0; k < 4; ++k) {
    const double t = times[k];
    f.updatedAt = kTimeZero + fromSeconds(t);
    f.angle(Dof::LeftElbowFlex) = 10 + 40 * t + 0.5 * 300 * t * t;  // v = 40 + 300 t, a = 300
    f.position(Point::RightWrist) = Vec3(1, 2, 3) * (5 * t - 0.5 * 80 * t * t);
    d.push(f);
    if (k == 1) {
      EXPECT_TRUE(d.hasVelocity());
      EXPECT_FALSE(d.hasAcceleration());
    }
  }
  ASSERT_TRUE(d.hasAcceleration());
  EXPECT_NEAR(d.velocity(Dof::LeftElbowFlex), 40 + 300 * 0.031, 1e-6);
  EXPECT_NEAR(d.acceleration(Dof::LeftElbowFlex), 300, 1e-6);
  EXPECT_NEAR(
      (d.pointVelocityCmPerS()[index(Point::RightWrist)] - Vec3(1, 2, 3) * (5 - 80 * 0.031)).norm(),
      0, 1e-6);
  EXPECT_NEAR((d.pointAccelerationCmPerS2()[index(Point::RightWrist)] + Vec3(1, 2, 3) * 80).norm(),
              0, 1e-6);
}

TEST(Derivatives, AnglesCrossingTheirCutDoNotSpike) {
  FrameDerivatives d;
  BodyFrame f;
  const double values[] = {268.0, 269.5, -89.0};  // abduction through its cut at 270 / −90
  for (int k = 0; k < 3; ++k) {
    f.updatedAt = kTimeZero + std::chrono::milliseconds(10 * k);
    f.angle(Dof::LeftShoulderAbduction) = values[k];
    d.push(f);
  }
  EXPECT_NEAR(d.velocity(Dof::LeftShoulderAbduction), 150.0, 1e-6);
  // A frame that is not newer is ignored.
  f.angle(Dof::LeftShoulderAbduction) = 0;
  d.push(f);
  EXPECT_NEAR(d.velocity(Dof::LeftShoulderAbduction), 150.0, 1e-6);
}

}  // namespace
}  // namespace director::body
