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
  for (Site site : {Site::LeftCuff, Site::RightCuff, Site::NeckBase, Site::HeadBand}) {
    if (rig_.birdAt(site)) present_ |= maskOf(static_cast<Source>(siteIndex(site)));
  }
  if (rig_.glove(Side::Left)) present_ |= maskOf(Source::LeftGlove);
  if (rig_.glove(Side::Right)) present_ |= maskOf(Source::RightGlove);
  if (rig_.eyeTracker) present_ |= maskOf(Source::Eye);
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
  fed_ |= maskOf(static_cast<Source>(siteIndex(b->site)));
}

void BodyModel::addGlove(Side side, const GloveSample& sample) {
  if (sample.count != calibration_.glove(side).sensors) {
    ++counters_.gloveMismatched;
    return;
  }
  ++counters_.gloveSamples;
  gloveFilters_[sideIndex(side)].add(sample);
  fed_ |= maskOf(side == Side::Left ? Source::LeftGlove : Source::RightGlove);
}

void BodyModel::addEye(const EyeSample& sample) {
  ++counters_.eyeSamples;
  if (!sample.tracking) ++counters_.eyeLost;
  eyeFilter_.add(sample);
  if (sample.tracking) fed_ |= maskOf(Source::Eye);
}

std::optional<Pose3> BodyModel::segmentFromBird(Site site) const {
  const auto& b = birds_[siteIndex(site)];
  if (!b) return std::nullopt;
  const Pose3 T_W_S = T_W_X_ * makePose(b->R_X_S, b->positionCm);
  return T_W_S * mountPose(site, calibration_.mount(site), calibration_.body).inverse();
}

const BodyFrame& BodyModel::update(Instant now) { return solve(kAllSources, true, now); }

const BodyFrame& BodyModel::updateFed(Instant now) { return solve(fed_, false, now); }

const BodyFrame& BodyModel::solve(SourceMask changed, bool cycle, Instant now) {
  ++counters_.updates;
  fed_ = 0;
  fresh_.fill(false);
  SourceMask took = 0;
  auto take = [&](Source src, const SampleSpan& span) {
    const std::size_t k = index(src);
    fresh_[k] = true;
    delivered_[k] = true;
    span_[k] = span;
    took |= maskOf(src);
  };
  // The filtered value of each source that has one (in a cycle: every
  // source; on sample: those fed since the previous update).
  for (std::size_t s = 0; s < kSiteCount; ++s) {
    const auto src = static_cast<Source>(s);
    if (!(changed & maskOf(src))) continue;
    if (auto f = birdFilters_[s].take()) {
      birds_[s] = *f;
      take(src, *f);
    }
  }
  for (Side side : {Side::Left, Side::Right}) {
    const Source src = side == Side::Left ? Source::LeftGlove : Source::RightGlove;
    if (!(changed & maskOf(src))) continue;
    if (auto f = gloveFilters_[sideIndex(side)].take()) {
      gloves_[sideIndex(side)] = *f;
      take(src, *f);
    }
  }
  if (changed & maskOf(Source::Eye)) {
    if (auto f = eyeFilter_.take()) {
      const EyeAngles a = eyeMap_.lookup(f->pupilMinusCrPx);
      eyeRegion_ = a.region;
      if (a.region == EyeRegion::OffScale) {
        ++counters_.eyeOffScale;
      } else {
        if (a.region == EyeRegion::Extrapolated) ++counters_.eyeExtrapolated;
        eye_ = a;
        take(Source::Eye, *f);
      }
    }
  }

  // Update joint angles and transforms: in a cycle all of them, on sample
  // those whose sources changed (the same functions of the same inputs).
  auto changedSource = [&](Source src) { return cycle || (took & maskOf(src)); };
  const bool neck = changedSource(Source::NeckBase);
  if (neck) {
    torso_ = segmentFromBird(Site::NeckBase);
    if (torso_) {
      pose_.segment(Segment::Torso) = *torso_;
      pose_.point(Point::TorsoCenter) = torso_->translation();
    }
  }
  for (Side side : {Side::Left, Side::Right}) {
    const bool cuff = changedSource(static_cast<Source>(siteIndex(cuffOf(side))));
    const bool glove = changedSource(side == Side::Left ? Source::LeftGlove : Source::RightGlove);
    std::optional<Pose3>& forearm = forearm_[sideIndex(side)];
    if (cuff) forearm = segmentFromBird(cuffOf(side));
    if (cuff || glove) solveHand(side, forearm);
    if ((neck || cuff) && torso_ && forearm) solveArm(side, *torso_, *forearm);
  }
  const bool headBird = changedSource(Source::HeadBand);
  if (headBird) head_ = segmentFromBird(Site::HeadBand);
  if ((neck || headBird) && torso_ && head_) solveHead(*torso_, *head_);
  if (changedSource(Source::Eye) && eye_) {
    frame_.angle(Dof::EyeAzimuth) = eye_->azimuthDeg;
    frame_.angle(Dof::EyeElevation) = eye_->elevationDeg;
  }
  if (neck && torso_) frame_.torsoEulerDeg = torsoEulerDeg(torso_->linear());
  frame_.positionCm = pose_.pointCm;
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    frame_.axes[s].normal = pose_.T_W_Seg[s].linear().col(0);
    frame_.axes[s].approach = pose_.T_W_Seg[s].linear().col(2);
  }
  frame_.sequence = counters_.updates;
  frame_.updatedAt = now;
  markParts(cycle);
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

void BodyModel::markParts(bool cycle) {
  auto mark = [&](Part part) {
    bool fresh = true;
    bool reported = true;
    Instant oldest = Instant::max();
    for (Source src : partSources(part)) {
      const std::size_t d = index(src);
      // A cycle marks what gave nothing since the previous one; on sample
      // only what never delivered (the device layer judges by time).
      fresh = fresh && (present_ & maskOf(src)) && (cycle ? fresh_[d] : delivered_[d]);
      if (span_[d])
        oldest = std::min(oldest, span_[d]->oldest);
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
  for (std::size_t p = 0; p < kPartCount; ++p) mark(static_cast<Part>(p));
  for (std::size_t k = 0; k < kSourceCount; ++k) {
    if (!span_[k]) continue;
    frame_.newestSampleAt[k] = span_[k]->newest;
    frame_.newestArrivedAt[k] = span_[k]->newestArrived;
  }
}

}  // namespace director::body
