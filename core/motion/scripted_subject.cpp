// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements scripted_subject.hpp: The emulated subject.
#include "core/motion/scripted_subject.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace director::motion {
namespace {

using body::Vec3;

// Device numbers for the noise streams.
constexpr std::uint64_t kBirdStream = 0x100;
constexpr std::uint64_t kGloveStream = 0x200;
constexpr std::uint64_t kEyeStream = 0x300;
constexpr std::uint64_t kBlinkStream = 0x400;

// A generator for one (seed, device, key) triple.
Rng streamFor(std::uint64_t seed, std::uint64_t device, std::int64_t key) {
  std::uint64_t x = seed;
  x ^= (device + 1) * 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 31)) * 0xBF58476D1CE4E5B9ULL;
  x ^= static_cast<std::uint64_t>(key) * 0x94D049BB133111EBULL;
  return Rng(x);
}

Vec3 randomUnit(Rng& rng) {
  Vec3 v(rng.normal(), rng.normal(), rng.normal());
  const double n = v.norm();
  return n > 1e-12 ? Vec3(v / n) : Vec3::UnitX();
}

}  // namespace

ScriptedSubject::ScriptedSubject(body::Rig rig, body::SubjectCalibration subject,
                                 MotionScript script, Instant start)
    : model_(std::move(rig), std::move(subject)), script_(std::move(script)), start_(start) {}

ScriptedSubject ScriptedSubject::nominal(const body::Rig& rig, MotionScript script, Instant start) {
  const double stature = script.statureCm.value_or(175.0);
  return ScriptedSubject(rig, body::SubjectCalibration::nominal(rig, stature), std::move(script),
                         start);
}

const ScriptedSubject::Evaluated& ScriptedSubject::evaluated(Instant t) const {
  if (!cache_ || cache_->at != t) {
    Evaluated e;
    e.at = t;
    e.posture = script_.at(seconds(t));
    if (!script_.torsoAbsolute) e.posture.torsoPositionCm += model_.rig().standingCm;
    e.pose = model_.pose(e.posture);
    cache_ = std::move(e);
  }
  return *cache_;
}

Posture ScriptedSubject::postureAt(Instant t) const {
  return evaluated(t).posture;
}

std::optional<BirdSample> ScriptedSubject::bird(int unit, Instant t) const {
  const body::BirdBinding* binding = model_.rig().birdUnit(unit);
  if (!binding) return std::nullopt;
  std::optional<BirdSample> s = model_.bird(*binding, evaluated(t).pose, t);
  if (!noise_ || !script_.hasNoise) return s;
  const BirdNoise& n = script_.noise.bird;
  Rng rng = streamFor(script_.noise.seed, kBirdStream + static_cast<std::uint64_t>(unit),
                      t.time_since_epoch().count());
  Vec3 dp(rng.normal(), rng.normal(), rng.normal());
  dp *= n.positionSigmaCm;
  if (n.spikeProbability > 0 && rng.chance(n.spikeProbability)) dp += n.spikeCm * randomUnit(rng);
  s->position += dp / body::kCmPerInch;
  if (n.angleSigmaDeg > 0) {
    const Vec3 w = Vec3(rng.normal(), rng.normal(), rng.normal()) * body::degToRad(n.angleSigmaDeg);
    if (w.norm() > 0)
      s->R_X_S = s->R_X_S * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  }
  return s;
}

std::optional<GloveSample> ScriptedSubject::glove(Side side, Instant t) const {
  const Posture& posture = evaluated(t).posture;
  if (!noise_ || !script_.hasNoise) return model_.glove(side, posture, t);
  const body::GloveBinding* g = model_.rig().glove(side);
  if (!g) return std::nullopt;
  const GloveNoise& n = script_.noise.glove;
  const auto exact = model_.gloveExact(side, posture);
  Rng rng = streamFor(script_.noise.seed, kGloveStream + static_cast<std::uint64_t>(side),
                      t.time_since_epoch().count());
  GloveSample s;
  s.count = static_cast<std::uint8_t>(model_.subject().glove(side).sensors);
  for (std::size_t i = 0; i < s.count; ++i) {
    double raw = exact[i] + n.sigmaRaw * rng.normal();
    if (n.spikeProbability > 0 && rng.chance(n.spikeProbability))
      raw += rng.chance(0.5) ? n.spikeRaw : -n.spikeRaw;
    s.raw[i] = static_cast<std::uint8_t>(std::clamp(std::lround(raw),
                                                    static_cast<long>(body::kGloveRawMin),
                                                    static_cast<long>(body::kGloveRawMax)));
  }
  s.measuredAt = t;
  return s;
}

bool ScriptedSubject::eyeOpen(Instant t) const {
  const double sec = seconds(t);
  if (!script_.eyeOpen(sec)) return false;
  if (!noise_ || !script_.hasNoise) return true;
  const EyeNoise& n = script_.noise.eye;
  if (n.blinkRateHz <= 0) return true;
  // A Poisson process, generated per one-second slot so that any instant
  // can be asked about: a blink starting in this slot or the previous ones
  // (a blink is shorter than 5 s) may cover t.
  const auto slot = static_cast<std::int64_t>(std::floor(sec));
  const auto reach = static_cast<std::int64_t>(std::ceil(n.blinkSeconds));
  for (std::int64_t k = slot - reach; k <= slot; ++k) {
    Rng rng = streamFor(script_.noise.seed, kBlinkStream, k);
    double at = static_cast<double>(k);
    for (;;) {
      at += -std::log(1.0 - rng.uniform01()) / n.blinkRateHz;
      if (at >= static_cast<double>(k + 1)) break;
      if (sec >= at && sec < at + n.blinkSeconds) return false;
    }
  }
  return true;
}

std::optional<EyeSample> ScriptedSubject::eye(Instant t) const {
  auto s = model_.eye(evaluated(t).posture, t, eyeOpen(t));
  if (!s || !s->tracking || !noise_ || !script_.hasNoise) return s;
  const double sigma = script_.noise.eye.sigmaPx;
  Rng rng = streamFor(script_.noise.seed, kEyeStream, t.time_since_epoch().count());
  s->pupilH += sigma * rng.normal();
  s->pupilV += sigma * rng.normal();
  s->crH += sigma * rng.normal();
  s->crV += sigma * rng.normal();
  return s;
}

}  // namespace director::motion
