// SPDX-License-Identifier: MIT
/// @file
/// @brief The rig file, motion and calibration shared by `serve` and `live`
///        (rig_setup.hpp).
#include "apps/director/rig_setup.hpp"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "apps/director/motion_file.hpp"
#include "core/body/calibration.hpp"
#include "io/file.hpp"
#include "server/bms_client.hpp"

namespace director::app {

bool prepareRig(const RigSetupOptions& o, RigSetup* out) {
  Status status;
  const std::string text = io::readTextFile(o.rig, status);
  if (!status) {
    spdlog::error("--rig: {}", status.reason());
    return false;
  }
  if (Status s = rig::parseRigFile(text, o.rig, &out->rigFile); !s) {
    spdlog::error("{}", s.reason());
    return false;
  }
  rig::RigFile& rigFile = out->rigFile;
  if (o.emulate) rigFile.forceEmulators();

  motion::MotionScript script;
  if (!loadMotionScript(o.motion, &script, &out->motionName)) return false;
  out->subject.emplace(motion::ScriptedSubject::nominal(rigFile.body, script));

  out->anyEmulated = false;
  for (const auto& [device, link] : rigFile.links())
    out->anyEmulated = out->anyEmulated || rig::isEmulator(link);
  std::string calibrationPath = o.calibration;
  if (calibrationPath.empty() && rigFile.calibrationFile) {
    const std::filesystem::path p(*rigFile.calibrationFile);
    calibrationPath =
        p.is_absolute() ? p.string() : (std::filesystem::path(o.rig).parent_path() / p).string();
  }
  out->calibration = out->anyEmulated ? out->subject->model().subject()
                                      : body::SubjectCalibration::nominal(rigFile.body);
  out->calibrationName = out->anyEmulated ? "the emulated subject's" : "nominal";
  if (!calibrationPath.empty()) {
    const std::string c = io::readTextFile(calibrationPath, status);
    if (!status) {
      spdlog::error("calibration: {}", status.reason());
      return false;
    }
    body::SubjectCalibration parsed;
    if (Status s =
            body::parseCalibration(c, body::SubjectCalibration::nominal(rigFile.body), &parsed);
        !s) {
      spdlog::error("{}: {}", calibrationPath, s.reason());
      return false;
    }
    out->calibration = parsed;
    out->calibrationName = calibrationPath;
  }
  return true;
}

std::string modelUpdateText(const rig::RigFile& rig) {
  return rig.modelUpdate.mode == rig::UpdateMode::Fixed
             ? fmt::format("a fixed {} Hz cycle", rig.modelUpdate.hz)
             : fmt::format("on each sample (~{} frames/s)", rig.frameRateHz());
}

std::string deviceStatusLine(const rig::DeviceStatus& s) {
  const device::Counters& c = s.counters;
  return fmt::format(
      "status {}: {}{}, {:.1f} Hz, records {}, resyncs {}, discarded {}, resets {}, "
      "lost {}, watchdog {}",
      s.name, s.state.empty() ? "-" : s.state, s.stale ? " (stale)" : "", s.rateHz, c.records,
      c.resyncs, c.bytesDiscarded, c.reinitialisations, c.recordsLost, c.watchdogExpiries);
}

}  // namespace director::app
