// SPDX-License-Identifier: MIT
/// @file
/// @brief Body samples as text, CSV (named columns) or JSON lines: what
///        `director client` prints and `director convert` writes
///        (columns: docs/bodydata-format.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/bms/client_session.hpp"

namespace director::server {

enum class SampleFormat { Text, Csv, Json };
[[nodiscard]] std::optional<SampleFormat> parseSampleFormat(std::string_view name);

class SampleFormatter {
 public:
  /// `latency`: add a latency column/field (a shared clock makes it real).
  SampleFormatter(SampleFormat format, bms::Level level, bool latency)
      : format_(format), level_(level), latency_(latency) {}

  /// What to print when a calibration block arrives: the CSV column line
  /// (once; a later calibration with other parts is an error for CSV,
  /// returned as nullopt), a JSON object, or a text summary.
  [[nodiscard]] std::optional<std::string> calibration(const bms::Calibration& calibration);
  /// One line for one sample (no newline). `latency` is received minus
  /// model-updated, when known.
  [[nodiscard]] std::string sample(const bms::BodySample& sample,
                                   std::optional<Duration> latency) const;

 private:
  SampleFormat format_;
  bms::Level level_;
  bool latency_;
  std::optional<body::PartMask> csvMask_;
};

/// The CSV column names for `mask` (time columns, then body::fieldName per
/// value in data order).
[[nodiscard]] std::string csvHeader(body::PartMask mask, bool latency);

}  // namespace director::server
