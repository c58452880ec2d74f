// SPDX-License-Identifier: MIT
/// @file
/// @brief Every emulator of a RigFile on link::DeviceEnds, fed by one
///        motion::ScriptedSubject. Sans-I/O.
///
/// The device models are exposed for fault injection (the bench injects
/// device faults through them, line faults through the links), with their
/// emitted-record counters.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/motion/scripted_subject.hpp"
#include "emulators/cyberglove/device.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"
#include "rig/rig_file.hpp"
#include "rig/subject_sources.hpp"

namespace director::rig {

/// The device ends of the emulated devices. `flock` has one end per
/// FlockSpec link; nullptr / empty for a device not emulated.
struct DeviceLinks {
  std::vector<link::DeviceEnd*> flock;
  std::array<link::DeviceEnd*, body::kSideCount> glove{};
  link::DeviceEnd* eye = nullptr;
};

/// The line settings each emulator's UART starts at (its DIP switches /
/// power-up baud), for whoever builds the links.
[[nodiscard]] link::LineSettings flockLine(const FlockSpec& spec);
[[nodiscard]] link::LineSettings gloveLine(const GloveSpec& spec);
[[nodiscard]] link::LineSettings eyeLine(const EyeSpec& spec);
/// The emulator configurations a rig's specs ask for.
[[nodiscard]] fob::emu::FlockConfig flockConfig(const FlockSpec& spec, std::uint64_t seed);
[[nodiscard]] glove::DeviceConfig gloveConfig(const GloveSpec& spec, std::uint64_t seed);
[[nodiscard]] eye::EyeDeviceConfig eyeConfig(const EyeSpec& spec, std::uint64_t seed);

class EmulatedRig {
 public:
  /// Emulates every device of `rig` whose end is given in `links` (the
  /// others are left out). The subject and the ends must outlive the rig.
  /// Devices power on at once.
  EmulatedRig(Executor& executor, const RigFile& rig, const motion::ScriptedSubject& subject,
              DeviceLinks links, std::uint64_t seed = 1);
  ~EmulatedRig();
  EmulatedRig(const EmulatedRig&) = delete;
  EmulatedRig& operator=(const EmulatedRig&) = delete;

  /// nullptr when not emulated.
  [[nodiscard]] fob::emu::FlockDevice* flock() { return flock_.get(); }
  [[nodiscard]] glove::GloveDevice* glove(body::Side side) {
    return gloves_[static_cast<std::size_t>(side)].get();
  }
  [[nodiscard]] eye::EyeDevice* eye() { return eye_.get(); }

  /// Records each emulator has sent (all birds for the flock); 0 if absent.
  [[nodiscard]] std::uint64_t flockRecordsSent() const;
  [[nodiscard]] std::uint64_t flockRecordsSent(int fbbAddress) const;
  [[nodiscard]] std::uint64_t gloveRecordsSent(body::Side side) const;
  [[nodiscard]] std::uint64_t eyeRecordsSent() const;

  /// Problems met while building (an attach refused, a bad eye config).
  [[nodiscard]] const Status& status() const { return status_; }

 private:
  SubjectBirdSource birdSource_;
  std::array<std::unique_ptr<SubjectGloveSource>, body::kSideCount> gloveSources_;
  SubjectEyeSource eyeSource_;
  std::unique_ptr<fob::emu::FlockDevice> flock_;
  std::array<std::unique_ptr<glove::GloveDevice>, body::kSideCount> gloves_;
  std::unique_ptr<eye::EyeDevice> eye_;
  Status status_;
};

}  // namespace director::rig
