// SPDX-License-Identifier: MIT
/// @file
/// @brief Samples as CSV with named columns, JSON lines and text.
#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>

#include <nlohmann/json.hpp>

#include "core/bms/values.hpp"
#include "server/bms_server.hpp"
#include "server/sample_format.hpp"

namespace director::server {
namespace {

bms::BodySample eyeSample(double x, double azimuth) {
  body::BodyFrame f;
  f.position(body::Point::EyeCenter) = {x, -1.5, 2};
  f.angle(body::Dof::EyeElevation) = 3;
  f.angle(body::Dof::EyeAzimuth) = azimuth;
  bms::DataRecord r;
  r.timestamp = 3'600'123;
  r.frameSequence = 42;
  r.recordSequence = 7;
  r.mask = body::kMaskEYE;
  r.stale = body::kMaskEYE;
  r.cause = bms::Cause::Poll;
  r.modelUpdatedAt = Instant{Duration{1'500'000'000}};
  bms::quantizeFrame(f, r.mask, r.values);
  bms::Differentiator d;
  return d.make(r, Instant{Duration{1'501'000'000}});
}

bms::Calibration eyeCalibration() {
  bms::Calibration c;
  c.config = {body::kMaskEYE, 0, bms::Mode::Polled};
  c.limits.assign(5, bms::Limit{-100, 100});
  return c;
}

TEST(SampleFormat, CsvHasNamedColumnsInDataOrder) {
  EXPECT_EQ(
      csvHeader(body::kMaskEYE, false),
      "record,frame,timestamp,time_of_day,updated_s,cause,stale,EYE.eye.center.x,EYE.eye.center.y,"
      "EYE.eye.center.z,EYE.eye.elevation,EYE.eye.azimuth");
  EXPECT_EQ(csvHeader(body::kMaskLA, false)
                .find("LA.shoulder.x,LA.shoulder.y,LA.shoulder.z,LA.shoulder.elevation"),
            std::string("record,frame,timestamp,time_of_day,updated_s,cause,stale,").size());
  SampleFormatter csv(SampleFormat::Csv, bms::Level::Raw, true);
  EXPECT_EQ(*csv.calibration(eyeCalibration()), csvHeader(body::kMaskEYE, true));
  EXPECT_EQ(csv.sample(eyeSample(12.3, std::nan("")), Duration{410'000}),
            "7,42,3600123,10:00:01.23,1.500000000,poll,EYE,0.410,12.3,-1.5,2,3,");
  // Same parts again: no new header; other parts: not in one CSV.
  EXPECT_EQ(*csv.calibration(eyeCalibration()), "");
  auto other = eyeCalibration();
  other.config.mask = body::kMaskHED;
  EXPECT_FALSE(csv.calibration(other));
}

TEST(SampleFormat, JsonIsOneObjectPerLineWithNullForNaN) {
  SampleFormatter json(SampleFormat::Json, bms::Level::Raw, false);
  const auto j = nlohmann::json::parse(json.sample(eyeSample(12.3, std::nan("")), std::nullopt));
  EXPECT_EQ(j["record"], 7);
  EXPECT_EQ(j["frame"], 42);
  EXPECT_EQ(j["time_of_day"], "10:00:01.23");
  EXPECT_EQ(j["cause"], "poll");
  EXPECT_EQ(j["stale"], nlohmann::json::array({"EYE"}));
  EXPECT_DOUBLE_EQ(j["values"]["EYE.eye.center.x"].get<double>(), 12.3);
  EXPECT_TRUE(j["values"]["EYE.eye.azimuth"].is_null());
  EXPECT_FALSE(j.contains("latency_ms"));
  const auto c = nlohmann::json::parse(*json.calibration(eyeCalibration()));
  EXPECT_EQ(c["type"], "calibration");
  EXPECT_EQ(c["parts"], "EYE");
  EXPECT_DOUBLE_EQ(c["limits"]["EYE.eye.elevation"][1].get<double>(), 10.0);
  EXPECT_EQ(json.sample(eyeSample(1, 1), std::nullopt).find('\n'), std::string::npos);
}

TEST(SampleFormat, TextNamesEveryValueAndTheLatency) {
  SampleFormatter text(SampleFormat::Text, bms::Level::Raw, true);
  const std::string line = text.sample(eyeSample(12.3, 4), Duration{2'500'000});
  EXPECT_EQ(
      line.rfind("#7 frame 42 10:00:01.23 poll stale EYE latency 2.500 ms  EYE.eye.center.x=12.3",
                 0),
      0U)
      << line;
  SampleFormatter velocity(SampleFormat::Text, bms::Level::Velocity, false);
  EXPECT_NE(velocity.sample(eyeSample(1, 1), std::nullopt).find("(no velocity yet)"),
            std::string::npos);
}

TEST(LocalMidnight, IsTheLastMidnightOfTheLocalClock) {
  // In UTC, midnight is a whole number of days of wall-clock time.
  const char* old = std::getenv("TZ");
  const std::string saved = old ? old : "";
  ::setenv("TZ", "UTC", 1);
  ::tzset();
  const Instant now{std::chrono::seconds(1000)};
  const auto wall = std::chrono::system_clock::now();
  const Instant midnight = localMidnight(now);
  const Duration sinceMidnight = now - midnight;
  EXPECT_GE(sinceMidnight, Duration{});
  EXPECT_LT(sinceMidnight, std::chrono::hours(24));
  const auto wallSinceMidnight = wall.time_since_epoch() % std::chrono::hours(24);
  EXPECT_LT(std::chrono::abs(sinceMidnight - std::chrono::duration_cast<Duration>(wallSinceMidnight)), std::chrono::seconds(1));
  if (old) {
    ::setenv("TZ", saved.c_str(), 1);
  } else {
    ::unsetenv("TZ");
  }
  ::tzset();
}

}  // namespace
}  // namespace director::server
