// SPDX-License-Identifier: MIT
/// @file
/// @brief The readable text formats: rig descriptions and subject calibrations.
#include <gtest/gtest.h>

#include "core/body/calibration.hpp"
#include "core/body/rig.hpp"

namespace director::body {
namespace {

void expectNear(const Mat3& a, const Mat3& b) {
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
}

TEST(RigFile, DefaultRigRoundTrips) {
  Rig rig = defaultRig();
  rig.birds[1].mount.R_Seg_S = fromZyxDeg(12.5, -3.0, 170.0);
  rig.transmitter.rotationDeg = Vec3(5, 0, 0);
  Rig back;
  ASSERT_TRUE(parseRig(formatRig(rig), &back).isOk()) << formatRig(rig);
  EXPECT_EQ(back.name, rig.name);
  ASSERT_EQ(back.birds.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(back.birds[i].unit, rig.birds[i].unit);
    EXPECT_EQ(back.birds[i].site, rig.birds[i].site);
    EXPECT_NEAR((back.birds[i].mount.offsetCm - rig.birds[i].mount.offsetCm).norm(), 0, 1e-12);
    expectNear(back.birds[i].mount.R_Seg_S, rig.birds[i].mount.R_Seg_S);
  }
  EXPECT_EQ(back.gloves.size(), 2u);
  EXPECT_EQ(back.transmitter.hemisphere, Hemisphere::Aft);
  expectNear(back.transmitter.T_W_X().linear(), rig.transmitter.T_W_X().linear());
}

TEST(RigFile, TheTransmitterFrameIsTheFlockManuals) {
  // flock spec §5.5: +X toward the user (out of the screen), +Y left, +Z down;
  // the thesis's world: X toward the screen, Y left, Z up.
  const Pose3 T = defaultRig().transmitter.T_W_X();
  EXPECT_NEAR((T.linear() * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear() * Vec3::UnitY() - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear() * Vec3::UnitZ() - Vec3(0, 0, -1)).norm(), 0, 1e-12);
}

TEST(RigFile, APartialRigKeepsTheDefaults) {
  Rig rig;
  ASSERT_TRUE(
      parseRig("rig: bench-2\ngloves:\n  - {side: right, sensors: 22}\neye_tracker: false\n", &rig)
          .isOk());
  EXPECT_EQ(rig.name, "bench-2");
  EXPECT_EQ(rig.birds.size(), 4u);
  ASSERT_EQ(rig.gloves.size(), 1u);
  EXPECT_EQ(rig.gloves[0].sensors, 22);
  EXPECT_EQ(rig.glove(Side::Left), nullptr);
  EXPECT_FALSE(rig.eyeTracker);
}

TEST(RigFile, ErrorsNameTheLineAndField) {
  Rig rig;
  Status s = parseRig("rig: x\nbirds:\n  - unit: 1\n    site: neck.bas\n", &rig);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("line 4"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("birds[0].site"), std::string::npos) << s.reason();
  s = parseRig("transmiter: {}\n", &rig);
  EXPECT_NE(s.reason().find("did you mean 'transmitter'"), std::string::npos) << s.reason();
  s = parseRig("transmitter: {full_scale_inch: 50}\n", &rig);
  EXPECT_NE(s.reason().find("36, 72 or 144"), std::string::npos) << s.reason();
  s = parseRig("birds:\n  - {unit: 1, site: neck.base}\n  - {unit: 1, site: head.band}\n", &rig);
  EXPECT_NE(s.reason().find("unit used twice"), std::string::npos) << s.reason();
  s = parseRig("birds: [unit: 1\n", &rig);
  EXPECT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("line "), std::string::npos) << s.reason();
}

TEST(RigFile, ARepeatedKeyIsAnErrorNamingBothLines) {
  Rig rig;
  Status s = parseRig("transmitter: {full_scale_inch: 72}\nbirds: []\ntransmitter: {}\n", &rig);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.reason(),
            "line 3, column 1: transmitter: the key is repeated (first at line 1); each key may "
            "appear once");
  // Nested maps and maps inside lists too.
  s = parseRig("birds:\n  - {unit: 1, site: neck.base, unit: 2}\n", &rig);
  EXPECT_NE(s.reason().find("unit: the key is repeated"), std::string::npos) << s.reason();
}

TEST(RigFile, AnAliasBombIsRefusedNotExpanded) {
  // a is ten numbers, b ten a's, ... h ten g's: 10^8 numbers once expanded.
  std::string bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (char c = 'b'; c <= 'h'; ++c) {
    bomb += c;
    bomb += ": &";
    bomb += c;
    bomb += " [";
    for (int i = 0; i < 10; ++i) {
      bomb += i > 0 ? ", *" : "*";
      bomb += static_cast<char>(c - 1);
    }
    bomb += "]\n";
  }
  Rig rig;
  const Status s = parseRig(bomb, &rig);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("expands to more than"), std::string::npos) << s.reason();
}

TEST(CalibrationFile, RoundTripsLosslessly) {
  SubjectCalibration c = SubjectCalibration::nominal(defaultRig(), 181.3);
  c.subject = "A. \"Director\" Bee";
  c.mount(Site::LeftCuff).R_Seg_S = fromZyxDeg(-33.3, 12.0, 95.0);
  c.glove(Side::Right) = nominalGlove(Side::Right, 22);
  c.glove(Side::Right).sensor[7].gainDegPerCount = -0.123456789012345;
  const std::string text = formatCalibration(c);
  SubjectCalibration back;
  ASSERT_TRUE(parseCalibration(text, SubjectCalibration{}, &back).isOk()) << text;
  EXPECT_EQ(back.subject, c.subject);
  EXPECT_EQ(back.body, c.body);
  EXPECT_EQ(back.gloves, c.gloves);
  EXPECT_EQ(back.eye, c.eye);
  for (std::size_t i = 0; i < kSiteCount; ++i) {
    EXPECT_NEAR((back.mounts[i].offsetCm - c.mounts[i].offsetCm).norm(), 0, 1e-12);
    expectNear(back.mounts[i].R_Seg_S, c.mounts[i].R_Seg_S);
  }
  EXPECT_NE(text.find("fore.dip"), std::string::npos);
}

TEST(CalibrationFile, AStatureAloneScalesTheBody) {
  const SubjectCalibration base = SubjectCalibration::nominal(defaultRig());
  SubjectCalibration c;
  ASSERT_TRUE(
      parseCalibration("subject: kid\nbody: {stature_cm: 140, forearm_cm: 20}\n", base, &c).isOk());
  EXPECT_DOUBLE_EQ(c.body.upperArmCm, 0.186 * 140);
  EXPECT_DOUBLE_EQ(c.body.forearmCm, 20.0);
  EXPECT_EQ(c.gloves, base.gloves);
}

TEST(CalibrationFile, ErrorsNameTheLineAndField) {
  const SubjectCalibration base = SubjectCalibration::nominal(defaultRig());
  SubjectCalibration c;
  Status s = parseCalibration("gloves:\n  left:\n    calibration:\n      fore.dip: {offset: 3}\n",
                              base, &c);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find("line 4"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("no sensor 'fore.dip' on a 18-sensor glove"), std::string::npos)
      << s.reason();
  s = parseCalibration("body: {stature_cm: 175, forarm_cm: 3}\n", base, &c);
  EXPECT_NE(s.reason().find("did you mean 'forearm_cm'"), std::string::npos) << s.reason();
  s = parseCalibration("format: director-calibration 2\n", base, &c);
  EXPECT_NE(s.reason().find("expected 'director-calibration 1'"), std::string::npos) << s.reason();
  // An eye table that cannot be tiled is refused with the points to re-take.
  SubjectCalibration bad = base;
  bad.eye.rawPx[1] = bad.eye.rawPx[4];
  s = parseCalibration(formatCalibration(bad), base, &c);
  EXPECT_NE(s.reason().find("re-take point"), std::string::npos) << s.reason();
}

}  // namespace
}  // namespace director::body
