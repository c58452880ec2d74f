// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements skeleton.hpp: The vocabulary of the 49-DOF upper-body model.
#include "core/body/skeleton.hpp"

#include <array>
#include <string>

namespace director::body {
namespace {

constexpr std::array<std::string_view, kDofCount> kDofNames = {
    "left.shoulder.elevation", "left.shoulder.abduction", "left.shoulder.twist",
    "left.elbow.flex", "left.elbow.twist",
    "left.wrist.pitch", "left.wrist.yaw",
    "left.palm.arch",
    "left.thumb.mcp", "left.thumb.ip",
    "left.fore.mcp", "left.fore.pip",
    "left.middle.mcp", "left.middle.pip",
    "left.ring.mcp", "left.ring.pip",
    "left.pinkie.mcp", "left.pinkie.pip",
    "left.abduction.thumb-fore", "left.abduction.fore-middle", "left.abduction.middle-ring",
    "left.abduction.ring-pinkie",
    "right.shoulder.elevation", "right.shoulder.abduction", "right.shoulder.twist",
    "right.elbow.flex", "right.elbow.twist",
    "right.wrist.pitch", "right.wrist.yaw",
    "right.palm.arch",
    "right.thumb.mcp", "right.thumb.ip",
    "right.fore.mcp", "right.fore.pip",
    "right.middle.mcp", "right.middle.pip",
    "right.ring.mcp", "right.ring.pip",
    "right.pinkie.mcp", "right.pinkie.pip",
    "right.abduction.thumb-fore", "right.abduction.fore-middle", "right.abduction.middle-ring",
    "right.abduction.ring-pinkie",
    "neck.elevation", "neck.abduction", "neck.twist",
    "eye.elevation", "eye.azimuth",
};

constexpr std::array<std::string_view, kPointCount> kPointNames = {
    "left.shoulder", "left.elbow", "left.wrist", "left.palm",
    "right.shoulder", "right.elbow", "right.wrist", "right.palm",
    "head.crown", "eye.center", "torso.center",
};

constexpr std::array<std::string_view, kSegmentCount> kSegmentNames = {
    "left.upperarm", "left.forearm", "left.palm", "right.upperarm", "right.forearm", "right.palm",
    "head", "torso",
};

constexpr std::array<std::string_view, kPartCount> kPartNames = {"LA", "LH", "RA", "RH", "EYE", "HED", "TOR"};

}  // namespace

std::string_view dofName(Dof dof) { return kDofNames[index(dof)]; }

std::optional<Dof> parseDof(std::string_view name) {
  for (std::size_t i = 0; i < kDofCount; ++i) {
    if (kDofNames[i] == name) return static_cast<Dof>(i);
  }
  return std::nullopt;
}

std::string_view pointName(Point point) { return kPointNames[index(point)]; }
std::string_view segmentName(Segment s) { return kSegmentNames[index(s)]; }
std::string_view partName(Part part) { return kPartNames[index(part)]; }

std::optional<Part> parsePart(std::string_view name) {
  for (std::size_t i = 0; i < kPartCount; ++i) {
    if (kPartNames[i] == name) return static_cast<Part>(i);
  }
  return std::nullopt;
}

std::optional<PartMask> parsePartList(std::string_view list) {
  PartMask mask = 0;
  while (!list.empty()) {
    const auto comma = list.find(',');
    const std::string_view item = list.substr(0, comma);
    const auto part = parsePart(item);
    if (!part) return std::nullopt;
    mask |= maskOf(*part);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return mask;
}

Part partOf(Dof dof) {
  const std::size_t i = index(dof);
  if (i < index(Dof::LeftPalmArch)) return Part::LeftArm;
  if (i < kSideStride) return Part::LeftHand;
  if (i < index(Dof::RightPalmArch)) return Part::RightArm;
  if (i < 2 * kSideStride) return Part::RightHand;
  if (dof == Dof::EyeElevation || dof == Dof::EyeAzimuth) return Part::Eye;
  return Part::Head;
}

std::span<const Source> partSources(Part part) {
  using S = Source;
  static constexpr std::array<S, 3> kLeftArm{S::NeckBase, S::LeftCuff, S::LeftGlove};
  static constexpr std::array<S, 2> kLeftHand{S::LeftGlove, S::LeftCuff};
  static constexpr std::array<S, 3> kRightArm{S::NeckBase, S::RightCuff, S::RightGlove};
  static constexpr std::array<S, 2> kRightHand{S::RightGlove, S::RightCuff};
  static constexpr std::array<S, 3> kEye{S::Eye, S::HeadBand, S::NeckBase};
  static constexpr std::array<S, 2> kHead{S::NeckBase, S::HeadBand};
  static constexpr std::array<S, 1> kTorso{S::NeckBase};
  // In Part order.
  static constexpr std::array<std::span<const S>, kPartCount> kByPart{
      kLeftArm, kLeftHand, kRightArm, kRightHand, kEye, kHead, kTorso};
  return kByPart[index(part)];
}

}  // namespace director::body
