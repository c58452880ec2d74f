// SPDX-License-Identifier: MIT
/// @file
/// @brief The eye tracker's fault rows and the kinds it makes (faults.hpp).
#include "emulators/eyetracker/faults.hpp"

#include <array>

namespace director::eye {

std::span<const device::FaultKindInfo> faultKinds() {
  static constexpr std::array<device::FaultKindInfo, 2> kOwn{{
      {kBlink, device::FaultTarget::Device, device::kParamFor, device::kParamFor,
       device::LossRule::Stop, false,
       "loss of track for `for` (a blink: every word zero)"},
      {kSilenceUntilStart, device::FaultTarget::Device, 0, 0, device::LossRule::Stop, true,
       "ISCAN: output off until the host sends a start byte"},
  }};
  return kOwn;
}

std::vector<std::string_view> supportedFaults() {
  namespace k = device::fault;
  return {kBlink, k::kGarbage, k::kLoseByte, k::kTruncate, k::kSilence, kSilenceUntilStart};
}

}  // namespace director::eye
