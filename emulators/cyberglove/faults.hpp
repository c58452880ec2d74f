// SPDX-License-Identifier: MIT
/// @file
/// @brief The faults an emulated glove makes: the shared device kinds it
///        implements (core/device/faults.hpp) and its own, a replug.
///
/// unplug: the glove's cable comes out of the CGIU (records carry `e g`,
/// §4.5, §9.10), plugged back after `for` (never without it); garbage:
/// `count` random bytes between records (default 8); lost-byte: the next
/// record without its byte `index` (default 1, the first sensor byte);
/// truncate: the next record cut to its first `count` bytes (default half);
/// silence: the firmware hangs for `for` (default 1 s); reset: the CGIU
/// restarts by itself.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/device/faults.hpp"

namespace director::glove {

/// The glove's own kind: the cable goes back in (after an unplug without `for`).
inline constexpr std::string_view kReplug = "replug";

/// Its own rows (beyond the shared table).
[[nodiscard]] std::span<const device::FaultKindInfo> faultKinds();
/// Every device fault it makes, shared and own.
[[nodiscard]] std::vector<std::string_view> supportedFaults();

}  // namespace director::glove
