// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements features.hpp: eye fixations and head nods detected from the body stream.
#include "core/bms/features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace director::bms {
namespace {

constexpr body::Field kEyeElevation{body::FieldKind::Angle,
                                    static_cast<std::uint8_t>(body::Dof::EyeElevation), 0};
constexpr body::Field kEyeAzimuth{body::FieldKind::Angle,
                                  static_cast<std::uint8_t>(body::Dof::EyeAzimuth), 0};
constexpr body::Field kNeckElevation{body::FieldKind::Angle,
                                     static_cast<std::uint8_t>(body::Dof::NeckElevation), 0};

template <typename Gaze>
double dispersion(const std::vector<Gaze>& w) {
  if (w.empty()) return 0.0;
  double azMin = w.front().azimuth, azMax = azMin, elMin = w.front().elevation, elMax = elMin;
  for (const Gaze& g : w) {
    azMin = std::min(azMin, g.azimuth);
    azMax = std::max(azMax, g.azimuth);
    elMin = std::min(elMin, g.elevation);
    elMax = std::max(elMax, g.elevation);
  }
  return (azMax - azMin) + (elMax - elMin);
}

std::optional<double> valueOf(const BodySample& s, const body::Field& field, body::Part part) {
  if ((s.record.stale & body::maskOf(part)) != 0) return std::nullopt;
  const auto v = s.value(field, Level::Raw);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

}  // namespace

std::string_view featureKindName(Feature::Kind kind) {
  return kind == Feature::Kind::Fixation ? "fixation" : "nod";
}

std::string describe(const Feature& f, Instant origin) {
  char buf[160];
  const double a = toSeconds(f.start - origin), b = toSeconds(f.end - origin);
  if (f.kind == Feature::Kind::Fixation) {
    std::snprintf(buf, sizeof buf, "fixation %.3f-%.3f s (%.0f ms) azimuth %.1f elevation %.1f deg",
                  a, b, 1000 * (b - a), f.azimuthDeg, f.elevationDeg);
  } else {
    std::snprintf(buf, sizeof buf, "nod %.3f-%.3f s %.1f deg", a, b, f.amplitudeDeg);
  }
  return buf;
}

std::vector<Feature> FeatureDetector::add(const BodySample& s) {
  std::vector<Feature> out;
  const Instant at = s.record.modelUpdatedAt;
  const auto az = valueOf(s, kEyeAzimuth, body::Part::Eye);
  const auto el = valueOf(s, kEyeElevation, body::Part::Eye);
  if ((s.record.mask & body::kMaskEYE) != 0) {
    if (az && el) {
      addGaze({at, *az, *el}, out);
    } else {
      endFixation(out);  // a blink or a lost eye ends the fixation
    }
  }
  if (const auto head = valueOf(s, kNeckElevation, body::Part::Head)) addHead(at, *head, out);
  return out;
}

std::vector<Feature> FeatureDetector::finish() {
  std::vector<Feature> out;
  endFixation(out);
  peak_.reset();
  trough_.reset();
  return out;
}

void FeatureDetector::endFixation(std::vector<Feature>& out) {
  if (window_.size() >= 2 && window_.back().at - window_.front().at >= config_.minFixation) {
    Feature f;
    f.kind = Feature::Kind::Fixation;
    f.start = window_.front().at;
    f.end = window_.back().at;
    for (const Gaze& g : window_) {
      f.azimuthDeg += g.azimuth;
      f.elevationDeg += g.elevation;
    }
    f.samples = window_.size();
    f.azimuthDeg /= static_cast<double>(f.samples);
    f.elevationDeg /= static_cast<double>(f.samples);
    f.amplitudeDeg = dispersion(window_);
    out.push_back(f);
  }
  window_.clear();
}

void FeatureDetector::addGaze(const Gaze& g, std::vector<Feature>& out) {
  window_.push_back(g);
  if (dispersion(window_) <= config_.maxDispersionDeg) return;
  // The new sample leaves the run: what came before is a fixation if it
  // lasted, and the new run starts with the samples still close to it.
  window_.pop_back();
  const bool lasted =
      window_.size() >= 2 && window_.back().at - window_.front().at >= config_.minFixation;
  if (lasted) {
    endFixation(out);
    window_.push_back(g);
    return;
  }
  window_.push_back(g);
  while (window_.size() > 1 && dispersion(window_) > config_.maxDispersionDeg)
    window_.erase(window_.begin());
}

void FeatureDetector::addHead(Instant at, double elevation, std::vector<Feature>& out) {
  if (!peak_ || (!trough_ && elevation >= peak_->second)) {
    peak_ = {at, elevation};  // still rising (or level): the peak moves up
    return;
  }
  if (!trough_) {
    if (peak_->second - elevation >= config_.minNodDeg) trough_ = {at, elevation};
  } else if (elevation < trough_->second) {
    trough_ = {at, elevation};
  }
  if (at - peak_->first > config_.maxNod) {
    // Too slow for a nod: start looking again from the highest recent point.
    peak_ = {at, elevation};
    trough_.reset();
    return;
  }
  if (trough_ && elevation - trough_->second >= config_.minNodDeg) {
    Feature f;
    f.kind = Feature::Kind::Nod;
    f.start = peak_->first;
    f.end = at;
    f.amplitudeDeg = peak_->second - trough_->second;
    out.push_back(f);
    peak_ = {at, elevation};
    trough_.reset();
  }
}

}  // namespace director::bms
