// SPDX-License-Identifier: MIT
/// @file
/// @brief Scratch files for tests that write to disk: one directory per
///        test program and process, so parallel CTest runs never share one.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace director::testing {

/// `name` in <temp>/director-<program>-test-<pid>/, the directory created.
inline std::filesystem::path tempFile(std::string_view program, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("director-" + std::string(program) + "-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace director::testing
