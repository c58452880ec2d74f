// SPDX-License-Identifier: MIT
/// @file
/// @brief Every emulator of a RigFile on link::DeviceEnds, fed by one
///        motion::ScriptedSubject, through the device adapters. Sans-I/O.
///
/// The emulated devices are exposed for device faults (the bench injects
/// them through EmulatedDevice::inject(), line faults through the links)
/// and for their emitted-record counters.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/motion/scripted_subject.hpp"
#include "rig/device_adapter.hpp"
#include "rig/rig_file.hpp"

namespace director::rig {

/// The device ends of the emulated devices: one list per device, in
/// adaptersOf() order, each in the order of its adapter's links(); a
/// device whose ends are all missing (or nullptr) is not emulated.
using DeviceLinks = std::vector<std::vector<link::DeviceEnd*>>;

class EmulatedRig {
 public:
  /// Emulates every device of `rig` with at least one device end in
  /// `links`. The subject and the ends must outlive the rig. Devices power
  /// on at once.
  EmulatedRig(Executor& executor, const RigFile& rig, const motion::ScriptedSubject& subject,
              DeviceLinks links, std::uint64_t seed = 1);
  ~EmulatedRig();
  EmulatedRig(const EmulatedRig&) = delete;
  EmulatedRig& operator=(const EmulatedRig&) = delete;

  /// The emulated device of that name; nullptr when not emulated.
  [[nodiscard]] EmulatedDevice* device(std::string_view name);
  /// Records it has sent (all units); 0 if not emulated.
  [[nodiscard]] std::uint64_t recordsSent(std::string_view name) const;
  /// The names of the emulated devices, in adapter-table order.
  [[nodiscard]] std::vector<std::string> devices() const;

  /// Problems met while building (an attach refused, a bad eye config).
  [[nodiscard]] const Status& status() const { return status_; }

 private:
  std::vector<std::unique_ptr<DeviceAdapter>> adapters_;
  std::vector<std::unique_ptr<EmulatedDevice>> devices_;  ///< parallel to adapters_
  Status status_;
};

}  // namespace director::rig
