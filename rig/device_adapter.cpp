// SPDX-License-Identifier: MIT
/// @file
/// @brief The body-model sources and the walk over the adapter table
///        (device_adapter.hpp).
#include "rig/device_adapter.hpp"

#include <array>

namespace director::rig {

BodySource siteSource(body::Site site) {
  switch (site) {
    case body::Site::LeftCuff: return BodySource::LeftCuff;
    case body::Site::RightCuff: return BodySource::RightCuff;
    case body::Site::NeckBase: return BodySource::NeckBase;
    case body::Site::HeadBand: return BodySource::HeadBand;
  }
  return BodySource::NeckBase;
}

BodySource gloveSource(body::Side side) {
  return side == body::Side::Left ? BodySource::LeftGlove : BodySource::RightGlove;
}

std::span<const BodySource> partSources(body::Part part) {
  using S = BodySource;
  // docs/body-model.md § The update cycle: which sources each part depends on.
  static constexpr std::array<S, 3> kLeftArm{S::NeckBase, S::LeftCuff, S::LeftGlove};
  static constexpr std::array<S, 2> kLeftHand{S::LeftGlove, S::LeftCuff};
  static constexpr std::array<S, 3> kRightArm{S::NeckBase, S::RightCuff, S::RightGlove};
  static constexpr std::array<S, 2> kRightHand{S::RightGlove, S::RightCuff};
  static constexpr std::array<S, 3> kEye{S::Eye, S::HeadBand, S::NeckBase};
  static constexpr std::array<S, 2> kHead{S::NeckBase, S::HeadBand};
  static constexpr std::array<S, 1> kTorso{S::NeckBase};
  switch (part) {
    case body::Part::LeftArm: return kLeftArm;
    case body::Part::LeftHand: return kLeftHand;
    case body::Part::RightArm: return kRightArm;
    case body::Part::RightHand: return kRightHand;
    case body::Part::Eye: return kEye;
    case body::Part::Head: return kHead;
    case body::Part::Torso: return kTorso;
  }
  return {};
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
