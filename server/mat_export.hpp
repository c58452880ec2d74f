// SPDX-License-Identifier: MIT
/// @file
/// @brief A body-data recording as a MATLAB v5 MAT file (libmatio), the form the thesis's
///        analyzer read (3.4.1): one variable per body part with its values, channel names and
///        units, plus the time base (docs/bodydata-format.md § MAT export).
///
/// Variables (N = DATA records in the file):
/// - `time`: N×1, seconds of each record's model update since the first;
/// - one struct per part the recording carries, named as on the wire
///   (`LA`, `LH`, `RA`, `RH`, `EYE`, `HED`, `TOR`), with fields
///   `values` (N×k double, NaN where a record did not carry the part),
///   `names` (1×k cell of char: "LA.shoulder.elevation", the CSV's column
///   names), `units` (1×k cell: "cm", "deg", "1" for unit-vector
///   components; per second and per second squared at the velocity and
///   acceleration levels) and `stale` (N×1, 1 where the record marked the
///   part stale);
/// - `info`: a struct of char fields: the recording's header (keys made
///   valid MATLAB names), `level`, and `source` (the recording's path).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/bms/client_session.hpp"
#include "core/status.hpp"

namespace director::server {

struct MatExportSummary {
  std::uint64_t rows = 0;
  std::uint32_t parts = 0;               ///< PartMask of the variables written
  std::optional<std::string> tornTail;   ///< the recording ended at a torn tail
};

/// Writes `recording` as a MAT file at `out` (replaced). InvalidArgument
/// if the input is not a recording or holds no DATA; IoError otherwise.
[[nodiscard]] Status exportMat(const std::filesystem::path& recording,
                               const std::filesystem::path& out, bms::Level level,
                               MatExportSummary* summary);

}  // namespace director::server
