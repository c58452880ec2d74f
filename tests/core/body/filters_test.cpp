// SPDX-License-Identifier: MIT
/// @file
/// @brief The device layer's filters (thesis 3.2.1) on injected spikes.
#include <gtest/gtest.h>

#include "core/body/filters.hpp"

namespace director::body {
namespace {

Instant at(int ms) {
  return kTimeZero + std::chrono::milliseconds(ms);
}

BirdSample bird(const Vec3& cm, const Mat3& R, int ms) {
  BirdSample s;
  s.position = cm;
  s.unit = LengthUnit::Centimetre;
  s.R_X_S = R;
  s.measuredAt = at(ms);
  return s;
}

TEST(SampleFilter, AverageOfWhatAccumulatedSinceTheLastUpdate) {
  SampleFilter<1> f(FilterMode::Average);
  EXPECT_FALSE(f.take().has_value());  // nothing yet: the part goes stale
  f.add({1.0}, at(0));
  f.add({2.0}, at(10));
  f.add({6.0}, at(20));
  const auto v = f.take();
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(v->value[0], 3.0);
  EXPECT_EQ(v->samples, 3u);
  EXPECT_EQ(v->oldest, at(0));
  EXPECT_EQ(v->newest, at(20));
  EXPECT_FALSE(f.take().has_value());
  f.add({10.0}, at(30));
  EXPECT_DOUBLE_EQ(f.take()->value[0], 10.0);
}

TEST(SampleFilter, LatestIgnoresOlderSamples) {
  SampleFilter<1> f(FilterMode::Latest);
  f.add({1.0}, at(0));
  f.add({5.0}, at(10));
  const auto v = f.take();
  EXPECT_DOUBLE_EQ(v->value[0], 5.0);
  EXPECT_EQ(v->oldest, at(10));
}

TEST(SampleFilter, Median3RemovesASingleSpikeThatAveragingSmears) {
  // A steady signal of 10 with one spike to 100 (a bird's sensor spike).
  const double stream[] = {10, 10, 100, 10, 10, 10};
  SampleFilter<1> average(FilterMode::Average), median(FilterMode::Median3),
      both(FilterMode::Median3ThenAverage);
  for (int i = 0; i < 6; ++i) {
    for (auto* f : {&average, &median, &both}) f->add({stream[i]}, at(10 * i));
    if (i % 2 == 1) {  // an update every two samples
      const double a = average.take()->value[0];
      const double m = median.take()->value[0];
      const double b = both.take()->value[0];
      EXPECT_DOUBLE_EQ(m, 10.0) << i;
      EXPECT_DOUBLE_EQ(b, 10.0) << i;
      if (i == 3) {
        EXPECT_DOUBLE_EQ(a, 55.0);  // (100 + 10) / 2: the spike gets through
      }
    }
  }
}

TEST(SampleFilter, MedianOfFewerThanThreeSamples) {
  SampleFilter<2> f(FilterMode::Median3);
  f.add({1.0, -1.0}, at(0));
  EXPECT_DOUBLE_EQ(f.take()->value[0], 1.0);
  f.add({3.0, -3.0}, at(10));
  const auto v = f.take();
  EXPECT_DOUBLE_EQ(v->value[0], 2.0);
  EXPECT_DOUBLE_EQ(v->value[1], -2.0);
  EXPECT_EQ(v->oldest, at(0));  // the window reaches back before this update
}

TEST(BirdFilter, AveragesPositionsAndRotations) {
  BirdFilter f(FilterMode::Average);
  const Mat3 R = fromZyxDeg(30, 10, -20);
  f.add(bird(Vec3(1, 2, 3), R * rotZ(1.0), 0));
  f.add(bird(Vec3(3, 2, 1), R * rotZ(-1.0), 10));
  const auto v = f.take();
  ASSERT_TRUE(v);
  EXPECT_NEAR((v->positionCm - Vec3(2, 2, 2)).norm(), 0, 1e-12);
  EXPECT_NEAR((v->R_X_S - R).norm(), 0, 1e-12);
}

TEST(BirdFilter, QuaternionSignsDoNotCancel) {
  // Two nearly equal rotations near 180° whose quaternions can come out with
  // opposite signs: averaged naively they would cancel.
  BirdFilter f(FilterMode::Average);
  f.add(bird(Vec3::Zero(), rotZ(179.5), 0));
  f.add(bird(Vec3::Zero(), rotZ(-179.5), 10));
  const auto v = f.take();
  EXPECT_NEAR((v->R_X_S - rotZ(180.0)).norm(), 0, 1e-9);
}

TEST(BirdFilter, Median3RejectsAPositionSpike) {
  BirdFilter f(FilterMode::Median3);
  const Mat3 R = rotY(20);
  f.add(bird(Vec3(10, 0, 0), R, 0));
  f.add(bird(Vec3(10, 0, 0), R, 10));
  f.add(bird(Vec3(60, 40, -30), R, 20));  // spike
  const auto v = f.take();
  EXPECT_NEAR((v->positionCm - Vec3(10, 0, 0)).norm(), 0, 1e-12);
}

TEST(GloveFilter, AveragesRawCounts) {
  GloveFilter f(FilterMode::Average);
  GloveSample s;
  s.count = 18;
  s.raw.fill(100);
  s.measuredAt = at(0);
  f.add(s);
  s.raw[4] = 103;
  s.measuredAt = at(12);
  f.add(s);
  const auto v = f.take();
  EXPECT_DOUBLE_EQ(v->raw[4], 101.5);
  EXPECT_DOUBLE_EQ(v->raw[0], 100.0);
  EXPECT_EQ(v->count, 18);
}

TEST(EyeFilter, LossOfTrackSamplesAreLeftOut) {
  EyeFilter f(FilterMode::Average);
  EyeSample s{256.0, 120.0, 250.0, 118.0, true, at(0)};
  f.add(s);
  f.add(EyeSample{0, 0, 0, 0, false, at(16)});
  const auto v = f.take();
  EXPECT_NEAR((v->pupilMinusCrPx - Vec2(6, 2)).norm(), 0, 1e-12);
  EXPECT_EQ(f.lostSamples(), 1u);
  f.add(EyeSample{0, 0, 0, 0, false, at(33)});
  EXPECT_FALSE(f.take().has_value());  // only a blink: nothing fresh
}

TEST(FilterMode, NamesParse) {
  for (FilterMode m : {FilterMode::Latest, FilterMode::Average, FilterMode::Median3,
                       FilterMode::Median3ThenAverage}) {
    EXPECT_EQ(parseFilterMode(filterModeName(m)), m);
  }
  EXPECT_FALSE(parseFilterMode("mean"));
}

}  // namespace
}  // namespace director::body
