// SPDX-License-Identifier: MIT
/// @file
/// @brief The flock's fault rows and the kinds it makes (faults.hpp).
#include "emulators/flock_of_birds/faults.hpp"

#include <array>

namespace director::fob::emu {

std::span<const device::FaultKindInfo> faultKinds() {
  static constexpr std::array<device::FaultKindInfo, 1> kOwn{{
      {kBirdError, device::FaultTarget::Device, device::kParamBird | device::kParamCode, 0,
       device::LossRule::Stop, false,
       "the bird raises §7 error `code` (default 32); a FATAL one stops the flock"},
  }};
  return kOwn;
}

std::vector<std::string_view> supportedFaults() {
  namespace k = device::fault;
  return {k::kLoseByte, k::kGarbage, k::kTruncate, k::kFlip, k::kSilence, k::kReset, kBirdError};
}

}  // namespace director::fob::emu
