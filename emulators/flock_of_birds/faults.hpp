// SPDX-License-Identifier: MIT
/// @file
/// @brief The faults an emulated flock makes: the shared device kinds it
///        implements (core/device/faults.hpp) and its own, a bird error.
///
/// A record fault (lost-byte, garbage, truncate, flip) changes the next
/// record a bird emits: the bytes are never sent, so they take no line time
/// (unlike a line drop, where the character still occupies the line).
/// `bird` picks the FBB address (0: the first bird that emits a record, or
/// the master for the others). Defaults: lost-byte index 0 (the phasing
/// byte), garbage count 8, truncate count 8 (bytes kept), flip index 0 mask
/// 0x01, silence for 1 s, error code 32 (sensor saturated, §7).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/device/faults.hpp"

namespace director::fob::emu {

/// The flock's own kind: the bird at `bird` raises §7 error `code`; a
/// FATAL one stops the flock.
inline constexpr std::string_view kBirdError = "error";

/// Its own rows (beyond the shared table).
[[nodiscard]] std::span<const device::FaultKindInfo> faultKinds();
/// Every device fault it makes, shared and own.
[[nodiscard]] std::vector<std::string_view> supportedFaults();

}  // namespace director::fob::emu
