// SPDX-License-Identifier: MIT
/// @file
/// @brief The device layer's filters (thesis 3.2.1): the devices run at
///        their own rates (birds 100 Hz, gloves 85 Hz, eye 60 Hz) and
///        samples accumulate between body-model updates; at each update the
///        filter yields one value per device.
///
/// "Noise is filtered from the birds through averaging of the accumulated
/// data, however, a 3 point median filter can be substituted or added on
/// top of the averaging to help with sensor spike removal." Hence four modes:
///
/// | mode                 | the value at an update                                  |
/// |----------------------|---------------------------------------------------------|
/// | Latest               | the newest sample                                       |
/// | Average              | the mean of the samples since the last update (thesis)  |
/// | Median3              | the per-component median of the newest three samples    |
/// | Median3ThenAverage   | each sample replaced by the median of it and the two     |
/// |                      | before it, then the mean of those since the last update |
///
/// A filter that received nothing since the last update yields nothing: the
/// body model marks the parts that depend on that device stale.
/// Orientations are filtered as unit quaternions, sign-aligned to the
/// previous sample and renormalised, which is exact for a constant pose and
/// accurate to second order in the spread of the samples.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "core/body/inputs.hpp"

namespace director::body {

enum class FilterMode : std::uint8_t { Latest, Average, Median3, Median3ThenAverage };
[[nodiscard]] std::string_view filterModeName(
    FilterMode mode);  ///< "latest", "average", "median3", "median3+average"
[[nodiscard]] std::optional<FilterMode> parseFilterMode(std::string_view name);

/// When the samples behind a filtered value were measured.
struct SampleSpan {
  Instant oldest{};  ///< the oldest sample that went into the value
  Instant newest{};
  Instant newestArrived{};  ///< when the newest one's last byte reached the host
  std::size_t samples = 0;  ///< samples received since the previous update
};

template <std::size_t N>
struct Filtered : SampleSpan {
  std::array<double, N> value{};
};

/// One device's filter over N numbers per sample.
template <std::size_t N>
class SampleFilter {
 public:
  using Values = std::array<double, N>;

  explicit SampleFilter(FilterMode mode = FilterMode::Average) : mode_(mode) {}

  /// A sample measured at `t` whose last byte reached the host at `arrived`.
  void add(const Values& v, Instant t, Instant arrived) {
    history_[next_] = {v, t};
    next_ = (next_ + 1) % 3;
    if (stored_ < 3) ++stored_;
    ++pending_;
    if (pending_ == 1) {
      sum_.fill(0.0);
      oldest_ = t;
    }
    if (mode_ == FilterMode::Median3ThenAverage) {
      const auto [m, old] = median();
      for (std::size_t i = 0; i < N; ++i) sum_[i] += m[i];
      oldest_ = std::min(oldest_, old);
    } else {
      for (std::size_t i = 0; i < N; ++i) sum_[i] += v[i];
    }
    newest_ = t;
    newestArrived_ = arrived;
  }
  void add(const Values& v, Instant t) { add(v, t, t); }

  /// The filtered value of the samples received since the last call;
  /// nullopt if none arrived.
  [[nodiscard]] std::optional<Filtered<N>> take() {
    if (pending_ == 0) return std::nullopt;
    Filtered<N> out;
    out.samples = pending_;
    out.newest = newest_;
    out.newestArrived = newestArrived_;
    switch (mode_) {
      case FilterMode::Latest:
        out.value = history_[(next_ + 2) % 3].values;
        out.oldest = newest_;
        break;
      case FilterMode::Average:
      case FilterMode::Median3ThenAverage:
        for (std::size_t i = 0; i < N; ++i) out.value[i] = sum_[i] / static_cast<double>(pending_);
        out.oldest = oldest_;
        break;
      case FilterMode::Median3: {
        const auto [m, old] = median();
        out.value = m;
        out.oldest = old;
        break;
      }
    }
    pending_ = 0;
    return out;
  }

  [[nodiscard]] std::size_t pending() const { return pending_; }
  [[nodiscard]] FilterMode mode() const { return mode_; }
  void reset() { *this = SampleFilter(mode_); }

 private:
  struct Entry {
    Values values{};
    Instant at{};
  };

  // Per-component median of the stored samples (up to the newest three;
  // with two, their mean) and the oldest instant among them.
  [[nodiscard]] std::pair<Values, Instant> median() const {
    Values m{};
    Instant oldest = history_[(next_ + 2) % 3].at;
    for (std::size_t k = 0; k < stored_; ++k)
      oldest = std::min(oldest, history_[(next_ + 2 + 3 - k) % 3].at);
    for (std::size_t i = 0; i < N; ++i) {
      std::array<double, 3> c{};
      for (std::size_t k = 0; k < stored_; ++k) c[k] = history_[(next_ + 2 + 3 - k) % 3].values[i];
      if (stored_ == 1)
        m[i] = c[0];
      else if (stored_ == 2)
        m[i] = (c[0] + c[1]) / 2.0;
      else
        m[i] = std::max(std::min(c[0], c[1]), std::min(std::max(c[0], c[1]), c[2]));
    }
    return {m, oldest};
  }

  FilterMode mode_;
  std::array<Entry, 3> history_{};
  std::size_t next_ = 0;
  std::size_t stored_ = 0;
  std::size_t pending_ = 0;
  Values sum_{};
  Instant oldest_{};
  Instant newest_{};
  Instant newestArrived_{};
};

/// A bird's filtered pose.
struct FilteredBird : SampleSpan {
  Vec3 positionCm = Vec3::Zero();  ///< transmitter frame
  Mat3 R_X_S = Mat3::Identity();
};

class BirdFilter {
 public:
  explicit BirdFilter(FilterMode mode = FilterMode::Average) : filter_(mode) {}
  void add(const BirdSample& sample);
  [[nodiscard]] std::optional<FilteredBird> take();

 private:
  SampleFilter<7> filter_;  // x, y, z (cm), qw, qx, qy, qz
  std::optional<Eigen::Quaterniond> reference_;
};

struct FilteredGlove : SampleSpan {
  std::array<double, kMaxGloveSensors> raw{};  ///< fractional after averaging
  int count = 18;
};

class GloveFilter {
 public:
  explicit GloveFilter(FilterMode mode = FilterMode::Average) : filter_(mode) {}
  void add(const GloveSample& sample);
  [[nodiscard]] std::optional<FilteredGlove> take();

 private:
  SampleFilter<kMaxGloveSensors> filter_;
  int count_ = 18;
};

struct FilteredEye : SampleSpan {
  Vec2 pupilMinusCrPx = Vec2::Zero();
};

/// Loss-of-track samples (tracking = false) are counted and left out: an
/// update with only those yields nothing (the eye goes stale).
class EyeFilter {
 public:
  explicit EyeFilter(FilterMode mode = FilterMode::Average) : filter_(mode) {}
  void add(const EyeSample& sample);
  [[nodiscard]] std::optional<FilteredEye> take();
  [[nodiscard]] std::uint64_t lostSamples() const { return lost_; }

 private:
  SampleFilter<2> filter_;
  std::uint64_t lost_ = 0;
};

}  // namespace director::body
