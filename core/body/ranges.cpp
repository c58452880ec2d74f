// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements ranges.hpp: The minimum and maximum of every value the model serves.
#include "core/body/ranges.hpp"

#include "core/body/kinematics.hpp"

namespace director::body {
namespace {

// How far the subject may step or lean away from the standing spot, on top
// of the segment lengths, for the position ranges.
constexpr double kWanderCm = 50.0;

Range sideIndependentRange(Dof left) {
  switch (left) {
    // AAOS: flexion/abduction 180 (elevation is their common measure).
    case Dof::LeftShoulderElevation:
      return {0.0, 180.0};
    // AAOS horizontal adduction 135 from the side = 45 across the front;
    // extension 60 and horizontal abduction 45 reach straight back (180).
    case Dof::LeftShoulderAbduction:
      return {-45.0, 180.0};
    // AAOS medial rotation 70 (−), lateral rotation 90 (+ "away from body").
    case Dof::LeftShoulderTwist:
      return {-70.0, 90.0};
    case Dof::LeftElbowFlex:
      return {0.0, 138.0};  // thesis 3.2.3
    case Dof::LeftElbowTwist:
      return {-65.0, 107.0};  // thesis 3.2.3
    // AAOS extension 70 (hand up, +), flexion 80 (−).
    case Dof::LeftWristPitch:
      return {-80.0, 70.0};
    // AAOS radial deviation 20 (toward the thumb, −), ulnar 30 (+).
    case Dof::LeftWristYaw:
      return {-20.0, 30.0};
    case Dof::LeftThumbForeAbduction:
    case Dof::LeftForeMiddleAbduction:
    case Dof::LeftMiddleRingAbduction:
    case Dof::LeftRingPinkieAbduction:
      return {0.0, 30.0};  // Appendix B
    // Appendix B: "for all finger joints the range is 0-90"; the palm arch
    // has no range of its own there and takes the finger joints' (a choice).
    default:
      return {0.0, 90.0};
  }
}

}  // namespace

Range dofRange(Dof dof) {
  switch (dof) {
    // AAOS cervical spine: extension (+, up/back) 45, flexion 45, lateral
    // bending 45, rotation 60.
    case Dof::NeckElevation:
      return {-45.0, 45.0};
    case Dof::NeckAbduction:
      return {-45.0, 45.0};
    case Dof::NeckTwist:
      return {-60.0, 60.0};
    // LaValle §5.3: pitch 20 up, 25 down; yaw ±35.
    case Dof::EyeElevation:
      return {-25.0, 20.0};
    case Dof::EyeAzimuth:
      return {-35.0, 35.0};
    default:
      break;
  }
  const std::size_t i = index(dof);
  return sideIndependentRange(static_cast<Dof>(i < kSideStride ? i : i - kSideStride));
}

Range torsoEulerRange(std::size_t i) {
  // AAOS thoracolumbar: lateral bending 35 (roll), flexion 80 (pitch +,
  // forward) and extension 25.
  if (i == 0) return {-35.0, 35.0};
  if (i == 1) return {-25.0, 80.0};
  return {-180.0, 180.0};
}

PositionRange pointRange(Point point, const BodyDimensions& d, const Vec3& standingCm) {
  const double shoulder = shoulderInTorso(Side::Left, d).norm();
  double reach = 0.0;
  switch (point) {
    case Point::LeftShoulder:
    case Point::RightShoulder:
      reach = shoulder;
      break;
    case Point::LeftElbow:
    case Point::RightElbow:
      reach = shoulder + d.upperArmCm;
      break;
    case Point::LeftWrist:
    case Point::RightWrist:
      reach = shoulder + d.upperArmCm + d.forearmCm;
      break;
    case Point::LeftPalm:
    case Point::RightPalm:
      reach = shoulder + d.upperArmCm + d.forearmCm + d.palmCentreCm;
      break;
    case Point::HeadCrown:
      reach = d.neckBaseHeightCm + d.headCm;
      break;
    case Point::EyeCenter:
      reach = (neckBaseInTorso(d) + eyeInHead(d)).norm();
      break;
    case Point::TorsoCenter:
      reach = 0.0;
      break;
  }
  const Vec3 r = Vec3::Constant(reach + kWanderCm);
  return {standingCm - r, standingCm + r};
}

Range fieldRange(const Field& field, const BodyDimensions& dims, const Vec3& standingCm) {
  switch (field.kind) {
    case FieldKind::Angle:
      return dofRange(static_cast<Dof>(field.item));
    case FieldKind::TorsoEuler:
      return torsoEulerRange(field.item);
    case FieldKind::Normal:
    case FieldKind::Approach:
      return {-1.0, 1.0};
    case FieldKind::Position: {
      const PositionRange box = pointRange(static_cast<Point>(field.item), dims, standingCm);
      return {box.minCm[field.axis], box.maxCm[field.axis]};
    }
  }
  return {};
}

}  // namespace director::body
