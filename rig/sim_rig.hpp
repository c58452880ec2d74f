// SPDX-License-Identifier: MIT
/// @file
/// @brief A whole rig in virtual time: the emulators (EmulatedRig) and the
///        drivers (DeviceLayer) joined by one link::SimWire per RS-232 link.
///        What the rig tests and the scenario bench (issue 9) run.
///
/// Every device of the rig is emulated here whatever its link string says
/// (a SimWire stands in for the cable). The wires are exposed for line
/// faults (drop, flip, garbage, stall, hang-up), the device models for
/// device faults.
#pragma once

#include <memory>
#include <vector>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "rig/device_layer.hpp"
#include "rig/emulated_rig.hpp"

namespace director::rig {

class SimRig {
 public:
  /// Builds wires, emulators and device layer; nothing runs until start().
  /// `subject` must outlive the rig.
  SimRig(VirtualScheduler& scheduler, const RigFile& rig, const motion::ScriptedSubject& subject,
         body::SubjectCalibration calibration, std::uint64_t seed = 1);
  ~SimRig();
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  /// Starts the device layer (the emulators are powered from construction).
  Status start();
  void stop();
  /// Runs virtual time until every device of the rig is fresh (has
  /// delivered within its stale time) and a frame is published, or `limit`
  /// passes. True when it did. Works for partial rigs too: the parts of a
  /// device the rig does not have stay stale.
  bool runUntilStreaming(Duration limit = std::chrono::seconds(30));

  [[nodiscard]] DeviceLayer& layer() { return *layer_; }
  [[nodiscard]] EmulatedRig& emulators() { return *emulated_; }
  [[nodiscard]] const RigFile& rigFile() const { return rig_; }

  /// The flock's wires in FlockSpec link order; nullptr for absent devices.
  [[nodiscard]] link::SimWire* flockWire(std::size_t i = 0);
  [[nodiscard]] link::SimWire* gloveWire(body::Side side);
  [[nodiscard]] link::SimWire* eyeWire();
  /// The wire of a device (the first flock wire for the flock).
  [[nodiscard]] link::SimWire* wire(DeviceId id);

 private:
  VirtualScheduler& scheduler_;
  RigFile rig_;
  std::vector<std::unique_ptr<link::SimWire>> flockWires_;
  std::array<std::unique_ptr<link::SimWire>, body::kSideCount> gloveWires_;
  std::unique_ptr<link::SimWire> eyeWire_;
  std::unique_ptr<EmulatedRig> emulated_;
  std::unique_ptr<DeviceLayer> layer_;
};

}  // namespace director::rig
