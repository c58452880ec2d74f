// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements synthetic.hpp: Synthetic body-frame streams with known gestures.
#include "core/segment/synthetic.hpp"

#include <cmath>
#include <numbers>

#include "core/random.hpp"

namespace director::segment {
namespace {

using body::Dof;
constexpr double kPi = std::numbers::pi;

void setBoth(body::BodyFrame& f, Dof left, double deg) {
  f.angle(left) = deg;
  f.angleDeg[body::index(left) + body::kSideStride] = deg;
}

Eigen::Vector3d direction(double deg) {
  // Planar arm in the sagittal plane of its shoulder: 0° hangs down (−Z),
  const double r = deg * kPi / 180.0;
  return {std::sin(r), 0.0, -std::cos(r)};
}

void placeArms(body::BodyFrame& f) {
  for (int s = 0; s < 2; ++s) {
    const std::size_t o = s == 0 ? 0 : body::kSideStride;
    const double y = s == 0 ? 20.0 : -20.0;
    const Eigen::Vector3d shoulder(0.0, y, 140.0);
    const double e = f.angleDeg[body::index(Dof::LeftShoulderElevation) + o];
    const double flex = f.angleDeg[body::index(Dof::LeftElbowFlex) + o];
    const double pitch = f.angleDeg[body::index(Dof::LeftWristPitch) + o];
    const Eigen::Vector3d elbow = shoulder + 30.0 * direction(e);
    const Eigen::Vector3d wrist = elbow + 27.0 * direction(e + flex);
    const Eigen::Vector3d palm = wrist + 9.0 * direction(e + flex + pitch);  // mid-hand
    const std::size_t p = s == 0 ? 0 : 4;
    f.positionCm[body::index(body::Point::LeftShoulder) + p] = shoulder;
    f.positionCm[body::index(body::Point::LeftElbow) + p] = elbow;
    f.positionCm[body::index(body::Point::LeftWrist) + p] = wrist;
    f.positionCm[body::index(body::Point::LeftPalm) + p] = palm;
  }
  f.position(body::Point::TorsoCenter) = {0.0, 0.0, 110.0};
  f.position(body::Point::HeadCrown) = {0.0, 0.0, 175.0};
  f.position(body::Point::EyeCenter) = {8.0, -3.0, 163.0};
}

}  // namespace

body::BodyFrame restFrame() {
  body::BodyFrame f;
  setBoth(f, Dof::LeftShoulderElevation, 10.0);
  setBoth(f, Dof::LeftShoulderAbduction, 10.0);
  setBoth(f, Dof::LeftElbowFlex, 20.0);
  setBoth(f, Dof::LeftPalmArch, 10.0);
  setBoth(f, Dof::LeftThumbMcp, 20.0);
  setBoth(f, Dof::LeftThumbIp, 10.0);
  for (int i = 0; i < 8; ++i) {
    setBoth(f, static_cast<Dof>(body::index(Dof::LeftForeMcp) + i), 20.0);
  }
  for (int i = 0; i < 4; ++i) {
    setBoth(f, static_cast<Dof>(body::index(Dof::LeftThumbForeAbduction) + i), 10.0);
  }
  placeArms(f);
  return f;
}

std::vector<body::BodyFrame> synthesise(const SyntheticStream& stream) {
  std::vector<body::BodyFrame> frames;
  const auto count = static_cast<std::int64_t>(toSeconds(stream.length) * stream.rateHz);
  frames.reserve(static_cast<std::size_t>(count));
  const body::BodyFrame rest = restFrame();
  Rng rng(stream.seed);
  const auto periodNs = static_cast<std::int64_t>(std::llround(1e9 * 1000.0));
  const auto milliHz = static_cast<std::int64_t>(std::llround(stream.rateHz * 1000.0));
  for (std::int64_t k = 0; k < count; ++k) {
    body::BodyFrame f = rest;
    f.sequence = static_cast<std::uint64_t>(k + 1);
    f.updatedAt = nthTick(stream.start, k, periodNs, milliHz);
    const double t = toSeconds(f.updatedAt - stream.start);
    for (const auto& g : stream.gestures) {
      const double u = toSeconds(f.updatedAt - g.start);
      if (u < 0.0 || u >= toSeconds(g.length)) continue;
      const double delta = g.amplitudeDeg * (1.0 - std::cos(2.0 * kPi * g.frequencyHz * u));
      for (int s = 0; s < 2; ++s) {
        if ((s == 0 && !g.left) || (s == 1 && !g.right)) continue;
        const std::size_t o = s == 0 ? 0 : body::kSideStride;
        if (const auto dof = pairDof(g.pair, s == 0 ? Side::Left : Side::Right)) {
          f.angleDeg[body::index(*dof)] += delta;
        } else {
          for (int i = 0; i < 8; ++i) f.angleDeg[body::index(Dof::LeftForeMcp) + o + i] += delta;
        }
      }
    }
    const double breath = stream.breathingDeg * std::sin(2.0 * kPi * 0.25 * t);
    f.angle(Dof::LeftShoulderElevation) += breath;
    f.angle(Dof::RightShoulderElevation) += breath;
    for (auto& a : f.angleDeg) a += stream.noiseDeg * rng.normal();
    placeArms(f);
    for (const auto& b : stream.bounces) {
      const double u = toSeconds(f.updatedAt - b.start);
      if (u < 0.0 || u >= toSeconds(b.length)) continue;
      const double dz = b.amplitudeCm * (1.0 - std::cos(2.0 * kPi * b.frequencyHz * u));
      for (auto& p : f.positionCm) p.z() += dz;
    }
    frames.push_back(f);
  }
  return frames;
}

double steadyEnergy(const SyntheticGesture& g, double inertia, double spanSeconds,
                    double unitDegPerS) {
  const double x = g.frequencyHz * spanSeconds;
  const double sinc = x == 0.0 ? 1.0 : std::sin(kPi * x) / (kPi * x);
  const double omega = 2.0 * kPi * g.frequencyHz * g.amplitudeDeg * sinc / unitDegPerS;
  const double sides = (g.left ? 1.0 : 0.0) + (g.right ? 1.0 : 0.0);
  return sides * 0.5 * inertia * omega * omega / 2.0;
}

}  // namespace director::segment
