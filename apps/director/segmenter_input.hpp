// SPDX-License-Identifier: MIT
/// @file
/// @brief A segmenter file named on the command line (`--segmenter FILE` of
///        `director direct`, `live` and `analyze`): read and parsed in one
///        place, so the three commands accept the same files with the same
///        messages (docs/segmenter-file.md).
#pragma once

#include <string>

#include "core/segment/segmenter.hpp"
#include "core/status.hpp"

namespace director::app {

/// Reads and parses `path` into *out (fields the file leaves out keep *out's
/// values). On failure *out is unchanged and the status names the file, and
/// the line and field where the file is wrong.
[[nodiscard]] Status readSegmenterFile(const std::string& path, segment::SegmenterConfig* out);

}  // namespace director::app
