// SPDX-License-Identifier: MIT
/// @file
/// @brief The Body Model Server's device layer (thesis 3.2.2): every driver
///        session of a rig running concurrently on its own links, their
///        samples fed to the body model, the update cycle on a periodic
///        timer, and each frame published to a bms::FrameHub.
///
/// Sans-I/O: it runs on the Executor it is handed and talks to
/// link::HostEnds, so the same layer runs in virtual time over SimWires
/// (rig/sim_rig.hpp) and in real time over serial ports and ptys
/// (rig/live/live_rig.hpp). It knows devices only through their adapters
/// (rig/device_adapter.hpp) and the shared vocabulary (core/device/).
///
/// Updates (docs/rig.md § The device layer). On sample (the default): when
/// a device's sample set is complete (the flock's birds of one measurement
/// cycle, one glove or eye record), the body model solves the parts those
/// samples feed at once and the frame is published in the same task, so a
/// frame waits for nothing but its own samples. In the fixed cycle
/// (`model_update: {mode: fixed, hz}`, thesis 3.2.2 f), a periodic timer
/// takes the filtered samples that arrived since the previous update.
/// Staleness is the device layer's: a part is stale when one of
/// the devices it depends on has delivered nothing for `staleAfter` (three
/// of that device's record periods, plus one cycle period in the fixed
/// cycle, at least 100 ms, or the rig file's `stale_after_ms`), so a 60 Hz eye
/// under a 100 Hz model is not stale between two of its fields, and a
/// silent or resetting device is. On sample, a one-shot timer at the next
/// instant a source goes stale publishes a frame that says so. Device faults never throw and never stop
/// the layer: the driver's watchdog resets the device, the layer reports
/// what happened as device::Events.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/bms/frame_source.hpp"
#include "core/body/body_model.hpp"
#include "core/body/calibration.hpp"
#include "core/device/vocabulary.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/timing.hpp"
#include "rig/device_adapter.hpp"
#include "rig/rig_file.hpp"

namespace director::rig {

/// The host ends of a rig's links: one list per device, in adaptersOf()
/// order, each in the order of that adapter's links(). A device with a
/// nullptr end (or none) is left out, as start() reports.
using HostLinks = std::vector<std::vector<link::HostEnd*>>;

/// One device as its status line shows it: the shared vocabulary.
struct DeviceStatus {
  std::string name;   ///< the adapter's name: "flock", "glove-left", "eye"
  std::string state;  ///< the driver's own state name ("running", "streaming", ...)
  device::State deviceState = device::State::Idle;
  double rateHz = 0;  ///< records per second per unit (per bird) over the last second
  device::Counters counters;  ///< the session's, with one meaning for every device
  bool stale = true;          ///< nothing delivered within staleAfter
};

/// Every driver sample as it is decoded, before filtering.
struct SampleEvent {
  std::string_view device;  ///< the adapter's name
  std::size_t index = 0;    ///< the device's place in devices()
  int unit = 0;             ///< FBB address for the flock; 0 otherwise
  std::uint64_t sequence = 0;  ///< per device (per bird for the flock), from 0
  SampleTiming timing;
};

/// A driver sample adapted to the body model's input type (core/body/
/// inputs.hpp), before filtering: what the body model is fed, and what the
/// calibrators (core/body/calibration_procedures.hpp) measure. A glove
/// record that says the glove is unplugged carries no input.
struct BodyInput {
  std::string_view device;  ///< the adapter's name
  int unit = 0;  ///< the bird's FBB address for a bird; 0 otherwise
  std::variant<body::BirdSample, body::GloveSample, body::EyeSample> sample;
};

/// A session's event as the layer hands it on (`device` set to the
/// device's name), plus the layer's own Stale and Fresh.
using DeviceEvent = device::Event;

class DeviceLayer {
 public:
  using SampleHandler = std::function<void(const SampleEvent&)>;
  using EventHandler = std::function<void(const DeviceEvent&)>;
  using FrameHandler = std::function<void(const body::BodyFrame&)>;
  using InputHandler = std::function<void(const BodyInput&)>;

  /// The links must outlive the layer; a device of the rig whose links are
  /// missing is left out (reported by start()).
  DeviceLayer(Executor& executor, const RigFile& rig, body::SubjectCalibration calibration,
              HostLinks links);
  ~DeviceLayer();
  DeviceLayer(const DeviceLayer&) = delete;
  DeviceLayer& operator=(const DeviceLayer&) = delete;

  /// Opens every session (reset, initialisation, streaming) and starts the
  /// update cycle. An error only for a configuration the links cannot
  /// carry; device trouble is reported as events and retried by the drivers.
  Status start();
  /// Stops streaming on every device and the update cycle.
  void stop();
  /// Starts one device's session again (its ordinary initialisation): what
  /// a live rig does when a link that went away is back. The session counts
  /// it as a reconnection when the link had hung up. An error for a device
  /// the layer does not run.
  Status restart(std::string_view name);
  [[nodiscard]] bool running() const;

  /// The body frames, one per update (a bms::FrameSource; the hub
  /// is exposed so a live server can set its SourceInfo's midnight).
  [[nodiscard]] bms::FrameHub& frames();
  [[nodiscard]] const body::BodyModel& model() const;
  [[nodiscard]] body::BodyModel& model();
  /// Every device the layer runs, in adapter-table order.
  [[nodiscard]] std::vector<DeviceStatus> status() const;
  /// Every device delivering (none stale) and a frame published: a live
  /// run's time 0 (a scenario's, `director live`'s words and motion).
  [[nodiscard]] bool streaming();
  /// One device by name; a default status (stale, no state) if none.
  [[nodiscard]] DeviceStatus status(std::string_view name) const;
  /// The names of the devices this layer runs, in adapter-table order.
  [[nodiscard]] std::vector<std::string> devices() const;
  /// The adapter of a device of the rig (run or not); nullptr if none.
  [[nodiscard]] const DeviceAdapter* adapter(std::string_view name) const;
  /// Every adapter of the rig, in table order.
  [[nodiscard]] const std::vector<std::unique_ptr<DeviceAdapter>>& adapters() const;
  /// The instant a device's parts go stale after its last sample.
  [[nodiscard]] Duration staleAfter(std::string_view name) const;

  void onSample(SampleHandler handler);
  void onDeviceEvent(EventHandler handler);
  /// Called after each frame is published (also available via frames()).
  void onFrame(FrameHandler handler);
  /// Every body-model input as the layer feeds it to the model.
  void onBodyInput(InputHandler handler);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace director::rig
