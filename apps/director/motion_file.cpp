// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements motion_file.hpp: A body motion script named on the command line.
#include "apps/director/motion_file.hpp"

#include <spdlog/spdlog.h>

#include "core/bms/recording.hpp"
#include "core/motion/gestures.hpp"
#include "io/file.hpp"

namespace director::app {

std::string readMotionFile(const std::filesystem::path& path, Status& status) {
  std::string text = io::readTextFile(path, status, io::kMaxRecordingFileBytes);
  if (status && text.size() > io::kMaxTextFileBytes && !text.starts_with(bms::kRecordingMagic)) {
    // Not a recording: a motion script, held to the text limit.
    status = {Errc::InvalidArgument,
              path.string() + " is " + std::to_string(text.size()) + " bytes: larger than the " +
                  std::to_string(io::kMaxTextFileBytes >> 20) +
                  " MiB a motion script may have (a body-data recording may have " +
                  std::to_string(io::kMaxRecordingFileBytes >> 20) + " MiB)"};
    return {};
  }
  return text;
}

bool loadMotionScript(const std::string& nameOrPath, motion::MotionScript* out, std::string* what) {
  std::string source;
  if (const auto builtin = motion::builtinScriptText(nameOrPath)) {
    source = *builtin;
    *what = "built-in " + nameOrPath;
  } else {
    Status status;
    source = readMotionFile(nameOrPath, status);
    if (!status) {
      spdlog::error("{} (and no built-in motion is called '{}': {})", status.reason(), nameOrPath,
                    motion::builtinScriptList());
      return false;
    }
    *what = nameOrPath;
  }
  const Status s = motion::MotionScript::parse(source, out);
  if (!s) {
    spdlog::error("{}: {}", *what, s.reason());
    return false;
  }
  return true;
}

}  // namespace director::app
