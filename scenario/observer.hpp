// SPDX-License-Identifier: MIT
/// @file
/// @brief What a scenario run measures while it runs: every figure from the
///        device layer (per device, through its adapter), the body frames
///        and the BMS client, collected into a RunResult.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/body/skeleton.hpp"
#include "core/device/vocabulary.hpp"
#include "core/director/controller.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/segment/segmenter.hpp"
#include "rig/device_layer.hpp"
#include "scenario/run_result.hpp"
#include "scenario/scenario_load.hpp"

namespace director::bms {
struct BodySample;
}

namespace director::scenario {

class Observer {
 public:
  /// Figures for every device of `layer`'s rig; `subject` is the scripted
  /// subject (nullptr against a real rig: no angle comparison).
  Observer(const LoadedScenario& scenario, RunResult& result, rig::DeviceLayer& layer,
           const motion::ScriptedSubject* subject);

  /// Scenario time 0: figures count from here. Snapshots the counters
  /// and the records each emulator has sent.
  void begin(Instant origin, const std::vector<std::uint64_t>& emittedAtStart);

  void onSample(const rig::SampleEvent& e);
  void onFrame(const body::BodyFrame& f);
  /// A client sample (virtual or TCP): latency to the client, the controller.
  void onClientSample(const bms::BodySample& s, control::MasterController& mc);
  /// A fault as it was scheduled, at `at`, on the device of that name.
  void fault(const FaultSpec& spec, Instant at, const std::string& device);

  /// Closes the figures at `end`; `emitted[i]` is what device i's emulator
  /// has sent (empty: no emulators).
  void finish(Instant end, const std::vector<std::uint64_t>& emitted);
  /// Partial figures for the progress line.
  void progress(RunResult& partial, Instant now) const;

  /// The device of that name's place among the rig's devices; size() if none.
  [[nodiscard]] std::size_t indexOfName(const std::string& name) const;
  [[nodiscard]] std::size_t devices() const { return setup_.size(); }
  [[nodiscard]] const std::string& deviceName(std::size_t i) const { return setup_[i].name; }

 private:
  // What one device's links look like to the figures and the line budget.
  struct DeviceSetup {
    std::string name, kind, link;
    double nominalHz = 0;  ///< per unit
    int units = 1;         ///< units delivering records (birds)
    int unitsPerLink = 1;  ///< for the line budget
    double baud = 0;
    double specRecordBytes = 0;  ///< from the spec; 0 = measured
    body::PartMask parts = 0;
    std::vector<rig::BodySource> sources;
  };
  struct PerDevice {
    std::uint64_t samples = 0;
    std::vector<std::uint32_t> perSecond;
    std::map<int, Instant> lastDecoded;
    std::vector<double> wire, decode, deviceToDecoded, endToEnd;
    /// From the newest sample's last byte: to the model's update, to the client.
    std::vector<double> modelNewest, endToEndNewest;
    std::optional<Instant> newestPublished, newestAtClient;  ///< the last counted of each
    std::vector<Instant> firstBytes, decodedAt;
    std::optional<Instant> lastSampleAt;  ///< measured (or first byte) of the newest sample
  };
  struct FrameTimes {
    std::array<std::optional<Instant>, body::kPartCount> oldest;
    body::PartMask stale = 0;
    std::vector<std::optional<Instant>> newest;  ///< per device: its newest sample's last byte
  };

  [[nodiscard]] std::vector<std::size_t> devicesOfPart(body::Part part) const;
  [[nodiscard]] std::array<std::optional<Instant>, body::kPartCount> oldestSamples(
      const body::BodyFrame& f) const;
  [[nodiscard]] body::PartMask effectiveStale(const body::BodyFrame& f) const;
  /// Per device, the last byte of the newest of its samples behind `f`.
  [[nodiscard]] std::vector<std::optional<Instant>> newestSamples(const body::BodyFrame& f) const;
  void stage(const std::string& device, const std::string& name, const std::vector<double>& samples);
  void compareAngles(const body::BodyFrame& f, body::PartMask stale,
                     const std::array<std::optional<Instant>, body::kPartCount>& oldest);

  const LoadedScenario& l_;
  RunResult& r_;
  rig::DeviceLayer& layer_;
  const motion::ScriptedSubject* subject_;
  std::vector<DeviceSetup> setup_;
  std::vector<PerDevice> perDevice_;
  bms::Subscription frameSub_;
  std::unique_ptr<segment::Segmenter> segmenter_;
  Instant origin_{};
  bool begun_ = false;
  std::uint64_t published_ = 0;
  std::optional<std::uint64_t> firstPublished_;
  std::optional<std::uint64_t> firstClient_;
  std::uint64_t lastClient_ = 0;
  std::uint64_t clientRecords_ = 0;
  std::vector<double> model_, clientLatency_, endToEnd_, modelNewest_, endToEndNewest_;
  std::map<std::uint64_t, FrameTimes> oldest_;
  std::vector<Instant> faultEnds_;
  std::vector<double> sq_;
  std::vector<std::uint64_t> n_;
  std::vector<device::Counters> countersAtStart_;
  std::vector<std::uint64_t> emittedAtStart_;
};

}  // namespace director::scenario
