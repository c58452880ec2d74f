// SPDX-License-Identifier: MIT
/// @file
/// @brief The device adapter: everything the layers above the drivers know
///        about one device of a rig, so that the device layer, SimRig,
///        LiveRig, the scenario runner and `director serve` iterate over
///        adapters instead of switching on the device.
///
/// An adapter binds a driver session (drivers/<device>/) to the body model
/// and its emulator (emulators/<device>/) to the scripted subject, says
/// which links the device has, at what rate it reports, which body-model
/// sources it feeds, and which faults it can make. One adapter file per
/// device (rig/devices/<device>.cpp) and one row in the table
/// (rig/devices/table.cpp) are all a new device adds here
/// (docs/conventions.md § Adding a device).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/body/inputs.hpp"
#include "core/body/rig.hpp"
#include "core/body/skeleton.hpp"
#include "core/device/faults.hpp"
#include "core/device/vocabulary.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/timing.hpp"
#include "rig/rig_file.hpp"

namespace director::rig {

/// What the body model's parts take their values from (core/body/skeleton.hpp).
using BodySource = body::Source;
inline constexpr std::size_t kBodySourceCount = body::kSourceCount;
[[nodiscard]] BodySource siteSource(body::Site site);
[[nodiscard]] BodySource gloveSource(body::Side side);
using body::partSources;

/// Where a device's driver hands its samples: the body model's three input
/// types, and every sample's timing. Implemented by the device layer.
class BodyFeed {
 public:
  virtual ~BodyFeed() = default;
  virtual void bird(int unit, const body::BirdSample& sample) = 0;
  virtual void glove(body::Side side, const body::GloveSample& sample) = 0;
  virtual void eye(const body::EyeSample& sample) = 0;
  /// Every driver sample (after any input it fed): unit is the FBB
  /// address for the flock, 0 otherwise; sequence counts per unit from 0.
  virtual void seen(int unit, std::uint64_t sequence, const SampleTiming& timing) = 0;
};

/// One RS-232 link of a device.
struct LinkPlan {
  std::string name;  ///< "flock", "flock-2", "glove-left", "eye": fault targets, `link` lines
  std::string spec;  ///< as in the rig file ("emulator", "/dev/ttyUSB0", "tcp:HOST:PORT")
  link::LineSettings line;  ///< the device's power-up line: the emulator's, the driver's first
};

/// The emulator side of one device, fed by the scripted subject.
class EmulatedDevice {
 public:
  virtual ~EmulatedDevice() = default;
  /// Problems met while building (an attach refused, a bad configuration).
  [[nodiscard]] virtual Status status() const = 0;
  /// Records sent so far (all units).
  [[nodiscard]] virtual std::uint64_t recordsSent() const = 0;
  /// A device fault, now (device::Fault: `at` is the caller's business).
  virtual Status inject(const device::Fault& fault) = 0;
};

/// One device of a rig.
class DeviceAdapter {
 public:
  virtual ~DeviceAdapter() = default;
  DeviceAdapter(const DeviceAdapter&) = delete;
  DeviceAdapter& operator=(const DeviceAdapter&) = delete;

  /// The device's name: "flock", "glove-left", "eye" (status lines, fault
  /// targets, reports).
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Its kind, for reports and `device:` selectors: "flock", "glove", "eye".
  [[nodiscard]] virtual std::string_view kind() const = 0;
  /// Its links, in the order openSession() and emulate() take their ends.
  [[nodiscard]] virtual std::vector<LinkPlan> links() const = 0;
  /// Records per second per unit it reports at, as the rig file sets it.
  [[nodiscard]] virtual double nominalRateHz() const = 0;
  /// Units delivering records (birds of a flock); 1 otherwise.
  [[nodiscard]] virtual int units() const { return 1; }
  /// The body-model sources its samples feed (none: it is stale when it
  /// has delivered nothing for its stale time).
  [[nodiscard]] virtual std::vector<BodySource> sources() const = 0;
  /// The parts whose values its samples make (per-device latency figures).
  [[nodiscard]] virtual body::PartMask parts() const = 0;

  /// For the scenario's line budget: the label of its links, the units on
  /// each, the baud, and one record's bytes from the spec (0: measured).
  [[nodiscard]] virtual std::string budgetLabel() const { return name(); }
  [[nodiscard]] virtual int unitsPerLink() const { return 1; }
  [[nodiscard]] virtual int baud() const = 0;
  [[nodiscard]] virtual double specRecordBytes() const { return 0.0; }

  /// The driver session on the host ends of links() (in order), its
  /// samples handed to `feed`. The ends and the feed outlive the session.
  [[nodiscard]] virtual std::unique_ptr<device::Session> openSession(
      Executor& executor, std::span<link::HostEnd* const> ends, BodyFeed& feed) const = 0;
  /// The emulator on the device ends of links() (nullptr: that link is not
  /// emulated), reading the subject; `seed` is the rig's. The subject and
  /// the ends outlive the device.
  [[nodiscard]] virtual std::unique_ptr<EmulatedDevice> emulate(
      Executor& executor, std::span<link::DeviceEnd* const> ends,
      const motion::ScriptedSubject& subject, std::uint64_t seed) const = 0;
  /// The device faults it makes (shared kinds it implements, then its own).
  [[nodiscard]] virtual std::vector<std::string_view> faultKinds() const = 0;
  /// Its own fault kinds (rows beyond the shared table).
  [[nodiscard]] virtual std::span<const device::FaultKindInfo> ownFaultKinds() const { return {}; }

 protected:
  explicit DeviceAdapter(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

/// One row of the adapter table: a device kind, the adapters of it a rig
/// file has, and its own fault kinds.
struct AdapterRow {
  std::string_view kind;
  std::vector<std::unique_ptr<DeviceAdapter>> (*of)(const RigFile& rig);
  std::span<const device::FaultKindInfo> (*faultKinds)();
};

/// The table (rig/devices/table.cpp), in the order devices are listed
/// everywhere: flock, gloves, eye.
[[nodiscard]] std::span<const AdapterRow> adapterTable();
/// Every device of `rig`, in table order.
[[nodiscard]] std::vector<std::unique_ptr<DeviceAdapter>> adaptersOf(const RigFile& rig);
/// Every row's own fault kinds (what a scenario file may name beyond the
/// shared ones).
[[nodiscard]] std::vector<device::FaultKindInfo> deviceFaultKinds();

}  // namespace director::rig
