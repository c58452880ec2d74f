// SPDX-License-Identifier: MIT
/// @file
/// @brief A body motion script named on the command line: a built-in's
///        name (`director motion list`) or a YAML file.
#pragma once

#include <string>

#include "core/motion/script.hpp"

namespace director::app {

/// Loads `nameOrPath`; on failure logs why and returns false. `what`
/// receives "built-in NAME" or the path, for messages.
bool loadMotionScript(const std::string& nameOrPath, motion::MotionScript* out, std::string* what);

}  // namespace director::app
