// SPDX-License-Identifier: MIT
/// @file
/// @brief A scenario with everything it names read and parsed: the rig
///        file, the motion script, the transcript, the calibration. The one
///        place of scenario/ that opens files (through io/file.hpp).
#pragma once
#include <filesystem>
#include <string>

#include "core/body/calibration.hpp"
#include "core/motion/script.hpp"
#include "core/segment/segmenter.hpp"
#include "rig/rig_file.hpp"
#include "scenario/scenario_file.hpp"

namespace director::scenario {

struct LoadedScenario {
  Scenario scenario;
  rig::RigFile rig;
  motion::MotionScript motion;
  body::SubjectCalibration calibration;
  /// The segmenter of the run (the scenario's `segmenter:`, or the thesis's).
  segment::SegmenterConfig segmenter;
  std::filesystem::path file;  ///< the scenario file as given
};

/// Reads and parses `path` and every file it names (relative to its folder).
/// Errors name the file, line and field at fault.
[[nodiscard]] Status loadScenario(const std::filesystem::path& path, LoadedScenario* out);

/// The same from scenario text already read (`fileName` for messages,
/// `dir` for the files it names).
[[nodiscard]] Status loadScenarioText(std::string_view text, const std::filesystem::path& fileName,
                                      LoadedScenario* out);

/// Replaces the scenario's rig by `rigPath` (--against-rig): its devices are
/// opened on their own links (not forced to emulators).
[[nodiscard]] Status replaceRig(const std::filesystem::path& rigPath, LoadedScenario* out);

}  // namespace director::scenario
