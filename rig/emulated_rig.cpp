// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulators of a rig, built through the adapters (emulated_rig.hpp).
#include "rig/emulated_rig.hpp"

#include <algorithm>

namespace director::rig {

EmulatedRig::EmulatedRig(Executor& executor, const RigFile& rig,
                         const motion::ScriptedSubject& subject, DeviceLinks links,
                         std::uint64_t seed)
    : adapters_(adaptersOf(rig)) {
  devices_.resize(adapters_.size());
  for (std::size_t i = 0; i < adapters_.size(); ++i) {
    if (i >= links.size()) continue;
    const auto& ends = links[i];
    if (std::none_of(ends.begin(), ends.end(), [](link::DeviceEnd* e) { return e != nullptr; }))
      continue;
    devices_[i] = adapters_[i]->emulate(executor, ends, subject, seed);
    if (devices_[i]) {
      if (Status s = devices_[i]->status(); !s && status_) status_ = std::move(s);
    }
  }
}

EmulatedRig::~EmulatedRig() = default;

EmulatedDevice* EmulatedRig::device(std::string_view name) {
  for (std::size_t i = 0; i < adapters_.size(); ++i) {
    if (adapters_[i]->name() == name) return devices_[i].get();
  }
  return nullptr;
}

std::uint64_t EmulatedRig::recordsSent(std::string_view name) const {
  for (std::size_t i = 0; i < adapters_.size(); ++i) {
    if (adapters_[i]->name() == name && devices_[i]) return devices_[i]->recordsSent();
  }
  return 0;
}

std::vector<std::string> EmulatedRig::devices() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < adapters_.size(); ++i) {
    if (devices_[i]) out.push_back(adapters_[i]->name());
  }
  return out;
}

}  // namespace director::rig
