// SPDX-License-Identifier: MIT
/// @file
/// @brief Chapter 5.1's new feature for the segmenter: vertical activity.
///        "To enable the 'bounce' command the segmenter should look for
///        vertical (z-coordinate) activity in all body parts."
///
/// The same filter-and-threshold scheme as the joint-pair segmenter
/// (4.2.1, segmenter.hpp), on one more stream: the kinetic energy of the
/// vertical velocity of every tracked point of the body model (shoulders,
/// elbows, wrists, palms, crown, eye, torso), ½·m·(v_z / 10 cm/s)² summed
/// with m = 1 per point, low-passed at 1/3 Hz. A segment opens when the
/// filtered stream exceeds the threshold, closes when it falls below, and
/// is kept when it lasts longer than the filter's cut-off period. It runs
/// beside the joint-pair segmenter and never competes with it: a "bounce
/// like this" claims vertical segments, a "fly like this" joint segments.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "core/body/skeleton.hpp"
#include "core/segment/attention.hpp"
#include "core/time.hpp"

namespace director::segment {

struct VerticalConfig {
  double velocityUnitCmPerS = 10.0;
  /// Velocities over this span, as in the joint-pair segmenter.
  Duration velocitySpan = std::chrono::milliseconds(100);
  double cutoffHz = 1.0 / 3.0;
  /// Units of ½·(10 cm/s)² summed over the points. A whole-body bob of
  /// ±5 cm at 1 Hz puts about 2.5 per point (11 points: 27) into the
  /// stream; breathing and sensor noise stay below 1 (docs/director.md).
  double threshold = 10.0;
  std::optional<Duration> minSegment;  ///< unset: 1 / cutoffHz
  Duration maxSegment = std::chrono::seconds(30);
};

/// A kept stretch of vertical activity with every point's height.
struct VerticalSegment {
  std::uint64_t id = 0;
  Instant start{};
  Instant end{};
  double peakEnergy = 0.0;
  /// The point whose vertical motion carried the most energy.
  body::Point point = body::Point::TorsoCenter;
  std::vector<Instant> sampleAt;
  std::vector<std::array<double, body::kPointCount>> heightCm;

  [[nodiscard]] Duration length() const { return end - start; }
  /// One point's height over the segment, resampled at the mean rate
  /// (empty for fewer than two frames). rateHz receives the rate.
  [[nodiscard]] std::vector<double> uniformHeight(body::Point p, double& rateHz) const;
};

class VerticalSegmenter {
 public:
  explicit VerticalSegmenter(VerticalConfig config = {});
  struct Listener {
    std::function<void(const VerticalSegment&)> kept;
    std::function<void(const VerticalSegment&)> discarded;
  };
  void setListener(Listener listener) { listener_ = std::move(listener); }
  /// Feeds one body-model update; returns the filtered stream's value.
  /// Stale parts' points contribute nothing.
  double push(const body::BodyFrame& frame);
  void flush(Instant at);
  [[nodiscard]] std::optional<Instant> openSince() const;
  [[nodiscard]] const VerticalConfig& config() const { return config_; }

 private:
  struct Sample {
    Instant at;
    double z = 0.0;
  };
  void close(Instant at);

  VerticalConfig config_;
  Duration minSegment_;
  Listener listener_;
  std::array<std::deque<Sample>, body::kPointCount> history_;
  std::array<double, body::kPointCount> pointEnergy_{};  ///< integral within the open segment
  LowPass filter_;
  std::optional<Instant> lastAt_;
  std::optional<VerticalSegment> open_;
  std::uint64_t nextId_ = 1;
};

}  // namespace director::segment
