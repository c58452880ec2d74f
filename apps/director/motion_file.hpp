// SPDX-License-Identifier: MIT
/// @file
/// @brief A body motion named on the command line: a built-in's name
///        (`director motion list`), a YAML motion script or a body-data
///        recording.
#pragma once

#include <filesystem>
#include <string>

#include "core/motion/script.hpp"
#include "core/status.hpp"

namespace director::app {

/// Loads `nameOrPath`; on failure logs why and returns false. `what`
/// receives "built-in NAME" or the path, for messages.
bool loadMotionScript(const std::string& nameOrPath, motion::MotionScript* out, std::string* what);

/// A motion file's bytes: a motion script, text of at most
/// io::kMaxTextFileBytes (yaml-cpp's memory), or a body-data recording (it
/// starts with the recording's magic line) of at most
/// io::kMaxRecordingFileBytes. Errors as io::readFile's, naming the path.
[[nodiscard]] std::string readMotionFile(const std::filesystem::path& path, Status& status);

}  // namespace director::app
