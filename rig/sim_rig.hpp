// SPDX-License-Identifier: MIT
/// @file
/// @brief A whole rig in virtual time: the emulators (EmulatedRig) and the
///        drivers (DeviceLayer) joined by one link::SimWire per RS-232 link.
///        What the rig tests and the scenario bench run.
///
/// Every device of the rig is emulated here whatever its link string says
/// (a SimWire stands in for the cable). The wires are exposed for line
/// faults (drop, flip, garbage, stall, hang-up), the emulated devices for
/// device faults.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "rig/device_layer.hpp"
#include "rig/emulated_rig.hpp"
#include "rig/rig_facade.hpp"

namespace director::rig {

class SimRig final : public RigFacade {
 public:
  /// Builds wires, emulators and device layer; nothing runs until start().
  /// `subject` must outlive the rig.
  SimRig(VirtualScheduler& scheduler, const RigFile& rig, const motion::ScriptedSubject& subject,
         body::SubjectCalibration calibration, std::uint64_t seed = 1);
  ~SimRig() override;
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  /// Starts the device layer (the emulators are powered from construction).
  Status start() override;
  void stop() override;
  /// Runs virtual time until every device of the rig is fresh (has
  /// delivered within its stale time) and a frame is published, or `limit`
  /// passes. True when it did. Works for partial rigs too: the parts of a
  /// device the rig does not have stay stale.
  bool runUntilStreaming(Duration limit = std::chrono::seconds(30));

  [[nodiscard]] DeviceLayer& layer() override { return *layer_; }
  [[nodiscard]] EmulatedRig& emulators() override { return *emulated_; }
  [[nodiscard]] const RigFile& rigFile() const { return rig_; }

  /// The wire of a link by its name ("flock-2", "glove-left"), or of a
  /// device's first link by the device's name ("flock"); nullptr if none.
  [[nodiscard]] link::SimWire* wire(std::string_view name) override;

  // RigFacade: virtual time, in 10 ms steps while waiting; the BMS client
  // is the sans-I/O server and client sessions of core/bms joined in memory.
  [[nodiscard]] Executor& executor() override { return scheduler_; }
  bool runUntil(const std::function<bool()>& done, Duration limit) override;
  void runUntil(Instant end) override;
  [[nodiscard]] std::string_view timeBase() const override { return "virtual time"; }
  [[nodiscard]] std::unique_ptr<BmsConnection> connect(const bms::SessionConfig& config,
                                                       bms::ClientSession::Handlers handlers,
                                                       Status& status) override;

 private:
  struct Wire {
    std::string link;    ///< the link's name
    std::string device;  ///< its device's name
    std::unique_ptr<link::SimWire> wire;
  };
  VirtualScheduler& scheduler_;
  RigFile rig_;
  std::vector<Wire> wires_;
  std::unique_ptr<EmulatedRig> emulated_;
  std::unique_ptr<DeviceLayer> layer_;
};

}  // namespace director::rig
