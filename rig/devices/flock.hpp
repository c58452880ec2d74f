// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock of Birds adapter's public parts: its row's factory, the
///        emulator configuration a rig's `flock:` asks for, how an emulated
///        flock's ports are laid out and what its birds sense.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/motion/scripted_subject.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"
#include "emulators/flock_of_birds/sensor_source.hpp"
#include "rig/device_adapter.hpp"

namespace director::rig {

/// The table row's factory: the flock of `rig`, if it has one.
[[nodiscard]] std::vector<std::unique_ptr<DeviceAdapter>> flockAdapters(const RigFile& rig);

/// The line the flock's UARTs start at (its DIP switches).
[[nodiscard]] link::LineSettings flockLine(const FlockSpec& spec);
/// The emulator configuration a rig's flock asks for.
[[nodiscard]] fob::emu::FlockConfig flockConfig(const FlockSpec& spec, std::uint64_t seed);
/// The FBB address of the unit on each port: the master (or the standalone
/// bird) on one port; every unit in address order with a port per bird.
[[nodiscard]] std::vector<int> portAddresses(const fob::emu::FlockConfig& config);
/// Attaches `ends` (in portAddresses() order; nullptr: not emulated) to
/// the flock; the first refusal, if any.
[[nodiscard]] Status attachPorts(fob::emu::FlockDevice& device,
                                 std::span<link::DeviceEnd* const> ends);
/// `rig`'s bird bindings (sites) given to the flock's sensor birds in
/// address order; further birds stay unbound (and lie still).
[[nodiscard]] body::Rig bindBirdsInAddressOrder(body::Rig rig,
                                                const fob::emu::FlockConfig& config);

/// What each emulated bird senses: the scripted subject's posture through
/// the forward model, in the transmitter frame. A unit the rig does not
/// bind reads a fixed pose 30 in in front of the transmitter.
class SubjectBirdSource final : public fob::emu::SensorSource {
 public:
  explicit SubjectBirdSource(const motion::ScriptedSubject& subject) : subject_(&subject) {}
  [[nodiscard]] fob::emu::BirdReading read(int fbbAddress, Instant t) override;

 private:
  const motion::ScriptedSubject* subject_;
};

}  // namespace director::rig
