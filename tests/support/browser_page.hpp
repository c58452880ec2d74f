// SPDX-License-Identifier: MIT
/// @file
/// @brief What the headless-Chromium page tests share (label `browser`): the folder their
///        screenshots go to, and an evaluation in the page that fails the test with the reason
///        and the page's console. The test target defines DIRECTOR_TEST_OUTPUT.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/chromium.hpp"

namespace director::testing {

/// build/test-output/, made if missing.
inline std::filesystem::path testOutputDir() {
  const std::filesystem::path dir = DIRECTOR_TEST_OUTPUT;
  std::filesystem::create_directories(dir);
  return dir;
}

/// The page's console lines, one per indented line, for a failure message.
inline std::string joinedConsole(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

/// Evaluates `js` in the page; on failure the test fails with the reason and the console.
inline nlohmann::json evaluateOrFail(Chromium& browser, const std::string& js,
                                     std::chrono::milliseconds timeout) {
  std::string why;
  auto v = browser.evaluate(js, timeout, &why);
  EXPECT_TRUE(v.has_value()) << js << "\n  -> " << why
                             << "\n  console:" << joinedConsole(browser.console());
  return v.value_or(nlohmann::json());
}

}  // namespace director::testing
