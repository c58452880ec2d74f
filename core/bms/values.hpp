// SPDX-License-Identifier: MIT
/// @file
/// @brief Body values on the wire: quantisation (bias, rounding,
///        saturation, not-a-number), the calibration ranges, time-stamps.
///
/// Protocol § 5 and § 6 (docs/bms-protocol.md). Every walk over a part
/// mask's values goes through core/body/layout.hpp, so the wire, the
/// calibration block and the CSV columns share one order.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/bms/wire.hpp"
#include "core/body/layout.hpp"

namespace director::bms {

/// "No value" on the wire (§ 5.2); finite values saturate at ±kMaxQuantized.
inline constexpr std::int16_t kNotANumber = std::numeric_limits<std::int16_t>::min();
inline constexpr std::int16_t kMaxQuantized = std::numeric_limits<std::int16_t>::max();

/// round(value × bias), ties away from zero, saturated to ±32767; NaN → kNotANumber.
[[nodiscard]] std::int16_t quantize(double value, double bias);
/// q / bias; kNotANumber → NaN.
[[nodiscard]] double dequantize(std::int16_t q, double bias);
/// Calibration limits round outwards (§ 4.2): the minimum down, the maximum up.
[[nodiscard]] std::int16_t quantizeDown(double value, double bias);
[[nodiscard]] std::int16_t quantizeUp(double value, double bias);

/// "LA,RA,TOR" for a mask (parts in mask-bit order); "" for 0.
[[nodiscard]] std::string partList(body::PartMask mask);

/// Calls fn(part, field) for every value of `mask`, in data order (§ 5.1).
template <typename Fn>
void forEachField(body::PartMask mask, Fn&& fn) {
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto part = static_cast<body::Part>(p);
    if ((mask & body::maskOf(part)) == 0) continue;
    for (const body::Field& field : body::partLayout(part)) fn(part, field);
  }
}

/// The index of `field` among the values of `mask` (data order), or
/// nullopt if the field's part is not in the mask.
[[nodiscard]] std::optional<std::size_t> indexOf(body::PartMask mask, const body::Field& field);

/// A frame with every value NaN ("no value"): what a record fills in for
/// its own parts only.
[[nodiscard]] body::BodyFrame nanFrame();

/// A frame's values for `mask`, quantised, in data order.
void quantizeFrame(const body::BodyFrame& frame, body::PartMask mask,
                   std::vector<std::int16_t>& out);
/// The values of a record as numbers (NaN where kNotANumber), data order.
[[nodiscard]] std::vector<double> dequantizeValues(body::PartMask mask,
                                                   std::span<const std::int16_t> values);
/// Writes a record's values into `frame` (fields outside `mask` untouched).
void applyValues(body::PartMask mask, std::span<const std::int16_t> values, body::BodyFrame& frame);

/// The minimum and maximum a value can take; NaN where unknown.
struct Range {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  friend bool operator==(const Range&, const Range&) = default;
};

/// The calibration data of 3.2.3: ranges of every joint angle and
/// position the model reports. Unit-vector components are always −1…1.
/// The body model supplies joint ranges (Figure 3.8), the rig the tracker's
/// working volume for positions.
struct Ranges {
  std::array<Range, body::kDofCount> angleDeg{};
  std::array<std::array<Range, 3>, body::kPointCount> positionCm{};
  std::array<Range, 3> torsoEulerDeg{};

  [[nodiscard]] Range of(const body::Field& field) const;
  void set(const body::Field& field, Range range);  ///< ignored for unit vectors
  /// Every position axis of every point set to `range`.
  void setAllPositions(Range range);
};

/// The limits of a CALIBRATION for `mask` (§ 4.2).
[[nodiscard]] std::vector<Limit> calibrationLimits(const Ranges& ranges, body::PartMask mask);
/// The ranges a CALIBRATION states (fields outside its mask stay unknown).
[[nodiscard]] Ranges rangesOf(const Calibration& calibration);

/// Hundredths of a second in a day: time-stamps wrap here (§ 6).
inline constexpr std::uint32_t kTimestampsPerDay = 8'640'000;
/// ⌊(t − midnightAt) / 10 ms⌋ mod 8 640 000 (§ 6), correct for t < midnightAt too.
[[nodiscard]] std::uint32_t timestampOf(Instant t, Instant midnightAt);
/// "10:00:01.23".
[[nodiscard]] std::string formatTimeOfDay(std::uint32_t timestamp);

}  // namespace director::bms
