// SPDX-License-Identifier: MIT
/// @file
/// @brief The bench's reports, as plain functions of a RunResult: text out,
///        no files (the caller writes them; writeReports() in report_files.hpp).
///
/// - reportJson: every figure, check, utterance, segment, decision and bee
///   command. The machine-dependent figures sit under "wall" only, so two
///   virtual runs of one scenario and seed give the same text outside it.
/// - junitXml: one <testcase> per check (skipped ones as <skipped/>), for CI.
/// - indexHtml: one self-contained page with inline SVG plots (no scripts).
/// - goldenText: the parts of a run a golden file pins: the bee command log,
///   the segments and each check's verdict, without timing noise.
#pragma once
#include <string>

#include "scenario/run_result.hpp"

namespace director::scenario {

[[nodiscard]] std::string reportJson(const RunResult& result);
[[nodiscard]] std::string junitXml(const RunResult& result);
[[nodiscard]] std::string indexHtml(const RunResult& result);
[[nodiscard]] std::string goldenText(const RunResult& result);

/// "elapsed  12.0/40.0 s  flock 100.0 Hz  glove-left 85.1 Hz ...  assertions 11" while
/// running (the assertions still to judge), "... checks 20/21" once judged.
[[nodiscard]] std::string progressLine(const RunResult& partial, double elapsedSeconds);

/// XML text escaping (&, <, >, ", ').
[[nodiscard]] std::string xmlEscape(std::string_view text);

}  // namespace director::scenario
