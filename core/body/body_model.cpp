// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements body_model.hpp: The body model.
#include "core/body/body_model.hpp"

#include "core/body/text.hpp"

namespace director::body {
namespace {

std::size_t siteIndex(Site s) {
  return static_cast<std::size_t>(s);
}
std::size_t sideIndex(Side s) {
  return static_cast<std::size_t>(s);
}

}  // namespace

BodyModel::BodyModel(Rig rig, SubjectCalibration calibration, BodyModelConfig config)
    : rig_(std::move(rig)), config_(config), eyeFilter_(config.eyeFilter) {
  T_W_X_ = rig_.transmitter.T_W_X();
  for (auto& f : birdFilters_) f = BirdFilter(config_.birdFilter);
  for (auto& f : gloveFilters_) f = GloveFilter(config_.gloveFilter);
  calibration_ = std::move(calibration);
  // A table that cannot be tiled leaves the eye uncalibrated (always stale)
  // until setCalibration succeeds; everything else works.
  (void)EyeMap::build(calibration_.eye, &eyeMap_);
}

Status BodyModel::setCalibration(SubjectCalibration calibration) {
  for (const GloveBinding& g : rig_.gloves) {
    if (calibration.glove(g.side).sensors != g.sensors) {
      return {
          Errc::InvalidArgument,
          text::printf("calibration: the %s glove is calibrated for %d sensors but the rig has %d",
                       std::string(sideName(g.side)).c_str(), calibration.glove(g.side).sensors,
                       g.sensors)};
    }
  }
  EyeMap map;
  if (rig_.eyeTracker) {
    if (Status s = EyeMap::build(calibration.eye, &map); !s) return s;
  }
  calibration_ = std::move(calibration);
  eyeMap_ = std::move(map);
  return Status::ok();
}

void BodyModel::addBird(int unit, const BirdSample& sample) {
  const BirdBinding* b = rig_.birdUnit(unit);
  if (!b) {
    ++counters_.unknownBirdUnits;
    return;
  }
  ++counters_.birdSamples;
  birdFilters_[siteIndex(b->site)].add(sample);
}

void BodyModel::addGlove(Side side, const GloveSample& sample) {
  if (sample.count != calibration_.glove(side).sensors) {
    ++counters_.gloveMismatched;
    return;
  }
  ++counters_.gloveSamples;
  gloveFilters_[sideIndex(side)].add(sample);
}

void BodyModel::addEye(const EyeSample& sample) {
  ++counters_.eyeSamples;
  if (!sample.tracking) ++counters_.eyeLost;
  eyeFilter_.add(sample);
}

std::optional<Pose3> BodyModel::segmentFromBird(Site site) const {
  const auto& b = birds_[siteIndex(site)];
  if (!b) return std::nullopt;
  const Pose3 T_W_S = T_W_X_ * makePose(b->R_X_S, b->positionCm);
  return T_W_S * mountPose(site, calibration_.mount(site), calibration_.body).inverse();
}

const BodyFrame& BodyModel::update(Instant now) {
  ++counters_.updates;
  fresh_.fill(false);
  // Latest filtered sample of each device.
  constexpr std::array<Device, kSiteCount> kBirdDevice = {kLeftCuffBird, kRightCuffBird, kNeckBird,
                                                          kHeadBird};
  for (std::size_t s = 0; s < kSiteCount; ++s) {
    if (auto f = birdFilters_[s].take()) {
      birds_[s] = *f;
      fresh_[kBirdDevice[s]] = true;
      oldest_[kBirdDevice[s]] = f->oldest;
    }
  }
  for (Side side : {Side::Left, Side::Right}) {
    if (auto f = gloveFilters_[sideIndex(side)].take()) {
      gloves_[sideIndex(side)] = *f;
      const Device d = side == Side::Left ? kLeftGlove : kRightGlove;
      fresh_[d] = true;
      oldest_[d] = f->oldest;
    }
  }
  if (auto f = eyeFilter_.take()) {
    const EyeAngles a = eyeMap_.lookup(f->pupilMinusCrPx);
    eyeRegion_ = a.region;
    if (a.region == EyeRegion::OffScale) {
      ++counters_.eyeOffScale;
    } else {
      if (a.region == EyeRegion::Extrapolated) ++counters_.eyeExtrapolated;
      eye_ = a;
      fresh_[kEye] = true;
      oldest_[kEye] = f->oldest;
    }
  }

  // Update joint angles and transforms.
  const std::optional<Pose3> torso = segmentFromBird(Site::NeckBase);
  if (torso) {
    pose_.segment(Segment::Torso) = *torso;
    pose_.point(Point::TorsoCenter) = torso->translation();
  }
  for (Side side : {Side::Left, Side::Right}) {
    const std::optional<Pose3> forearm = segmentFromBird(cuffOf(side));
    solveHand(side, forearm);
    if (torso && forearm) solveArm(side, *torso, *forearm);
  }
  if (const auto head = segmentFromBird(Site::HeadBand); torso && head) solveHead(*torso, *head);
  if (eye_) {
    frame_.angle(Dof::EyeAzimuth) = eye_->azimuthDeg;
    frame_.angle(Dof::EyeElevation) = eye_->elevationDeg;
  }
  if (torso) frame_.torsoEulerDeg = torsoEulerDeg(torso->linear());
  frame_.positionCm = pose_.pointCm;
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    frame_.axes[s].normal = pose_.T_W_Seg[s].linear().col(0);
    frame_.axes[s].approach = pose_.T_W_Seg[s].linear().col(2);
  }
  frame_.sequence = counters_.updates;
  frame_.updatedAt = now;
  markParts();
  return frame_;
}

void BodyModel::solveHand(Side side, const std::optional<Pose3>& T_W_FA) {
  const auto& g = gloves_[sideIndex(side)];
  if (g) {
    const GloveCalibration& cal = calibration_.glove(side);
    const auto sensors = gloveSensors(cal.sensors);
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      if (sensors[i].kind != GloveSensorKind::Joint) continue;  // DIP and thumb rotation: no DOF
      frame_.angle(onSide(sensors[i].dof, side)) = angleFromRaw(g->raw[i], cal.sensor[i]);  // C1
    }
  }
  if (T_W_FA) {
    const Mat3 R_W_Palm =
        T_W_FA->linear() * wristRotation(side, frame_.angle(onSide(Dof::LeftWristPitch, side)),
                                         frame_.angle(onSide(Dof::LeftWristYaw, side)));
    const Vec3 wrist = *T_W_FA * Vec3(0.0, 0.0, calibration_.body.forearmCm);
    pose_.segment(onSide(Segment::LeftPalm, side)) = makePose(R_W_Palm, wrist);
    pose_.point(onSide(Point::LeftPalm, side)) =
        wrist + calibration_.body.palmCentreCm * R_W_Palm.col(2);
  }
}

void BodyModel::solveArm(Side side, const Pose3& T_W_Torso, const Pose3& T_W_FA) {
  const BodyDimensions& d = calibration_.body;
  const std::size_t si = sideIndex(side);
  auto A = [&](Dof left) -> double& { return frame_.angle(onSide(left, side)); };

  // Footnote 6: the shoulder a fixed perpendicular distance from the trunk;
  // the elbow one forearm length back from the wrist along the forearm.
  const Vec3 shoulder = T_W_Torso * shoulderInTorso(side, d);
  const Mat3 R_W_Sh = T_W_Torso.linear() * shoulderFixedFrame();
  const Mat3& R_W_FA = T_W_FA.linear();
  const Vec3 a = R_W_FA.col(2);             // elbow → wrist
  const Vec3 elbow = T_W_FA.translation();  // = wrist − forearm · a
  const Vec3 wrist = elbow + d.forearmCm * a;
  const Vec3 upper = elbow - shoulder;
  if (upper.norm() < 1e-6) return;    // elbow on the shoulder: nothing to solve
  const Vec3 z = upper.normalized();  // the upper arm's A
  const Vec3 b = -z;                  // elbow → shoulder
  const Vec3 u = R_W_Sh.transpose() * z;

  // C.3 elevation and abduction.
  const double elevation = shoulderElevationDeg(u);
  const auto abduction = shoulderAbductionDeg(side, u);
  if (abduction) heldAbduction_[si] = *abduction;
  // C2.
  const double flex = elbowFlexDeg(a, b);

  Mat3 R_W_UA;
  double shoulderTwist = 0.0;
  double elbowTwist = 0.0;
  const Vec3 wn = R_W_FA.col(0);  // wrist normal: the back of the wrist
  // C3; undefined when the forearm is in line with the upper arm.
  const std::optional<double> c3 = elbowTwistDeg(side, a, b, wn);
  if (flex >= kStraightElbowBelowDeg && flex <= 180.0 - kStraightElbowBelowDeg && c3) {
    // The upper arm's frame from the wrist: its N (the inside of the elbow)
    // is the direction the forearm bends toward.
    const Vec3 x = perpendicularUnit(a, z);
    R_W_UA.col(0) = x;
    R_W_UA.col(1) = z.cross(x);
    R_W_UA.col(2) = z;
    shoulderTwist = shoulderTwistDeg(side, R_W_Sh.transpose() * R_W_UA);  // C.3
    elbowTwist = *c3;
    heldShoulderTwist_[si] = shoulderTwist;
  } else {
    // Straight arm (or, from bad data, one folded flat): only the sum of the
    // two twists is observable. Keep the shoulder's and give the elbow the
    // rest, so the forearm stays exact.
    shoulderTwist = heldShoulderTwist_[si];
    R_W_UA = R_W_Sh * swingRotation(Vec3::UnitZ(), u) * rotZ(sideFactor(side) * shoulderTwist);
    elbowTwist = elbowTwistFromNormalDeg(side, a, perpendicularUnit(R_W_UA.col(0), a), wn);
  }
  A(Dof::LeftShoulderElevation) = elevation;
  A(Dof::LeftShoulderAbduction) = heldAbduction_[si];
  A(Dof::LeftShoulderTwist) = shoulderTwist;
  A(Dof::LeftElbowFlex) = flex;
  A(Dof::LeftElbowTwist) = elbowTwist;

  pose_.segment(onSide(Segment::LeftUpperArm, side)) = makePose(R_W_UA, shoulder);
  pose_.segment(onSide(Segment::LeftForearm, side)) = T_W_FA;
  pose_.point(onSide(Point::LeftShoulder, side)) = shoulder;
  pose_.point(onSide(Point::LeftElbow, side)) = elbow;
  pose_.point(onSide(Point::LeftWrist, side)) = wrist;
}

void BodyModel::solveHead(const Pose3& T_W_Torso, const Pose3& T_W_Head) {
  const BodyDimensions& d = calibration_.body;
  const NeckAngles n = neckAngles(T_W_Torso.linear().transpose() * T_W_Head.linear());
  frame_.angle(Dof::NeckElevation) = n.elevationDeg;
  frame_.angle(Dof::NeckAbduction) = n.abductionDeg;
  frame_.angle(Dof::NeckTwist) = n.twistDeg;
  // The head hangs from the neck base on the torso (T_d = T_p · T_j); the
  // head bird gives its orientation.
  const Pose3 head = makePose(T_W_Head.linear(), T_W_Torso * neckBaseInTorso(d));
  pose_.segment(Segment::Head) = head;
  pose_.point(Point::HeadCrown) = head * Vec3(0.0, 0.0, d.headCm);
  pose_.point(Point::EyeCenter) = head * eyeInHead(d);
}

void BodyModel::markParts() {
  auto present = [&](Device d) {
    switch (d) {
      case kNeckBird:
        return rig_.birdAt(Site::NeckBase) != nullptr;
      case kLeftCuffBird:
        return rig_.birdAt(Site::LeftCuff) != nullptr;
      case kRightCuffBird:
        return rig_.birdAt(Site::RightCuff) != nullptr;
      case kHeadBird:
        return rig_.birdAt(Site::HeadBand) != nullptr;
      case kLeftGlove:
        return rig_.glove(Side::Left) != nullptr;
      case kRightGlove:
        return rig_.glove(Side::Right) != nullptr;
      case kEye:
        return rig_.eyeTracker;
      default:
        return false;
    }
  };
  auto mark = [&](Part part, std::initializer_list<Device> deps) {
    bool fresh = true;
    bool reported = true;
    Instant oldest = Instant::max();
    for (Device d : deps) {
      fresh = fresh && present(d) && fresh_[d];
      if (oldest_[d])
        oldest = std::min(oldest, *oldest_[d]);
      else
        reported = false;
    }
    // The oldest sample behind the part, once every device it needs has reported.
    frame_.oldestSampleAt[index(part)] = reported ? std::optional<Instant>(oldest) : std::nullopt;
    if (fresh)
      frame_.stale &= ~maskOf(part);
    else
      frame_.stale |= maskOf(part);
  };
  mark(Part::LeftArm, {kNeckBird, kLeftCuffBird, kLeftGlove});
  mark(Part::LeftHand, {kLeftGlove, kLeftCuffBird});
  mark(Part::RightArm, {kNeckBird, kRightCuffBird, kRightGlove});
  mark(Part::RightHand, {kRightGlove, kRightCuffBird});
  mark(Part::Head, {kNeckBird, kHeadBird});
  mark(Part::Eye, {kEye, kNeckBird, kHeadBird});
  mark(Part::Torso, {kNeckBird});
}

}  // namespace director::body
