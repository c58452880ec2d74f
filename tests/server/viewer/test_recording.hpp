// SPDX-License-Identifier: MIT
/// @file
/// @brief Body-data recordings made in a test, in virtual time: a still
///        subject whose left arm flaps when told, written as `director
///        record` writes them (docs/bodydata-format.md). Used by the
///        DataView, analyzer and browser tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "core/body/kinematics.hpp"
#include "server/recording_file.hpp"
#include "tests/support/temp_file.hpp"

namespace director::testing {

inline constexpr Instant kRecorded{std::chrono::seconds(5000)};  // the recording's own clock

/// A flap of the left shoulder: ±amplitude about 60° at frequency.
struct ShoulderFlap {
  double startS = 2.0;
  double lengthS = 3.0;
  double amplitudeDeg = 30.0;
  double frequencyHz = 2.0;
};

/// `seconds` at 100 Hz: still, with the flaps (by default: 8 s, the left
/// arm flapping from 2 s to 5 s, ±30° about 60° at 2 Hz).
inline std::vector<body::BodyFrame> flapFrames(double seconds = 8.0,
                                               std::vector<ShoulderFlap> flaps = {{}}) {
  std::vector<body::BodyFrame> frames;
  const auto dims = body::BodyDimensions::fromStature(175);
  const int n = static_cast<int>(std::lround(seconds * 100.0));
  for (int i = 0; i < n; ++i) {
    const double t = i / 100.0;
    body::Posture p;
    p.torsoPositionCm = body::Vec3(60, 0, 0);
    double angle = 60.0;
    for (const ShoulderFlap& f : flaps)
      if (t >= f.startS && t < f.startS + f.lengthS)
        angle += f.amplitudeDeg * std::sin(2 * body::kPi * f.frequencyHz * (t - f.startS));
    p.angle(body::Dof::LeftShoulderElevation) = angle;
    body::BodyFrame f;
    body::fillFrame(body::canonicalPosture(p), body::forwardKinematics(p, dims), f);
    f.sequence = static_cast<std::uint64_t>(i + 1);
    f.updatedAt = kRecorded + std::chrono::milliseconds(10 * i);
    frames.push_back(f);
  }
  return frames;
}

/// Writes `frames` as a recording at `path`.
inline std::filesystem::path writeRecordingAt(const std::filesystem::path& path,
                                              const std::vector<body::BodyFrame>& frames) {
  using namespace std::chrono_literals;
  Status status;
  auto writer = server::RecordingWriter::create(
      path, {{"rig", "thesis"}, {"subject", "test"}, {"model-rate-mhz", "100000"}}, status);
  EXPECT_TRUE(status) << status.toString();
  bms::Calibration c;
  c.config = {body::kMaskAll, 100'000, bms::Mode::Stream};
  c.limits = bms::calibrationLimits(bms::Ranges{}, body::kMaskAll);
  EXPECT_TRUE(writer->append(kRecorded, bms::encode(c)));
  for (const body::BodyFrame& f : frames) {
    bms::DataRecord d;
    d.frameSequence = static_cast<std::uint32_t>(f.sequence);
    d.recordSequence = static_cast<std::uint32_t>(f.sequence);
    d.mask = body::kMaskAll;
    d.modelUpdatedAt = f.updatedAt;
    d.timestamp = bms::timestampOf(f.updatedAt, kTimeZero);
    bms::quantizeFrame(f, d.mask, d.values);
    EXPECT_TRUE(writer->append(f.updatedAt + 1ms, bms::encode(d)));
  }
  EXPECT_TRUE(writer->close());
  return path;
}

/// The same in the test's temporary folder.
inline std::filesystem::path writeRecording(const std::string& name,
                                            const std::vector<body::BodyFrame>& frames) {
  return writeRecordingAt(tempFile("viewer", name), frames);
}

}  // namespace director::testing
