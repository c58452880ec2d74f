// SPDX-License-Identifier: MIT
/// @file
/// @brief The adapter table: one row per device kind. The only place in
///        rig/, scenario/ and apps/ that lists the devices.
#include "emulators/cyberglove/faults.hpp"
#include "emulators/eyetracker/faults.hpp"
#include "emulators/flock_of_birds/faults.hpp"
#include "rig/device_adapter.hpp"
#include "rig/devices/eye.hpp"
#include "rig/devices/flock.hpp"
#include "rig/devices/glove.hpp"

namespace director::rig {

std::span<const AdapterRow> adapterTable() {
  static const AdapterRow kRows[] = {
      {"flock", &flockAdapters, &fob::emu::faultKinds},
      {"glove", &gloveAdapters, &glove::faultKinds},
      {"eye", &eyeAdapters, &eye::faultKinds},
  };
  return kRows;
}

}  // namespace director::rig
