// SPDX-License-Identifier: MIT
/// @file
/// @brief The client side: the three levels of access (protocol § 10) and the protocol order a
///        client checks.
#include <gtest/gtest.h>

#include <cmath>

#include "core/bms/client_session.hpp"
#include "core/bms/values.hpp"

namespace director::bms {
namespace {

constexpr body::Field kEyeX{body::FieldKind::Position,
                            static_cast<std::uint8_t>(body::Point::EyeCenter), 0};
constexpr body::Field kAzimuth{body::FieldKind::Angle,
                               static_cast<std::uint8_t>(body::Dof::EyeAzimuth), 0};

DataRecord eyeRecord(std::uint32_t frame, double seconds, double x, double azimuth) {
  body::BodyFrame f;
  f.position(body::Point::EyeCenter) = {x, 0, 0};
  f.angle(body::Dof::EyeAzimuth) = azimuth;
  DataRecord r;
  r.frameSequence = frame;
  r.recordSequence = frame;
  r.mask = body::kMaskEYE;
  r.modelUpdatedAt = Instant{fromSeconds(seconds)};
  quantizeFrame(f, body::kMaskEYE, r.values);
  return r;
}

TEST(Levels, RawVelocityAndAccelerationOfAParabola) {
  // x(t) = 500 t^2 cm on an uneven time grid: v = 1000 t, a = 1000.
  Differentiator d;
  const std::vector<double> times = {0.0, 0.1, 0.25, 0.3, 0.5, 0.6};
  std::vector<BodySample> samples;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    samples.push_back(
        d.make(eyeRecord(static_cast<std::uint32_t>(i + 1), t, 500 * t * t, 0), Instant{}));
  }
  EXPECT_NEAR(*samples[4].value(kEyeX), 125.0, 1e-9);
  EXPECT_FALSE(samples[0].value(kEyeX, Level::Velocity));
  EXPECT_FALSE(samples[1].value(kEyeX, Level::Acceleration));
  ASSERT_TRUE(samples[1].value(kEyeX, Level::Velocity));
  for (std::size_t i = 1; i < samples.size(); ++i) {
    // A backward difference is the velocity at the interval's midpoint;
    // 0.1 cm quantisation over 50 ms is at most 2 cm/s off.
    const double mid = (times[i] + times[i - 1]) / 2;
    EXPECT_NEAR(*samples[i].value(kEyeX, Level::Velocity), 1000 * mid, 2.0) << i;
  }
  for (std::size_t i = 2; i < samples.size(); ++i) {
    EXPECT_NEAR(*samples[i].value(kEyeX, Level::Acceleration), 1000.0, 50.0) << i;
  }
  // The formula itself, on the quantised values: (31.3 - 5.0) / 0.15.
  EXPECT_NEAR(*samples[2].value(kEyeX, Level::Velocity), (31.3 - 5.0) / 0.15, 1e-9);
}

TEST(Levels, AngleDifferencesWrapAtPlusMinus180) {
  Differentiator d;
  (void)d.make(eyeRecord(1, 0.0, 0, 179.0), Instant{});
  const auto s = d.make(eyeRecord(2, 0.1, 0, -179.0), Instant{});
  EXPECT_NEAR(*s.value(kAzimuth, Level::Velocity), 20.0, 1e-9);  // +2 degrees in 0.1 s
  const auto back = d.make(eyeRecord(3, 0.2, 0, 179.0), Instant{});
  EXPECT_NEAR(*back.value(kAzimuth, Level::Velocity), -20.0, 1e-9);
  EXPECT_NEAR(*back.value(kAzimuth, Level::Acceleration), -400.0, 1e-6);
}

TEST(Levels, ARepeatedUpdateKeepsItsDerivatives) {
  Differentiator d;
  (void)d.make(eyeRecord(1, 0.0, 0, 0), Instant{});
  const auto a = d.make(eyeRecord(2, 0.1, 1, 0), Instant{});
  const auto again = d.make(eyeRecord(2, 0.1, 1, 0), Instant{});  // two POLLs, one update
  EXPECT_EQ(again.velocity, a.velocity);
  const auto next = d.make(eyeRecord(3, 0.2, 2, 0), Instant{});
  EXPECT_NEAR(*next.value(kEyeX, Level::Velocity), 10.0, 1e-9);
  EXPECT_NEAR(*next.value(kEyeX, Level::Acceleration), 0.0, 1e-9);
}

TEST(Levels, NaNPropagatesAndMaskChangesReset) {
  Differentiator d;
  (void)d.make(eyeRecord(1, 0.0, 0, std::nan("")), Instant{});
  const auto s = d.make(eyeRecord(2, 0.1, 1, 5), Instant{});
  EXPECT_TRUE(std::isnan(*s.value(kAzimuth, Level::Velocity)));
  DataRecord head;
  head.frameSequence = 3;
  head.mask = body::kMaskHED;
  head.values.assign(12, 0);
  head.modelUpdatedAt = Instant{fromSeconds(0.2)};
  const auto h = d.make(head, Instant{});
  EXPECT_TRUE(h.velocity.empty());
  EXPECT_FALSE(h.value(kEyeX));
}

TEST(Levels, FrameAtALevelFillsOnlyTheMaskedParts) {
  Differentiator d;
  const auto s = d.make(eyeRecord(1, 0.0, 12.3, 4.5), Instant{});
  const body::BodyFrame f = s.frame();
  EXPECT_DOUBLE_EQ(f.position(body::Point::EyeCenter).x(), 12.3);
  EXPECT_DOUBLE_EQ(f.angle(body::Dof::EyeAzimuth), 4.5);
  EXPECT_TRUE(std::isnan(f.angle(body::Dof::LeftElbowFlex)));
  EXPECT_DOUBLE_EQ(*s.angleDeg(body::Dof::EyeAzimuth), 4.5);
  EXPECT_FALSE(s.angleDeg(body::Dof::LeftElbowFlex));
  EXPECT_EQ(parseLevel("velocity"), Level::Velocity);
  EXPECT_FALSE(parseLevel("jerk"));
}

struct Recorder {
  ClientSession session{
      SessionConfig{body::kMaskEYE, 0, Mode::Polled},
      {[this](const Welcome&) { ++welcomes; }, [this](const Calibration&) { ++calibrations; },
       [this](const BodySample&) { ++samples; }, [this](const Status& s) { ended = s; }}};
  int welcomes = 0, calibrations = 0, samples = 0;
  std::optional<Status> ended;
  void feed(const ServerMessage& m) { session.onBytes(encode(m), Instant{}); }
};

Calibration eyeCalibration() {
  Calibration c;
  c.config = {body::kMaskEYE, 0, Mode::Polled};
  c.limits.assign(5, Limit{});
  return c;
}

TEST(ClientSession, FollowsWelcomeCalibrationData) {
  Recorder r;
  r.feed(Welcome{});
  r.feed(eyeCalibration());
  r.feed(eyeRecord(1, 0.0, 1, 1));
  auto gap = eyeRecord(2, 0.1, 1, 1);
  gap.recordSequence = 5;
  r.feed(gap);
  EXPECT_EQ(r.welcomes, 1);
  EXPECT_EQ(r.calibrations, 1);
  EXPECT_EQ(r.samples, 2);
  EXPECT_EQ(r.session.stats().recordsMissed, 3U);
  EXPECT_FALSE(r.ended);
}

TEST(ClientSession, OutOfOrderMessagesEndTheSession) {
  {
    Recorder r;
    r.feed(eyeCalibration());
    ASSERT_TRUE(r.ended);
    EXPECT_EQ(r.ended->code(), Errc::Protocol);
  }
  {
    Recorder r;
    r.feed(Welcome{});
    r.feed(eyeRecord(1, 0, 0, 0));
    ASSERT_TRUE(r.ended);
    EXPECT_NE(r.ended->reason().find("before CALIBRATION"), std::string::npos);
  }
  {
    Recorder r;
    r.feed(Welcome{});
    r.feed(eyeCalibration());
    DataRecord head;
    head.mask = body::kMaskHED;
    head.values.assign(12, 0);
    r.feed(head);
    ASSERT_TRUE(r.ended);
    EXPECT_NE(r.ended->reason().find("HED"), std::string::npos) << r.ended->reason();
  }
  {
    Recorder r;
    Welcome w;
    w.version = 2;
    r.feed(w);
    ASSERT_TRUE(r.ended);
    EXPECT_NE(r.ended->reason().find("version 2"), std::string::npos);
  }
}

TEST(ClientSession, ServerErrorEndsWithItsReason) {
  Recorder r;
  r.feed(ErrorMessage{ErrorCode::ServerFull, "server full: 32 clients"});
  ASSERT_TRUE(r.ended);
  EXPECT_EQ(r.ended->code(), Errc::Closed);
  EXPECT_EQ(r.ended->reason(), "server closed the session (server-full): server full: 32 clients");
  r.feed(Welcome{});  // ignored after the end
  EXPECT_EQ(r.welcomes, 0);
}

TEST(ClientSession, GarbageFromTheServerIsAProtocolError) {
  Recorder r;
  r.session.onBytes(*bytes::fromHex("48 54 54 50 2F 31"), Instant{});
  ASSERT_TRUE(r.ended);
  EXPECT_EQ(r.ended->code(), Errc::Protocol);
}

}  // namespace
}  // namespace director::bms
