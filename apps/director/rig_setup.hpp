// SPDX-License-Identifier: MIT
/// @file
/// @brief What `director serve` and `director live` both do before a rig
///        runs: the rig file (all devices emulated with --emulate), the
///        emulated subject's motion, the body model's calibration, and one
///        status line per device (the --listen address: listen.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/motion/scripted_subject.hpp"
#include "rig/device_layer.hpp"
#include "rig/rig_file.hpp"

namespace director::app {

struct RigSetupOptions {
  std::string rig;              ///< the rig file
  bool emulate = false;         ///< every device on a built-in emulator
  std::string motion = "idle";  ///< built-in motion or motion-script file
  std::string calibration;      ///< overrides the rig file's `calibration:`
};

struct RigSetup {
  rig::RigFile rigFile;
  std::optional<motion::ScriptedSubject> subject;  ///< set by prepareRig
  body::SubjectCalibration calibration;
  std::string calibrationName;  ///< "nominal", "the emulated subject's" or the file
  std::string motionName;       ///< "built-in NAME" or the motion file
  bool anyEmulated = false;
};

/// Reads and checks everything; on failure logs why (naming the file and
/// line) and returns false. The calibration is --calibration, else the rig
/// file's, else (emulated devices) the emulated subject's own, else the
/// rig's nominal subject.
bool prepareRig(const RigSetupOptions& options, RigSetup* out);

/// How the rig's model updates, for the start-up log line: "a fixed 100 Hz
/// cycle" or "on each sample (~630 frames/s)".
[[nodiscard]] std::string modelUpdateText(const rig::RigFile& rig);

/// "status flock: streaming, 100.0 Hz, records ..., resyncs ..., ..."
[[nodiscard]] std::string deviceStatusLine(const rig::DeviceStatus& s);

}  // namespace director::app
