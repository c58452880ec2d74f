// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements calibration_procedures.hpp: The three calibration procedures of thesis 3.2.2
///        e — gloves, body, eye — as plans (timed steps with the posture each asks for) and
///        calibrators (timestamped samples in, a calibration out).
#include "core/body/calibration_procedures.hpp"

#include <algorithm>
#include <cmath>

#include "core/body/kinematics.hpp"
#include "core/body/text.hpp"

namespace director::body {
namespace {

using D = Dof;

std::vector<std::pair<Dof, double>> fingers(double mcp, double pip) {
  return {{D::LeftForeMcp, mcp},   {D::LeftMiddleMcp, mcp}, {D::LeftRingMcp, mcp},
          {D::LeftPinkieMcp, mcp}, {D::LeftForePip, pip},   {D::LeftMiddlePip, pip},
          {D::LeftRingPip, pip},   {D::LeftPinkiePip, pip}};
}

std::vector<std::pair<Dof, double>> spread(double deg) {
  return {{D::LeftThumbForeAbduction, deg},
          {D::LeftForeMiddleAbduction, deg},
          {D::LeftMiddleRingAbduction, deg},
          {D::LeftRingPinkieAbduction, deg}};
}

std::vector<std::pair<Dof, double>> join(
    std::initializer_list<std::vector<std::pair<Dof, double>>> parts) {
  std::vector<std::pair<Dof, double>> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

}  // namespace

Duration CalibrationPlan::stepStart(std::size_t i) const {
  Duration t{};
  for (std::size_t k = 0; k < i && k < steps.size(); ++k) t += steps[k].settle + steps[k].hold;
  return t;
}

Duration CalibrationPlan::total() const {
  return stepStart(steps.size());
}

std::optional<std::size_t> CalibrationPlan::holdingAt(Duration sinceStart) const {
  Duration t{};
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Duration holdStart = t + steps[k].settle;
    const Duration end = holdStart + steps[k].hold;
    if (sinceStart >= holdStart && sinceStart < end) return k;
    t = end;
  }
  return std::nullopt;
}

std::array<double, kDofCount> CalibrationPlan::stepAngles(std::size_t i) const {
  std::array<double, kDofCount> a{};
  for (const auto& [dof, value] : steps[i].pose) {
    a[index(dof)] = value;
    if (index(dof) < kSideStride) a[index(dof) + kSideStride] = value;
  }
  return a;
}

CalibrationPlan bodyCalibrationPlan() {
  CalibrationPlan plan;
  plan.name = "body";
  plan.steps.push_back(
      {"standing",
       "Stand upright facing the screen, away from the transmitter, shoulders square to the "
       "screen, arms relaxed at your sides, head level, looking straight ahead.",
       1000ms,
       1000ms,
       {}});
  plan.steps.push_back(
      {"t-pose",
       "Raise both arms straight out to the sides at shoulder height, palms down, and hold.",
       2000ms,
       1000ms,
       {{D::LeftShoulderElevation, 90.0}, {D::LeftShoulderAbduction, 90.0}}});
  return plan;
}

CalibrationPlan gloveCalibrationPlan() {
  CalibrationPlan plan;
  plan.name = "gloves";
  auto step = [&](std::string name, std::string instruction,
                  std::vector<std::pair<Dof, double>> pose) {
    plan.steps.push_back({std::move(name), std::move(instruction), 1000ms, 800ms, std::move(pose)});
  };
  step("flat", "Hold both hands flat, fingers together and straight, wrists straight.", {});
  step("fist", "Make a fist, thumb resting over the fingers.",
       join({fingers(90, 90),
             {{D::LeftThumbMcp, 45}, {D::LeftThumbIp, 45}, {D::LeftPalmArch, 30}}}));
  step("spread", "Flat hands, spread the fingers and thumb as wide as you can.", spread(30));
  step("hook", "Bend only the middle finger joints (a hook); bend the thumb's tip joint.",
       join({fingers(0, 90), {{D::LeftThumbIp, 90}}}));
  step("table-top",
       "Bend only the knuckles, fingers straight (a table top); thumb bent at its base.",
       join({fingers(90, 0), {{D::LeftThumbMcp, 90}}}));
  step("thumb-across", "Flat fingers; fold the thumb fully across the palm and cup the palm.",
       {{D::LeftThumbMcp, 90}, {D::LeftThumbIp, 90}, {D::LeftPalmArch, 90}});
  step("wrist-up", "Flat hands; bend the wrists back, hands up, as far as is comfortable.",
       {{D::LeftWristPitch, 70}});
  step("wrist-down", "Flat hands; bend the wrists down as far as is comfortable.",
       {{D::LeftWristPitch, -80}});
  step("wrist-out", "Turn the hands toward the little finger; cup the palm; half spread.",
       join({spread(15), {{D::LeftWristYaw, 30}, {D::LeftPalmArch, 60}}}));
  step("wrist-in", "Turn the hands toward the thumb; fingers half bent.",
       join({fingers(45, 45), {{D::LeftWristYaw, -20}}}));
  return plan;
}

CalibrationPlan eyeCalibrationPlan(const std::array<Vec2, 9>& targets) {
  CalibrationPlan plan;
  plan.name = "eye";
  for (std::size_t j = 0; j < 9; ++j) {
    const Vec2 t = targets[j];
    plan.steps.push_back(
        {"point " + std::to_string(j),
         text::printf("Keep your head still and look at point %zu (azimuth %g, elevation %g).", j,
                      t.x(), t.y()),
         500ms,
         800ms,
         {{D::EyeAzimuth, t.x()}, {D::EyeElevation, t.y()}}});
  }
  return plan;
}

// --- Gloves ------------------------------------------------------------

GloveCalibrator::GloveCalibrator(Side side, int sensors, Instant start, CalibrationPlan plan)
    : side_(side),
      sensors_(sensors),
      start_(start),
      plan_(std::move(plan)),
      accumulated_(plan_.steps.size()) {}

void GloveCalibrator::add(const GloveSample& sample) {
  if (sample.count != sensors_) {
    ++mismatched_;
    return;
  }
  const auto step = plan_.holdingAt(sample.measuredAt - start_);
  if (!step) return;
  Accumulated& a = accumulated_[*step];
  for (int i = 0; i < sensors_; ++i)
    a.sum[static_cast<std::size_t>(i)] += sample.raw[static_cast<std::size_t>(i)];
  ++a.count;
}

Status GloveCalibrator::finish(const GloveCalibration& base, GloveCalibration* out) const {
  const std::string glove = std::string(sideName(side_)) + " glove";
  if (mismatched_ > 0 &&
      std::all_of(accumulated_.begin(), accumulated_.end(), [](auto& a) { return a.count == 0; })) {
    return {Errc::InvalidArgument,
            text::printf("%s calibration: the glove sends records of another size than %d sensors",
                         glove.c_str(), sensors_)};
  }
  for (std::size_t k = 0; k < plan_.steps.size(); ++k) {
    if (accumulated_[k].count == 0) {
      return {Errc::Timeout,
              text::printf("%s calibration: no samples during pose '%s': is the glove streaming?",
                           glove.c_str(), plan_.steps[k].name.c_str())};
    }
  }
  const auto sensors = gloveSensors(sensors_);
  GloveCalibration cal = base;
  cal.sensors = sensors_;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    // Fit raw = offset + angle / gain over the poses (the angles are what
    // the poses ask for; the raw means what the sensor read).
    double n = 0, sa = 0, sr = 0, saa = 0, sar = 0;
    double rawMin = 1e9, rawMax = -1e9;
    for (std::size_t k = 0; k < plan_.steps.size(); ++k) {
      const double angle = sensorAngleDeg(sensors[i], side_, plan_.stepAngles(k));
      const double raw = accumulated_[k].sum[i] / static_cast<double>(accumulated_[k].count);
      n += 1;
      sa += angle;
      sr += raw;
      saa += angle * angle;
      sar += angle * raw;
      rawMin = std::min(rawMin, raw);
      rawMax = std::max(rawMax, raw);
    }
    const double varA = saa - sa * sa / n;
    if (sensors[i].kind == GloveSensorKind::Unmodelled || varA <= 0.0) {
      cal.sensor[i].offset = sr / n;  // no joint to fit against: keep the gain
      residual_[i] = 0.0;
      continue;
    }
    if (rawMax - rawMin < kMinRawSpan) {
      return {
          Errc::InvalidArgument,
          text::printf(
              "%s calibration: sensor %s moved only %.1f counts over the ten poses (at least %.0f "
              "needed): is the glove on and the sensor working?",
              glove.c_str(), std::string(sensors[i].name).c_str(), rawMax - rawMin, kMinRawSpan)};
    }
    const double slope = (sar - sa * sr / n) / varA;  // counts per degree
    const double intercept = (sr - slope * sa) / n;
    cal.sensor[i].offset = intercept;
    cal.sensor[i].gainDegPerCount = 1.0 / slope;
    double sq = 0;
    for (std::size_t k = 0; k < plan_.steps.size(); ++k) {
      const double angle = sensorAngleDeg(sensors[i], side_, plan_.stepAngles(k));
      const double raw = accumulated_[k].sum[i] / static_cast<double>(accumulated_[k].count);
      const double e = angleFromRaw(raw, cal.sensor[i]) - angle;
      sq += e * e;
    }
    residual_[i] = std::sqrt(sq / n);
    if (residual_[i] > kMaxResidualDeg) {
      return {
          Errc::InvalidArgument,
          text::printf(
              "%s calibration: sensor %s does not follow the poses (r.m.s. error %.1f deg): repeat "
              "the calibration, holding each pose",
              glove.c_str(), std::string(sensors[i].name).c_str(), residual_[i])};
    }
  }
  *out = cal;
  return Status::ok();
}

// --- Body --------------------------------------------------------------

BodyCalibrator::BodyCalibrator(Rig rig, Instant start, CalibrationPlan plan)
    : rig_(std::move(rig)), start_(start), plan_(std::move(plan)), filters_(plan_.steps.size()) {}

void BodyCalibrator::addBird(int unit, const BirdSample& sample) {
  const BirdBinding* b = rig_.birdUnit(unit);
  if (!b) return;
  const auto step = plan_.holdingAt(sample.measuredAt - start_);
  if (!step) return;
  filters_[*step][static_cast<std::size_t>(b->site)].add(sample);
}

Status BodyCalibrator::finish(const SubjectCalibration& base, SubjectCalibration* out) const {
  // The mean pose of every bird in every step.
  std::vector<std::array<std::optional<FilteredBird>, kSiteCount>> mean(plan_.steps.size());
  for (std::size_t k = 0; k < plan_.steps.size(); ++k) {
    for (const BirdBinding& b : rig_.birds) {
      auto filter =
          filters_[k][static_cast<std::size_t>(b.site)];  // a copy: finish() stays repeatable
      mean[k][static_cast<std::size_t>(b.site)] = filter.take();
      if (!mean[k][static_cast<std::size_t>(b.site)]) {
        return {Errc::Timeout,
                text::printf("body calibration: no samples from bird %d (%s) during '%s'", b.unit,
                             std::string(siteName(b.site)).c_str(), plan_.steps[k].name.c_str())};
      }
    }
  }
  const Pose3 T_W_X = rig_.transmitter.T_W_X();
  auto sensorInWorld = [&](std::size_t step, Site site) {
    const FilteredBird& f = *mean[step][static_cast<std::size_t>(site)];
    return T_W_X * makePose(f.R_X_S, f.positionCm);
  };
  // Which step aligns which site: the trunk and head in the standing pose
  // (the first step), the cuffs in the T-pose (the last).
  const std::size_t standing = 0;
  const std::size_t tpose = plan_.steps.size() - 1;
  auto expected = [&](std::size_t step) {
    Posture p;
    p.angleDeg = plan_.stepAngles(step);
    return forwardKinematics(p, base.body);  // only the rotations are used
  };
  const BodyPose standPose = expected(standing);
  const BodyPose tPose = expected(tpose);

  SubjectCalibration c = base;
  for (const BirdBinding& b : rig_.birds) {
    const bool cuff = b.site == Site::LeftCuff || b.site == Site::RightCuff;
    const std::size_t step = cuff ? tpose : standing;
    const Mat3 R_W_Seg = (cuff ? tPose : standPose).segment(siteSegment(b.site)).linear();
    c.mount(b.site).R_Seg_S = R_W_Seg.transpose() * sensorInWorld(step, b.site).linear();
  }

  // Arm span between the wrists in the T-pose.
  if (!rig_.birdAt(Site::LeftCuff) || !rig_.birdAt(Site::RightCuff)) {
    span_ = 0.0;
    *out = c;
    return Status::ok();  // no cuff birds: only the alignment could be done
  }
  std::array<Vec3, 2> wrist;
  for (Side side : {Side::Left, Side::Right}) {
    const Site site = cuffOf(side);
    const Pose3 T_W_S = sensorInWorld(tpose, site);
    const Mat3 R_W_FA = T_W_S.linear() * c.mount(site).R_Seg_S.transpose();
    wrist[static_cast<std::size_t>(side)] = T_W_S.translation() - R_W_FA * c.mount(site).offsetCm;
  }
  const Vec3 across = wrist[0] - wrist[1];
  span_ = across.norm();
  // A T-pose has the wrists level and across the torso (the standing trunk
  // frame is the world's, as just calibrated).
  const double tilt =
      radToDeg(std::asin(std::min(1.0, std::abs(across.z()) / std::max(span_, 1e-9))));
  if (tilt > 15.0) {
    return {Errc::InvalidArgument, text::printf("body calibration: in the T-pose one wrist is %.0f "
                                                "cm higher than the other (%.0f deg): "
                                                "hold both arms level at shoulder height",
                                                std::abs(across.z()), tilt)};
  }
  const double stature = span_ / BodyDimensions::wristSpanPerStature();
  if (stature < kMinStatureCm || stature > kMaxStatureCm) {
    return {Errc::InvalidArgument, text::printf("body calibration: the wrists were %.1f cm apart "
                                                "in the T-pose, which means a stature of "
                                                "%.0f cm: hold both arms straight out to the sides",
                                                span_, stature)};
  }
  c.body = BodyDimensions::fromStature(stature);
  *out = c;
  return Status::ok();
}

// --- Eye ---------------------------------------------------------------

EyeCalibrator::EyeCalibrator(Instant start, CalibrationPlan plan, std::array<Vec2, 9> targets)
    : start_(start), plan_(std::move(plan)), targets_(targets), samples_(plan_.steps.size()) {}

void EyeCalibrator::add(const EyeSample& sample) {
  if (!sample.tracking) return;
  const auto step = plan_.holdingAt(sample.measuredAt - start_);
  if (!step) return;
  samples_[*step].push_back(sample.pupilMinusCr());
}

Status EyeCalibrator::finish(EyeCalibration* out) const {
  if (plan_.steps.size() != 9) {
    return {Errc::InvalidArgument, "eye calibration: the plan must have nine fixations"};
  }
  EyeCalibration cal;
  cal.targetDeg = targets_;
  for (std::size_t j = 0; j < 9; ++j) {
    const auto& s = samples_[j];
    if (s.size() < kMinSamples) {
      return {
          Errc::Timeout,
          text::printf("eye calibration: point %zu has %zu valid samples (at least %zu needed): "
                       "re-take it without blinking",
                       j, s.size(), kMinSamples)};
    }
    std::vector<double> h, v;
    for (const Vec2& r : s) {
      h.push_back(r.x());
      v.push_back(r.y());
    }
    const Vec2 m(median(h), median(v));
    std::vector<double> dev;
    for (const Vec2& r : s) dev.push_back((r - m).norm());
    const double spread = median(dev);
    if (spread > kMaxSpreadPx) {
      return {Errc::InvalidArgument,
              text::printf("eye calibration: the eye did not hold still on point %zu (spread "
                           "%.1f px, at most %.1f): re-take it",
                           j, spread, kMaxSpreadPx)};
    }
    cal.rawPx[j] = m;
  }
  EyeMap map;
  if (Status s = EyeMap::build(cal, &map); !s) return s;
  *out = cal;
  return Status::ok();
}

}  // namespace director::body
