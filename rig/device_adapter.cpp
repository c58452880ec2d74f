// SPDX-License-Identifier: MIT
/// @file
/// @brief The body-model sources and the walk over the adapter table
///        (device_adapter.hpp).
#include "rig/device_adapter.hpp"


namespace director::rig {

BodySource siteSource(body::Site site) {
  // Source lists the bird sites first, in Site order.
  return static_cast<BodySource>(static_cast<std::uint8_t>(site));
}

BodySource gloveSource(body::Side side) {
  return side == body::Side::Left ? BodySource::LeftGlove : BodySource::RightGlove;
}

std::vector<std::unique_ptr<DeviceAdapter>> adaptersOf(const RigFile& rig) {
  std::vector<std::unique_ptr<DeviceAdapter>> out;
  for (const AdapterRow& row : adapterTable()) {
    for (auto& a : row.of(rig)) out.push_back(std::move(a));
  }
  return out;
}

std::vector<device::FaultKindInfo> deviceFaultKinds() {
  std::vector<device::FaultKindInfo> out;
  for (const AdapterRow& row : adapterTable()) {
    for (const device::FaultKindInfo& k : row.faultKinds()) out.push_back(k);
  }
  return out;
}

}  // namespace director::rig
