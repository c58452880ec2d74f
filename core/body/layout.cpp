// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements layout.hpp: Appendix B's data order, as one table.
#include "core/body/layout.hpp"

#include <array>
#include <bit>
#include <vector>

namespace director::body {
namespace {

constexpr Field pos(Point p, std::uint8_t axis) { return {FieldKind::Position, static_cast<std::uint8_t>(p), axis}; }
constexpr Field ang(Dof d) { return {FieldKind::Angle, static_cast<std::uint8_t>(d), 0}; }
constexpr Field nrm(Segment s, std::uint8_t axis) { return {FieldKind::Normal, static_cast<std::uint8_t>(s), axis}; }
constexpr Field apr(Segment s, std::uint8_t axis) { return {FieldKind::Approach, static_cast<std::uint8_t>(s), axis}; }

constexpr std::array<Field, 28> armLayout(bool left) {
  const std::uint8_t side = left ? 0 : 4;          // Point offset
  const std::uint8_t seg = left ? 0 : 3;           // Segment offset
  const std::uint8_t dof = left ? 0 : kSideStride; // Dof offset
  auto P = [&](Point p, std::uint8_t a) { return Field{FieldKind::Position, static_cast<std::uint8_t>(index(p) + side), a}; };
  auto D = [&](Dof d) { return Field{FieldKind::Angle, static_cast<std::uint8_t>(index(d) + dof), 0}; };
  auto N = [&](Segment s, std::uint8_t a) { return Field{FieldKind::Normal, static_cast<std::uint8_t>(index(s) + seg), a}; };
  auto A = [&](Segment s, std::uint8_t a) { return Field{FieldKind::Approach, static_cast<std::uint8_t>(index(s) + seg), a}; };
  return {P(Point::LeftShoulder, 0), P(Point::LeftShoulder, 1), P(Point::LeftShoulder, 2),
          D(Dof::LeftShoulderElevation), D(Dof::LeftShoulderAbduction), D(Dof::LeftShoulderTwist),
          N(Segment::LeftUpperArm, 0), N(Segment::LeftUpperArm, 1), N(Segment::LeftUpperArm, 2),
          A(Segment::LeftUpperArm, 0), A(Segment::LeftUpperArm, 1), A(Segment::LeftUpperArm, 2),
          P(Point::LeftElbow, 0), P(Point::LeftElbow, 1), P(Point::LeftElbow, 2),
          D(Dof::LeftElbowFlex), D(Dof::LeftElbowTwist),
          N(Segment::LeftForearm, 0), N(Segment::LeftForearm, 1), N(Segment::LeftForearm, 2),
          A(Segment::LeftForearm, 0), A(Segment::LeftForearm, 1), A(Segment::LeftForearm, 2),
          P(Point::LeftWrist, 0), P(Point::LeftWrist, 1), P(Point::LeftWrist, 2),
          D(Dof::LeftWristPitch), D(Dof::LeftWristYaw)};
}

constexpr std::array<Field, 24> handLayout(bool left) {
  const std::uint8_t side = left ? 0 : 4;
  const std::uint8_t seg = left ? 0 : 3;
  const std::uint8_t dof = left ? 0 : kSideStride;
  std::array<Field, 24> f{};
  std::size_t n = 0;
  for (std::uint8_t a = 0; a < 3; ++a) f[n++] = Field{FieldKind::Position, static_cast<std::uint8_t>(index(Point::LeftPalm) + side), a};
  for (std::uint8_t a = 0; a < 3; ++a) f[n++] = Field{FieldKind::Normal, static_cast<std::uint8_t>(index(Segment::LeftPalm) + seg), a};
  for (std::uint8_t a = 0; a < 3; ++a) f[n++] = Field{FieldKind::Approach, static_cast<std::uint8_t>(index(Segment::LeftPalm) + seg), a};
  for (std::size_t d = index(Dof::LeftPalmArch); d <= index(Dof::LeftRingPinkieAbduction); ++d) {
    f[n++] = Field{FieldKind::Angle, static_cast<std::uint8_t>(d + dof), 0};
  }
  return f;
}

constexpr auto kLeftArm = armLayout(true);
constexpr auto kRightArm = armLayout(false);
constexpr auto kLeftHand = handLayout(true);
constexpr auto kRightHand = handLayout(false);
constexpr std::array<Field, 5> kEyeFields = {pos(Point::EyeCenter, 0), pos(Point::EyeCenter, 1), pos(Point::EyeCenter, 2),
                                       ang(Dof::EyeElevation), ang(Dof::EyeAzimuth)};
constexpr std::array<Field, 12> kHead = {
    pos(Point::HeadCrown, 0), pos(Point::HeadCrown, 1), pos(Point::HeadCrown, 2),
    ang(Dof::NeckElevation), ang(Dof::NeckAbduction), ang(Dof::NeckTwist),
    nrm(Segment::Head, 0), nrm(Segment::Head, 1), nrm(Segment::Head, 2),
    apr(Segment::Head, 0), apr(Segment::Head, 1), apr(Segment::Head, 2)};
constexpr std::array<Field, 12> kTorso = {
    pos(Point::TorsoCenter, 0), pos(Point::TorsoCenter, 1), pos(Point::TorsoCenter, 2),
    Field{FieldKind::TorsoEuler, 0, 0}, Field{FieldKind::TorsoEuler, 1, 0}, Field{FieldKind::TorsoEuler, 2, 0},
    nrm(Segment::Torso, 0), nrm(Segment::Torso, 1), nrm(Segment::Torso, 2),
    apr(Segment::Torso, 0), apr(Segment::Torso, 1), apr(Segment::Torso, 2)};

std::string_view axisName(std::uint8_t axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

// "left.shoulder.elevation" -> "shoulder.elevation" for the column name.
std::string_view withoutSide(std::string_view name) {
  for (std::string_view prefix : {"left.", "right."}) {
    if (name.substr(0, prefix.size()) == prefix) return name.substr(prefix.size());
  }
  return name;
}

}  // namespace

std::span<const Field> partLayout(Part part) {
  switch (part) {
    case Part::LeftArm: return kLeftArm;
    case Part::LeftHand: return kLeftHand;
    case Part::RightArm: return kRightArm;
    case Part::RightHand: return kRightHand;
    case Part::Eye: return kEyeFields;
    case Part::Head: return kHead;
    case Part::Torso: return kTorso;
  }
  return {};
}

std::size_t fieldCount(PartMask mask) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < kPartCount; ++p) {
    if (mask & maskOf(static_cast<Part>(p))) n += partLayout(static_cast<Part>(p)).size();
  }
  return n;
}

double fieldBias(const Field& field) {
  return field.kind == FieldKind::Normal || field.kind == FieldKind::Approach ? 1e4 : 10.0;
}

double fieldValue(const BodyFrame& frame, const Field& field) {
  switch (field.kind) {
    case FieldKind::Position: return frame.positionCm[field.item][field.axis];
    case FieldKind::Angle: return frame.angleDeg[field.item];
    case FieldKind::TorsoEuler: return frame.torsoEulerDeg[field.item];
    case FieldKind::Normal: return frame.axes[field.item].normal[field.axis];
    case FieldKind::Approach: return frame.axes[field.item].approach[field.axis];
  }
  return 0.0;
}

void setFieldValue(BodyFrame& frame, const Field& field, double value) {
  switch (field.kind) {
    case FieldKind::Position: frame.positionCm[field.item][field.axis] = value; break;
    case FieldKind::Angle: frame.angleDeg[field.item] = value; break;
    case FieldKind::TorsoEuler: frame.torsoEulerDeg[field.item] = value; break;
    case FieldKind::Normal: frame.axes[field.item].normal[field.axis] = value; break;
    case FieldKind::Approach: frame.axes[field.item].approach[field.axis] = value; break;
  }
}

std::string fieldName(Part part, const Field& field) {
  std::string name{partName(part)};
  name += '.';
  switch (field.kind) {
    case FieldKind::Position:
      name += withoutSide(pointName(static_cast<Point>(field.item)));
      name += '.';
      name += axisName(field.axis);
      break;
    case FieldKind::Angle: name += withoutSide(dofName(static_cast<Dof>(field.item))); break;
    case FieldKind::TorsoEuler: name += field.item == 0 ? "roll" : field.item == 1 ? "pitch" : "yaw"; break;
    case FieldKind::Normal:
    case FieldKind::Approach:
      name += withoutSide(segmentName(static_cast<Segment>(field.item)));
      name += field.kind == FieldKind::Normal ? ".normal." : ".approach.";
      name += axisName(field.axis);
      break;
  }
  return name;
}

}  // namespace director::body
