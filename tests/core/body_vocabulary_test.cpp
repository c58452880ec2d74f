// SPDX-License-Identifier: MIT
/// @file
/// @brief The body model's vocabulary: the 49 named DOFs, Appendix B's part masks and per-part
///        value order.
#include <gtest/gtest.h>

#include <set>

#include "core/body/layout.hpp"

namespace director::body {
namespace {

TEST(Skeleton, FortyNineNamedDofsThatParseBack) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kDofCount; ++i) {
    const auto d = static_cast<Dof>(i);
    names.insert(dofName(d));
    EXPECT_EQ(parseDof(dofName(d)), d);
  }
  EXPECT_EQ(names.size(), 49u);
  EXPECT_EQ(index(Dof::EyeAzimuth), 48u);
  // The right side mirrors the left with a fixed stride.
  EXPECT_EQ(index(Dof::RightElbowFlex), index(Dof::LeftElbowFlex) + kSideStride);
  EXPECT_EQ(index(Dof::RightRingPinkieAbduction), index(Dof::LeftRingPinkieAbduction) + kSideStride);
}

TEST(Skeleton, PartMasksAreAppendixBs) {
  EXPECT_EQ(maskOf(Part::LeftArm), 0x01u);
  EXPECT_EQ(maskOf(Part::LeftHand), 0x02u);
  EXPECT_EQ(maskOf(Part::RightArm), 0x04u);
  EXPECT_EQ(maskOf(Part::RightHand), 0x08u);
  EXPECT_EQ(maskOf(Part::Eye), 0x10u);
  EXPECT_EQ(maskOf(Part::Head), 0x20u);
  EXPECT_EQ(maskOf(Part::Torso), 0x40u);
  EXPECT_EQ(parsePartList("LA,RA,TOR"), kMaskLA | kMaskRA | kMaskTOR);
  EXPECT_FALSE(parsePartList("LA,XX"));
  EXPECT_EQ(partOf(Dof::LeftWristYaw), Part::LeftArm);
  EXPECT_EQ(partOf(Dof::LeftPalmArch), Part::LeftHand);
  EXPECT_EQ(partOf(Dof::RightPinkiePip), Part::RightHand);
  EXPECT_EQ(partOf(Dof::NeckTwist), Part::Head);
  EXPECT_EQ(partOf(Dof::EyeElevation), Part::Eye);
}

TEST(Layout, EachPartHasAppendixBsValueCountAndOrder) {
  EXPECT_EQ(partLayout(Part::LeftArm).size(), 28u);
  EXPECT_EQ(partLayout(Part::LeftHand).size(), 24u);
  EXPECT_EQ(partLayout(Part::Eye).size(), 5u);
  EXPECT_EQ(partLayout(Part::Head).size(), 12u);
  EXPECT_EQ(partLayout(Part::Torso).size(), 12u);
  EXPECT_EQ(fieldCount(kMaskAll), 28u * 2 + 24 * 2 + 5 + 12 + 12);
  // Every DOF appears exactly once across all parts.
  std::multiset<int> dofs;
  for (std::size_t p = 0; p < kPartCount; ++p) {
    for (const Field& f : partLayout(static_cast<Part>(p))) {
      if (f.kind == FieldKind::Angle) dofs.insert(f.item);
    }
  }
  EXPECT_EQ(dofs.size(), 49u);
  EXPECT_EQ(std::set<int>(dofs.begin(), dofs.end()).size(), 49u);
  const auto arm = partLayout(Part::RightArm);
  EXPECT_EQ(fieldName(Part::RightArm, arm[0]), "RA.shoulder.x");
  EXPECT_EQ(fieldName(Part::RightArm, arm[3]), "RA.shoulder.elevation");
  EXPECT_EQ(fieldName(Part::RightArm, arm[6]), "RA.upperarm.normal.x");
  EXPECT_EQ(fieldName(Part::RightArm, arm[27]), "RA.wrist.yaw");
  EXPECT_EQ(fieldName(Part::LeftHand, partLayout(Part::LeftHand)[9]), "LH.palm.arch");
  EXPECT_EQ(fieldName(Part::Torso, partLayout(Part::Torso)[3]), "TOR.roll");
  EXPECT_EQ(fieldBias(arm[0]), 10.0);
  EXPECT_EQ(fieldBias(arm[6]), 1e4);
}

TEST(Layout, SetAndGetAreInverse) {
  BodyFrame frame;
  double v = 1.0;
  for (std::size_t p = 0; p < kPartCount; ++p) {
    for (const Field& f : partLayout(static_cast<Part>(p))) setFieldValue(frame, f, v += 1.0);
  }
  v = 1.0;
  for (std::size_t p = 0; p < kPartCount; ++p) {
    for (const Field& f : partLayout(static_cast<Part>(p))) EXPECT_EQ(fieldValue(frame, f), v += 1.0);
  }
}

}  // namespace
}  // namespace director::body
