// SPDX-License-Identifier: MIT
/// @file
/// @brief Quantisation at the ends of the int16 range, rounding, NaN, the calibration block's
///        contents and time-stamps (protocol § 4.2, 5, 6).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/bms/values.hpp"

namespace director::bms {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Values, BiasIsAMultiplier) {
  EXPECT_EQ(quantize(12.3, 10), 123);
  EXPECT_EQ(quantize(0.5, 1e4), 5000);
  EXPECT_DOUBLE_EQ(dequantize(123, 10), 12.3);
  EXPECT_DOUBLE_EQ(dequantize(-7071, 1e4), -0.7071);
}

TEST(Values, RoundingIsToNearestWithTiesAwayFromZero) {
  EXPECT_EQ(quantize(2.25, 10), 23);
  EXPECT_EQ(quantize(-2.25, 10), -23);
  EXPECT_EQ(quantize(2.24, 10), 22);
  EXPECT_EQ(quantize(-2.26, 10), -23);
  EXPECT_EQ(quantize(0.00005 * 2, 1e4), 1);
  EXPECT_EQ(quantize(-0.0, 10), 0);
  // Mirroring a value mirrors its integer (symmetry of § 5.2).
  for (double v = -50.0; v <= 50.0; v += 0.0125) EXPECT_EQ(quantize(-v, 10), -quantize(v, 10)) << v;
}

TEST(Values, TheRangeEndsSaturateAndNeverWrap) {
  EXPECT_EQ(quantize(3276.7, 10), 32767);
  EXPECT_EQ(quantize(3276.74, 10), 32767);
  EXPECT_EQ(quantize(3276.76, 10), 32767);  // would round to 32768: saturates
  EXPECT_EQ(quantize(1e9, 10), 32767);
  EXPECT_EQ(quantize(kInf, 10), 32767);
  EXPECT_EQ(quantize(-3276.7, 10), -32767);
  EXPECT_EQ(quantize(-3276.8, 10), -32767);  // -32768 is reserved for NaN
  EXPECT_EQ(quantize(-kInf, 10), -32767);
  EXPECT_EQ(quantize(3.2767, 1e4), 32767);
  EXPECT_EQ(quantize(5.0, 1e4), 32767);
  EXPECT_EQ(quantize(-5.0, 1e4), -32767);
}

TEST(Values, NotANumberHasItsOwnCode) {
  EXPECT_EQ(quantize(kNaN, 10), kNotANumber);
  EXPECT_EQ(kNotANumber, -32768);
  EXPECT_TRUE(std::isnan(dequantize(kNotANumber, 10)));
  EXPECT_TRUE(std::isnan(dequantize(kNotANumber, 1e4)));
  EXPECT_EQ(quantizeDown(kNaN, 10), kNotANumber);
}

TEST(Values, EveryIntegerRoundTripsExactly) {
  for (int q = -32767; q <= 32767; ++q) {
    const auto i = static_cast<std::int16_t>(q);
    ASSERT_EQ(quantize(dequantize(i, 10), 10), i);
    ASSERT_EQ(quantize(dequantize(i, 1e4), 1e4), i);
  }
}

TEST(Values, FramesQuantiseInLayoutOrderAndApplyBack) {
  body::BodyFrame frame;
  // A distinct value per field, from the layout table itself.
  double v = 1.0;
  forEachField(body::kMaskAll, [&](body::Part, const body::Field& f) {
    body::setFieldValue(frame, f, body::fieldBias(f) > 10 ? v / 1000.0 : v);
    v += 1.0;
  });
  for (body::PartMask mask :
       {body::kMaskAll, body::kMaskLA, body::kMaskRH | body::kMaskEYE, body::kMaskTOR}) {
    std::vector<std::int16_t> q;
    quantizeFrame(frame, mask, q);
    ASSERT_EQ(q.size(), body::fieldCount(mask));
    std::size_t i = 0;
    forEachField(mask, [&](body::Part, const body::Field& f) {
      EXPECT_EQ(q[i++], quantize(body::fieldValue(frame, f), body::fieldBias(f)));
    });
    body::BodyFrame back;
    applyValues(mask, q, back);
    forEachField(mask, [&](body::Part, const body::Field& f) {
      EXPECT_NEAR(body::fieldValue(back, f), body::fieldValue(frame, f), 0.5 / body::fieldBias(f));
    });
    const auto d = dequantizeValues(mask, q);
    EXPECT_EQ(d.size(), q.size());
  }
}

TEST(Values, CalibrationBlockHasEveryRequestedValueInOrder) {
  Ranges ranges;
  ranges.setAllPositions({-91.44, 91.44});
  // The thesis's example (3.2.3): elbow flex 0..138, twist -65..107.
  ranges.angleDeg[body::index(body::Dof::LeftElbowFlex)] = {0, 138};
  ranges.angleDeg[body::index(body::Dof::LeftElbowTwist)] = {-65, 107};
  for (std::size_t d = 0; d < body::kDofCount; ++d) {
    if (ranges.angleDeg[d].min != ranges.angleDeg[d].min)
      ranges.angleDeg[d] = {-90.0 - d * 0.01, 90.0 + d * 0.01};
  }
  ranges.torsoEulerDeg = {Range{-180, 180}, Range{-90, 90}, Range{-180, 180}};
  for (body::PartMask mask = 1; mask <= body::kMaskAll; ++mask) {
    const auto limits = calibrationLimits(ranges, mask);
    ASSERT_EQ(limits.size(), body::fieldCount(mask));
    std::size_t i = 0;
    forEachField(mask, [&](body::Part, const body::Field& f) {
      const Limit l = limits[i++];
      const double bias = body::fieldBias(f);
      if (f.kind == body::FieldKind::Normal || f.kind == body::FieldKind::Approach) {
        EXPECT_EQ(l, (Limit{-10000, 10000}));
      } else {
        const Range r = ranges.of(f);
        // Outward rounding: the quantised range contains the true one.
        EXPECT_LE(l.min / bias, r.min);
        EXPECT_GE(l.max / bias, r.max);
        EXPECT_LT(r.min - l.min / bias, 1.0 / bias);
        EXPECT_LT(l.max / bias - r.max, 1.0 / bias);
      }
    });
  }
  const auto la = calibrationLimits(ranges, body::kMaskLA);
  const std::size_t flex = *indexOf(
      body::kMaskLA,
      body::Field{body::FieldKind::Angle, static_cast<std::uint8_t>(body::Dof::LeftElbowFlex), 0});
  EXPECT_EQ(la[flex], (Limit{0, 1380}));
  EXPECT_EQ(la[flex + 1], (Limit{-650, 1070}));
  EXPECT_EQ(la[0], (Limit{-915, 915}));
}

TEST(Values, UnknownRangesAreNotANumber) {
  const auto limits = calibrationLimits(Ranges{}, body::kMaskEYE);
  for (const Limit& l : limits) EXPECT_EQ(l, (Limit{kNotANumber, kNotANumber}));
}

TEST(Values, CalibrationRoundTripsToRanges) {
  Ranges ranges;
  ranges.setAllPositions({-91.4, 91.4});
  ranges.angleDeg[body::index(body::Dof::EyeAzimuth)] = {-60, 60};
  Calibration c;
  c.config.mask = body::kMaskEYE;
  c.limits = calibrationLimits(ranges, body::kMaskEYE);
  const Ranges back = rangesOf(c);
  EXPECT_DOUBLE_EQ(back.positionCm[body::index(body::Point::EyeCenter)][2].max, 91.4);
  EXPECT_DOUBLE_EQ(back.angleDeg[body::index(body::Dof::EyeAzimuth)].min, -60);
  EXPECT_TRUE(std::isnan(back.angleDeg[body::index(body::Dof::EyeElevation)].min));
  EXPECT_TRUE(std::isnan(back.positionCm[body::index(body::Point::LeftWrist)][0].min));
}

TEST(Values, TimestampsAreHundredthsSinceMidnightAndWrap) {
  const Instant midnight{Duration{-36'000'000'000'000}};  // 10:00:00 at steady zero
  EXPECT_EQ(timestampOf(Instant{}, midnight), 3'600'000U);
  EXPECT_EQ(timestampOf(Instant{Duration{9'999'999}}, midnight), 3'600'000U);  // floor
  EXPECT_EQ(timestampOf(Instant{Duration{10'000'000}}, midnight), 3'600'001U);
  // 14 h later it is midnight again: wrap to 0.
  const Instant nextMidnight = Instant{} + std::chrono::hours(14);
  EXPECT_EQ(timestampOf(nextMidnight - Duration{1}, midnight), kTimestampsPerDay - 1);
  EXPECT_EQ(timestampOf(nextMidnight, midnight), 0U);
  // Before midnight (t < midnightAt): floor, then wrap into the day before.
  EXPECT_EQ(timestampOf(midnight - Duration{1}, midnight), kTimestampsPerDay - 1);
  EXPECT_EQ(timestampOf(midnight - Duration{10'000'000}, midnight), kTimestampsPerDay - 1);
  EXPECT_EQ(timestampOf(midnight - Duration{10'000'001}, midnight), kTimestampsPerDay - 2);
  EXPECT_EQ(formatTimeOfDay(0), "00:00:00.00");
  EXPECT_EQ(formatTimeOfDay(kTimestampsPerDay - 1), "23:59:59.99");
}

TEST(Values, PartListNamesPartsInMaskOrder) {
  EXPECT_EQ(partList(body::kMaskTOR | body::kMaskLA | body::kMaskRA), "LA,RA,TOR");
  EXPECT_EQ(partList(0), "");
  EXPECT_EQ(body::parsePartList(partList(body::kMaskAll)), body::kMaskAll);
}

}  // namespace
}  // namespace director::bms
