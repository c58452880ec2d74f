// SPDX-License-Identifier: MIT
/// @file
/// @brief A small body-data recording written the way `director record`
///        writes one (header, CALIBRATION, DATA entries whose values are a
///        known function of the record number), for the recording-file and
///        command-line tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "core/bms/values.hpp"
#include "server/recording_file.hpp"
#include "tests/core/bms/synthetic.hpp"

namespace director::testing {

inline constexpr body::PartMask kRecordingMask = body::kMaskRA | body::kMaskRH;

inline bytes::Bytes calibrationMessage() {
  bms::Calibration c;
  c.config = {kRecordingMask, 100'000, bms::Mode::Stream};
  c.limits = bms::calibrationLimits(bms::testing::testInfo().ranges, kRecordingMask);
  return bms::encode(c);
}

/// DATA record `n`, updated at n × 10 ms.
inline bytes::Bytes dataMessage(std::uint32_t n) {
  bms::DataRecord d;
  d.frameSequence = n;
  d.recordSequence = n;
  d.mask = kRecordingMask;
  d.modelUpdatedAt = Instant{std::chrono::milliseconds(10 * n)};
  d.sentAt = d.modelUpdatedAt;
  d.values = bms::testing::expectedValues(n, kRecordingMask);
  return bms::encode(d);
}

/// Writes a header, the calibration (unless `withCalibration` is false) and
/// `records` DATA entries; returns the file offsets where each entry ends.
inline std::vector<std::uintmax_t> writeTestRecording(const std::filesystem::path& path,
                                                      std::uint32_t records,
                                                      bool withCalibration = true) {
  Status status;
  auto writer =
      server::RecordingWriter::create(path, {{"rig", "thesis"}, {"created-by", "test"}}, status);
  EXPECT_TRUE(status) << status.toString();
  std::vector<std::uintmax_t> ends;
  if (withCalibration) {
    EXPECT_TRUE(writer->append(Instant{}, calibrationMessage()));
    ends.push_back(std::filesystem::file_size(path));
  }
  for (std::uint32_t n = 1; n <= records; ++n) {
    EXPECT_TRUE(writer->append(Instant{std::chrono::milliseconds(10 * n + 1)}, dataMessage(n)));
    ends.push_back(std::filesystem::file_size(path));
  }
  EXPECT_TRUE(writer->close());
  EXPECT_EQ(writer->entries(), records + (withCalibration ? 1U : 0U));
  return ends;
}

}  // namespace director::testing
