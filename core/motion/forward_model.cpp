// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements forward_model.hpp: The forward model.
#include "core/motion/forward_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/body/glove.hpp"

namespace director::motion {

using body::Vec3;

ForwardModel::ForwardModel(body::Rig rig, body::SubjectCalibration subject)
    : rig_(std::move(rig)), subject_(std::move(subject)) {
  T_X_W_ = rig_.transmitter.T_W_X().inverse();
  if (rig_.eyeTracker) status_ = body::EyeMap::build(subject_.eye, &eyeMap_);
}

body::BodyPose ForwardModel::pose(const Posture& posture) const {
  return body::forwardKinematics(posture, subject_.body);
}

BirdSample ForwardModel::bird(const body::BirdBinding& binding, const body::BodyPose& pose,
                              Instant t) const {
  const body::Pose3 T_W_S =
      pose.segment(body::siteSegment(binding.site)) *
      body::mountPose(binding.site, subject_.mount(binding.site), subject_.body);
  const body::Pose3 T_X_S = T_X_W_ * T_W_S;
  BirdSample s;
  s.unit = body::LengthUnit::Inch;
  s.position = T_X_S.translation() / body::kCmPerInch;
  s.R_X_S = T_X_S.linear();
  s.measuredAt = t;
  return s;
}

std::optional<BirdSample> ForwardModel::bird(int unit, const Posture& posture, Instant t) const {
  const body::BirdBinding* b = rig_.birdUnit(unit);
  if (!b) return std::nullopt;
  return bird(*b, pose(posture), t);
}

std::array<double, body::kMaxGloveSensors> ForwardModel::gloveExact(Side side,
                                                                    const Posture& posture) const {
  std::array<double, body::kMaxGloveSensors> raw{};
  const body::GloveCalibration& cal = subject_.glove(side);
  const auto sensors = body::gloveSensors(cal.sensors);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    raw[i] =
        body::rawFromAngle(body::sensorAngleDeg(sensors[i], side, posture.angleDeg), cal.sensor[i]);
  }
  return raw;
}

std::optional<GloveSample> ForwardModel::glove(Side side, const Posture& posture, Instant t) const {
  const body::GloveBinding* g = rig_.glove(side);
  if (!g) return std::nullopt;
  const auto exact = gloveExact(side, posture);
  GloveSample s;
  s.count = static_cast<std::uint8_t>(subject_.glove(side).sensors);
  for (std::size_t i = 0; i < s.count; ++i) {
    s.raw[i] = static_cast<std::uint8_t>(std::clamp(std::lround(exact[i]),
                                                    static_cast<long>(body::kGloveRawMin),
                                                    static_cast<long>(body::kGloveRawMax)));
  }
  s.measuredAt = t;
  return s;
}

body::Vec2 ForwardModel::eyeOffset(const Posture& posture) const {
  return eyeMap_.inverse(posture.angle(body::Dof::EyeAzimuth),
                         posture.angle(body::Dof::EyeElevation));
}

std::optional<EyeSample> ForwardModel::eye(const Posture& posture, Instant t, bool open) const {
  if (!rig_.eyeTracker) return std::nullopt;
  EyeSample s;
  s.measuredAt = t;
  if (!open || !eyeMap_.valid()) {
    s.tracking = false;
    return s;
  }
  const body::Vec2 r = eyeOffset(posture);
  s.crH = kCornealReflectionPx.x();
  s.crV = kCornealReflectionPx.y();
  s.pupilH = s.crH + r.x();
  s.pupilV = s.crV + r.y();
  return s;
}

DeviceReadings ForwardModel::evaluate(const Posture& posture, Instant t) const {
  DeviceReadings out;
  const body::BodyPose p = pose(posture);
  for (const body::BirdBinding& b : rig_.birds) out.birds.emplace_back(b.unit, bird(b, p, t));
  for (Side side : {Side::Left, Side::Right})
    out.gloves[static_cast<std::size_t>(side)] = glove(side, posture, t);
  out.eye = eye(posture, t);
  return out;
}

}  // namespace director::motion
