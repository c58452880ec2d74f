// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements segmenter.hpp: The gesture segmenter of thesis 3.4.2 and 4.2.1.
#include "core/segment/segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace director::segment {
namespace {

constexpr std::size_t kMaxHistory = 4096;  // bounds a channel's window at absurd rates
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// The landmark of a pair's distal segment for the position model
/// (§3.4.2: "the velocity is determined from the displacement of a
/// reference landmark"): the elbow point moves with the upper arm, the
/// wrist with the forearm, the palm with the hand.
std::optional<body::Point> landmark(JointPair pair, Side side) {
  const bool left = side == Side::Left;
  switch (pair) {
    case JointPair::Shoulder:
      return left ? body::Point::LeftElbow : body::Point::RightElbow;
    case JointPair::Elbow:
      return left ? body::Point::LeftWrist : body::Point::RightWrist;
    case JointPair::Wrist:
      return left ? body::Point::LeftPalm : body::Point::RightPalm;
    case JointPair::Finger:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

double defaultThreshold(AttentionModel model) {
  switch (model) {
    case AttentionModel::KineticEnergy:
      return 20.0;  // §3.4.2 "cutoff power was 20 units"
    case AttentionModel::Momentum:
      return 6.0;
    case AttentionModel::Power:
      return 200.0;
    case AttentionModel::PositionKineticEnergy:
      return 10.0;
  }
  return 20.0;
}

double SegmenterConfig::thresholdValue() const {
  return threshold ? *threshold : defaultThreshold(model);
}

Duration SegmenterConfig::minSegmentValue() const {
  return minSegment ? *minSegment : fromSeconds(1.0 / cutoffHz);
}

std::vector<double> Segment::seriesDeg(JointPair p, Side side) const {
  std::vector<double> out;
  out.reserve(angleDeg.size());
  body::BodyFrame frame;
  for (const auto& angles : angleDeg) {
    frame.angleDeg = angles;
    out.push_back(pairAngleDeg(frame, p, side));
  }
  return out;
}

std::vector<double> Segment::seriesDeg(body::Dof dof) const {
  std::vector<double> out;
  out.reserve(angleDeg.size());
  for (const auto& angles : angleDeg) out.push_back(angles[body::index(dof)]);
  return out;
}

Segment::Uniform Segment::uniform(const std::vector<double>& raw) const {
  Uniform out;
  if (size() < 2 || raw.size() != size()) return out;
  const double span = toSeconds(sampleAt.back() - sampleAt.front());
  if (span <= 0.0) return out;
  out.rateHz = static_cast<double>(size() - 1) / span;
  out.samples.reserve(size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    const Instant t = sampleAt.front() + fromSeconds(static_cast<double>(i) / out.rateHz);
    while (j + 2 < size() && sampleAt[j + 1] <= t) ++j;
    const double a =
        std::clamp(toSeconds(t - sampleAt[j]) / toSeconds(sampleAt[j + 1] - sampleAt[j]), 0.0, 1.0);
    out.samples.push_back(raw[j] + a * (raw[j + 1] - raw[j]));
  }
  return out;
}

Segmenter::Segmenter(SegmenterConfig config)
    : config_(config), threshold_(config.thresholdValue()), minSegment_(config.minSegmentValue()) {
  for (auto& pair : channels_) {
    for (auto& channel : pair) channel.filter = LowPass(config_.cutoffHz);
  }
}

double Segmenter::channelValue(Channel& channel, const History& now) {
  auto& h = channel.history;
  // Keep the latest sample at or before now − span as the reference.
  const Instant horizon = now.at - config_.velocitySpan;
  while (h.size() >= 2 && h[1].at <= horizon) h.pop_front();
  if (h.size() >= kMaxHistory) h.pop_front();
  if (h.empty()) return 0.0;
  const History& ref = h.front();
  const double dt = toSeconds(now.at - ref.at);
  return dt > 0.0 ? dt : 0.0;
}

const EnergySample& Segmenter::push(const body::BodyFrame& frame) {
  ++seen_;
  const Instant at = frame.updatedAt;
  if (lastAt_ && at <= *lastAt_) {
    ++ignored_;
    return last_;
  }
  const Duration dt = lastAt_ ? at - *lastAt_ : Duration::zero();
  lastAt_ = at;

  EnergySample sample;
  sample.at = at;
  for (std::size_t p = 0; p < kJointPairCount; ++p) {
    const auto pair = static_cast<JointPair>(p);
    for (std::size_t s = 0; s < 2; ++s) {
      const auto side = static_cast<Side>(s);
      Channel& channel = channels_[p][s];
      double value = 0.0;
      if (frame.stale & body::maskOf(pairPart(pair, side))) {
        channel.history.clear();  // §3.2.2 f: no fresh data; restart the window
      } else {
        History now{at, pairAngleDeg(frame, pair, side)};
        const auto point = landmark(pair, side);
        if (point) now.position = frame.position(*point);
        const double span = channelValue(channel, now);
        if (span > 0.0) {
          const History& ref = channel.history.front();
          const double omegaDegS = (now.angle - ref.angle) / span;
          const double omega = omegaDegS / config_.velocityUnitDegPerS;
          const double kinetic = 0.5 * config_.inertia[p] * omega * omega;  // ½·m·d²·θ̇²
          now.energy = kinetic;
          switch (config_.model) {
            case AttentionModel::KineticEnergy:
              value = kinetic;
              break;
            case AttentionModel::Momentum:
              // m·v = m·d·|θ̇| = sqrt(m · m·d²)·|θ̇|
              value = std::sqrt(config_.mass[p] * config_.inertia[p]) * std::abs(omega);
              break;
            case AttentionModel::Power:
              value = std::abs(kinetic - ref.energy) / span;
              break;
            case AttentionModel::PositionKineticEnergy: {
              const double speedCmS =
                  point ? (now.position - ref.position).norm() / span
                        : config_.fingerLengthCm * std::abs(omegaDegS) * kRadPerDeg;
              const double v = speedCmS / config_.velocityUnitCmPerS;
              value = 0.5 * config_.mass[p] * v * v;
              break;
            }
          }
        }
        channel.history.push_back(now);
      }
      sample.channelRaw[p][s] = value;
      sample.channelFiltered[p][s] = channel.filter.step(value, dt);
    }
    sample.raw[p] = sample.channelRaw[p][0] + sample.channelRaw[p][1];
    sample.filtered[p] = sample.channelFiltered[p][0] + sample.channelFiltered[p][1];
    if (sample.filtered[p] > sample.filtered[static_cast<std::size_t>(sample.loudest)]) {
      sample.loudest = pair;
    }
  }
  last_ = sample;

  // §4.2.1: threshold the streams; open, extend, close.
  if (open_ && at - open_->start >= config_.maxSegment) close(at, /*truncated=*/true);
  if (open_) {
    if (sample.filtered[static_cast<std::size_t>(open_->pair)] > threshold_) {
      record(frame, dt);
    } else {
      close(at, /*truncated=*/false);
    }
  }
  if (!open_ && sample.filtered[static_cast<std::size_t>(sample.loudest)] > threshold_) {
    open(sample.loudest, frame);
  }
  return last_;
}

void Segmenter::open(JointPair pair, const body::BodyFrame& frame) {
  Segment segment;
  segment.id = nextId_++;
  segment.pair = pair;
  segment.model = config_.model;
  segment.start = frame.updatedAt;
  segment.end = frame.updatedAt;
  segment.threshold = threshold_;
  open_ = std::move(segment);
  record(frame, Duration::zero());
  if (listener_.opened) listener_.opened(pair, frame.updatedAt);
}

void Segmenter::record(const body::BodyFrame& frame, Duration dt) {
  Segment& s = *open_;
  s.sampleAt.push_back(frame.updatedAt);
  s.angleDeg.push_back(frame.angleDeg);
  const double seconds = toSeconds(dt);
  for (std::size_t p = 0; p < kJointPairCount; ++p)
    s.energyIntegral[p] += last_.filtered[p] * seconds;
  s.peakEnergy = std::max(s.peakEnergy, last_.filtered[static_cast<std::size_t>(s.pair)]);
}

void Segmenter::close(Instant at, bool truncated) {
  Segment segment = std::move(*open_);
  open_.reset();
  segment.end = at;
  segment.truncated = truncated;
  // §4.2.1: "If the length of a captured segment exceeds the filter
  // cut-off period (three seconds) then it is moved to the seg file".
  if (segment.length() > minSegment_) {
    if (listener_.kept) listener_.kept(segment);
  } else if (listener_.discarded) {
    listener_.discarded(segment);
  }
}

void Segmenter::flush(Instant at) {
  if (open_) close(std::max(at, open_->start), /*truncated=*/false);
}

std::optional<JointPair> Segmenter::openPair() const {
  return open_ ? std::optional<JointPair>(open_->pair) : std::nullopt;
}

std::optional<Instant> Segmenter::openSince() const {
  return open_ ? std::optional<Instant>(open_->start) : std::nullopt;
}

std::vector<Segment> segmentRecording(std::span<const body::BodyFrame> frames,
                                      const SegmenterConfig& config,
                                      std::vector<Segment>* discarded) {
  std::vector<Segment> kept;
  Segmenter segmenter(config);
  segmenter.setListener({.opened = {},
                         .kept = [&](const Segment& s) { kept.push_back(s); },
                         .discarded =
                             [&](const Segment& s) {
                               if (discarded) discarded->push_back(s);
                             }});
  for (const auto& frame : frames) segmenter.push(frame);
  if (!frames.empty()) segmenter.flush(frames.back().updatedAt);
  return kept;
}

}  // namespace director::segment
