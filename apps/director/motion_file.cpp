// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements motion_file.hpp: A body motion script named on the command line.
#include "apps/director/motion_file.hpp"

#include <spdlog/spdlog.h>

#include "core/motion/gestures.hpp"
#include "io/file.hpp"

namespace director::app {

bool loadMotionScript(const std::string& nameOrPath, motion::MotionScript* out, std::string* what) {
  std::string source;
  if (const auto builtin = motion::builtinScriptText(nameOrPath)) {
    source = *builtin;
    *what = "built-in " + nameOrPath;
  } else {
    Status status;
    source = io::readTextFile(nameOrPath, status);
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
