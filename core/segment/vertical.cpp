// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements vertical.hpp: Chapter 5.1's new feature for the segmenter.
#include "core/segment/vertical.hpp"

#include <algorithm>

namespace director::segment {
namespace {

/// The part whose freshness a point's position depends on.
body::Part pointPart(body::Point p) {
  using body::Point;
  switch (p) {
    case Point::LeftShoulder:
    case Point::LeftElbow:
    case Point::LeftWrist:
      return body::Part::LeftArm;
    case Point::LeftPalm:
      return body::Part::LeftHand;
    case Point::RightShoulder:
    case Point::RightElbow:
    case Point::RightWrist:
      return body::Part::RightArm;
    case Point::RightPalm:
      return body::Part::RightHand;
    case Point::HeadCrown:
      return body::Part::Head;
    case Point::EyeCenter:
      return body::Part::Eye;
    case Point::TorsoCenter:
      return body::Part::Torso;
  }
  return body::Part::Torso;
}

}  // namespace

std::vector<double> VerticalSegment::uniformHeight(body::Point p, double& rateHz) const {
  std::vector<double> out;
  rateHz = 0.0;
  const std::size_t n = sampleAt.size();
  if (n < 2) return out;
  const double span = toSeconds(sampleAt.back() - sampleAt.front());
  if (span <= 0.0) return out;
  rateHz = static_cast<double>(n - 1) / span;
  const auto k = body::index(p);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Instant t = sampleAt.front() + fromSeconds(static_cast<double>(i) / rateHz);
    while (j + 2 < n && sampleAt[j + 1] <= t) ++j;
    const double a = std::clamp(
        toSeconds(t - sampleAt[j]) / toSeconds(sampleAt[j + 1] - sampleAt[j]), 0.0, 1.0);
    out.push_back(heightCm[j][k] + a * (heightCm[j + 1][k] - heightCm[j][k]));
  }
  return out;
}

VerticalSegmenter::VerticalSegmenter(VerticalConfig config)
    : config_(config),
      minSegment_(config.minSegment ? *config.minSegment : fromSeconds(1.0 / config.cutoffHz)),
      filter_(config.cutoffHz) {}

double VerticalSegmenter::push(const body::BodyFrame& frame) {
  const Instant at = frame.updatedAt;
  if (lastAt_ && at <= *lastAt_) return filter_.value();
  const Duration dt = lastAt_ ? at - *lastAt_ : Duration::zero();
  lastAt_ = at;
  double energy = 0.0;
  std::array<double, body::kPointCount> perPoint{};
  for (std::size_t p = 0; p < body::kPointCount; ++p) {
    const auto point = static_cast<body::Point>(p);
    auto& h = history_[p];
    if (frame.stale & body::maskOf(pointPart(point))) {
      h.clear();
      continue;
    }
    const Sample now{at, frame.position(point).z()};
    const Instant horizon = at - config_.velocitySpan;
    while (h.size() >= 2 && h[1].at <= horizon) h.pop_front();
    if (!h.empty() && now.at > h.front().at) {
      const double v = (now.z - h.front().z) / toSeconds(now.at - h.front().at) /
                       config_.velocityUnitCmPerS;
      perPoint[p] = 0.5 * v * v;
      energy += perPoint[p];
    }
    h.push_back(now);
  }
  const double filtered = filter_.step(energy, dt);

  if (open_ && (filtered <= config_.threshold || at - open_->start >= config_.maxSegment)) {
    close(at);
  }
  if (!open_ && filtered > config_.threshold) {
    VerticalSegment s;
    s.id = nextId_++;
    s.start = s.end = at;
    pointEnergy_.fill(0.0);
    open_ = std::move(s);
  }
  if (open_) {
    VerticalSegment& s = *open_;
    s.sampleAt.push_back(at);
    std::array<double, body::kPointCount> z{};
    for (std::size_t p = 0; p < body::kPointCount; ++p) {
      z[p] = frame.positionCm[p].z();
      pointEnergy_[p] += perPoint[p];
    }
    s.heightCm.push_back(z);
    s.peakEnergy = std::max(s.peakEnergy, filtered);
  }
  return filtered;
}

void VerticalSegmenter::close(Instant at) {
  VerticalSegment s = std::move(*open_);
  open_.reset();
  s.end = at;
  s.point = static_cast<body::Point>(
      std::max_element(pointEnergy_.begin(), pointEnergy_.end()) - pointEnergy_.begin());
  if (s.length() > minSegment_) {
    if (listener_.kept) listener_.kept(s);
  } else if (listener_.discarded) {
    listener_.discarded(s);
  }
}

void VerticalSegmenter::flush(Instant at) {
  if (open_) close(std::max(at, open_->start));
}

std::optional<Instant> VerticalSegmenter::openSince() const {
  return open_ ? std::optional<Instant>(open_->start) : std::nullopt;
}

}  // namespace director::segment
