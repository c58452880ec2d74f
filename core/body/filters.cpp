// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements filters.hpp: The device layer's filters (thesis 3.2.1).
#include "core/body/filters.hpp"

namespace director::body {
namespace {

constexpr std::array<std::string_view, 4> kModeNames = {"latest", "average", "median3",
                                                        "median3+average"};

}  // namespace

std::string_view filterModeName(FilterMode mode) {
  return kModeNames[static_cast<std::size_t>(mode)];
}

std::optional<FilterMode> parseFilterMode(std::string_view name) {
  for (std::size_t i = 0; i < kModeNames.size(); ++i) {
    if (kModeNames[i] == name) return static_cast<FilterMode>(i);
  }
  return std::nullopt;
}

void BirdFilter::add(const BirdSample& sample) {
  Eigen::Quaterniond q(sample.R_X_S);
  q.normalize();
  // q and −q are the same rotation; keep successive samples on one side so
  // that averages and medians of the components mean something.
  if (reference_ && reference_->dot(q) < 0) q.coeffs() = -q.coeffs();
  reference_ = q;
  const Vec3 p = sample.positionCm();
  filter_.add({p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}, sample.measuredAt,
              sample.arrivedAt.value_or(sample.measuredAt));
}

std::optional<FilteredBird> BirdFilter::take() {
  const auto f = filter_.take();
  if (!f) return std::nullopt;
  FilteredBird out;
  out.positionCm = Vec3(f->value[0], f->value[1], f->value[2]);
  Eigen::Quaterniond q(f->value[3], f->value[4], f->value[5], f->value[6]);
  out.R_X_S = q.normalized().toRotationMatrix();
  static_cast<SampleSpan&>(out) = *f;
  return out;
}

void GloveFilter::add(const GloveSample& sample) {
  std::array<double, kMaxGloveSensors> v{};
  count_ = sample.count;
  for (std::size_t i = 0; i < sample.count && i < kMaxGloveSensors; ++i) v[i] = sample.raw[i];
  filter_.add(v, sample.measuredAt, sample.arrivedAt.value_or(sample.measuredAt));
}

std::optional<FilteredGlove> GloveFilter::take() {
  const auto f = filter_.take();
  if (!f) return std::nullopt;
  FilteredGlove out;
  out.raw = f->value;
  out.count = count_;
  static_cast<SampleSpan&>(out) = *f;
  return out;
}

void EyeFilter::add(const EyeSample& sample) {
  if (!sample.tracking) {
    ++lost_;
    return;
  }
  const Vec2 r = sample.pupilMinusCr();
  filter_.add({r.x(), r.y()}, sample.measuredAt, sample.arrivedAt.value_or(sample.measuredAt));
}

std::optional<FilteredEye> EyeFilter::take() {
  const auto f = filter_.take();
  if (!f) return std::nullopt;
  FilteredEye out;
  out.pupilMinusCrPx = Vec2(f->value[0], f->value[1]);
  static_cast<SampleSpan&>(out) = *f;
  return out;
}

}  // namespace director::body
