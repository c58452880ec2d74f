// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements values.hpp: Body values on the wire.
#include "core/bms/values.hpp"

#include <cmath>
#include <cstdio>

namespace director::bms {
namespace {

std::int16_t saturate(double q) {
  if (q >= kMaxQuantized) return kMaxQuantized;
  if (q <= -kMaxQuantized) return static_cast<std::int16_t>(-kMaxQuantized);
  return static_cast<std::int16_t>(q);
}

bool isUnitVector(const body::Field& f) {
  return f.kind == body::FieldKind::Normal || f.kind == body::FieldKind::Approach;
}

}  // namespace

std::int16_t quantize(double value, double bias) {
  if (std::isnan(value)) return kNotANumber;
  return saturate(std::round(value * bias));  // std::round: ties away from zero (§ 5.2)
}

double dequantize(std::int16_t q, double bias) {
  return q == kNotANumber ? std::numeric_limits<double>::quiet_NaN() : q / bias;
}

std::int16_t quantizeDown(double value, double bias) {
  return std::isnan(value) ? kNotANumber : saturate(std::floor(value * bias));
}

std::int16_t quantizeUp(double value, double bias) {
  return std::isnan(value) ? kNotANumber : saturate(std::ceil(value * bias));
}

std::string partList(body::PartMask mask) {
  std::string text;
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto part = static_cast<body::Part>(p);
    if ((mask & body::maskOf(part)) == 0) continue;
    if (!text.empty()) text += ',';
    text += body::partName(part);
  }
  return text;
}

std::optional<std::size_t> indexOf(body::PartMask mask, const body::Field& field) {
  std::size_t i = 0;
  std::optional<std::size_t> found;
  forEachField(mask, [&](body::Part, const body::Field& f) {
    if (!found && f == field) found = i;
    ++i;
  });
  return found;
}

body::BodyFrame nanFrame() {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  body::BodyFrame f;
  f.angleDeg.fill(kNaN);
  for (auto& p : f.positionCm) p.setConstant(kNaN);
  for (auto& a : f.axes) {
    a.normal.setConstant(kNaN);
    a.approach.setConstant(kNaN);
  }
  f.torsoEulerDeg.setConstant(kNaN);
  return f;
}

void quantizeFrame(const body::BodyFrame& frame, body::PartMask mask,
                   std::vector<std::int16_t>& out) {
  out.clear();
  out.reserve(body::fieldCount(mask));
  forEachField(mask, [&](body::Part, const body::Field& f) {
    out.push_back(quantize(body::fieldValue(frame, f), body::fieldBias(f)));
  });
}

std::vector<double> dequantizeValues(body::PartMask mask, std::span<const std::int16_t> values) {
  std::vector<double> out;
  out.reserve(values.size());
  std::size_t i = 0;
  forEachField(mask, [&](body::Part, const body::Field& f) {
    if (i < values.size()) out.push_back(dequantize(values[i++], body::fieldBias(f)));
  });
  return out;
}

void applyValues(body::PartMask mask, std::span<const std::int16_t> values,
                 body::BodyFrame& frame) {
  std::size_t i = 0;
  forEachField(mask, [&](body::Part, const body::Field& f) {
    if (i < values.size())
      body::setFieldValue(frame, f, dequantize(values[i++], body::fieldBias(f)));
  });
}

Range Ranges::of(const body::Field& f) const {
  switch (f.kind) {
    case body::FieldKind::Position:
      return positionCm[f.item][f.axis];
    case body::FieldKind::Angle:
      return angleDeg[f.item];
    case body::FieldKind::TorsoEuler:
      return torsoEulerDeg[f.item];
    case body::FieldKind::Normal:
    case body::FieldKind::Approach:
      return Range{-1.0, 1.0};
  }
  return {};
}

void Ranges::set(const body::Field& f, Range range) {
  switch (f.kind) {
    case body::FieldKind::Position:
      positionCm[f.item][f.axis] = range;
      break;
    case body::FieldKind::Angle:
      angleDeg[f.item] = range;
      break;
    case body::FieldKind::TorsoEuler:
      torsoEulerDeg[f.item] = range;
      break;
    case body::FieldKind::Normal:
    case body::FieldKind::Approach:
      break;
  }
}

void Ranges::setAllPositions(Range range) {
  for (auto& point : positionCm) point.fill(range);
}

std::vector<Limit> calibrationLimits(const Ranges& ranges, body::PartMask mask) {
  std::vector<Limit> limits;
  limits.reserve(body::fieldCount(mask));
  forEachField(mask, [&](body::Part, const body::Field& f) {
    const Range r = ranges.of(f);
    const double bias = body::fieldBias(f);
    if (isUnitVector(f)) {
      limits.push_back({quantize(-1.0, bias), quantize(1.0, bias)});
    } else if (std::isnan(r.min) || std::isnan(r.max)) {
      limits.push_back({kNotANumber, kNotANumber});
    } else {
      limits.push_back({quantizeDown(r.min, bias), quantizeUp(r.max, bias)});
    }
  });
  return limits;
}

Ranges rangesOf(const Calibration& calibration) {
  Ranges ranges;
  std::size_t i = 0;
  forEachField(calibration.config.mask, [&](body::Part, const body::Field& f) {
    if (i >= calibration.limits.size()) return;
    const Limit l = calibration.limits[i++];
    const double bias = body::fieldBias(f);
    ranges.set(f, Range{dequantize(l.min, bias), dequantize(l.max, bias)});
  });
  return ranges;
}

std::uint32_t timestampOf(Instant t, Instant midnightAt) {
  constexpr std::int64_t kHundredth = 10'000'000;  // ns
  const std::int64_t ns = (t - midnightAt).count();
  std::int64_t hundredths = ns / kHundredth;
  if (ns % kHundredth != 0 && ns < 0) --hundredths;  // floor, not truncation
  std::int64_t r = hundredths % kTimestampsPerDay;
  if (r < 0) r += kTimestampsPerDay;
  return static_cast<std::uint32_t>(r);
}

std::string formatTimeOfDay(std::uint32_t timestamp) {
  const std::uint32_t cs = timestamp % kTimestampsPerDay;
  char text[16];
  std::snprintf(text, sizeof text, "%02u:%02u:%02u.%02u", cs / 360000U, cs / 6000U % 60U,
                cs / 100U % 60U, cs % 100U);
  return text;
}

}  // namespace director::bms
