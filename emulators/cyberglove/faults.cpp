// SPDX-License-Identifier: MIT
/// @file
/// @brief The glove's fault rows and the kinds it makes (faults.hpp).
#include "emulators/cyberglove/faults.hpp"

#include <array>

namespace director::glove {

std::span<const device::FaultKindInfo> faultKinds() {
  static constexpr std::array<device::FaultKindInfo, 1> kOwn{{
      {kReplug, device::FaultTarget::Device, 0, 0, device::LossRule::None, false,
       "the glove's cable goes back into the CGIU"},
  }};
  return kOwn;
}

std::vector<std::string_view> supportedFaults() {
  namespace k = device::fault;
  return {k::kUnplug, k::kGarbage, k::kLoseByte, k::kTruncate, k::kSilence, k::kReset, kReplug};
}

}  // namespace director::glove
