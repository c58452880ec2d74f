// SPDX-License-Identifier: MIT
/// @file
/// @brief The faults an emulated eye tracker makes: the shared device kinds
///        it implements (core/device/faults.hpp) and its own, a blink and
///        silence until the next start byte.
///
/// Each takes effect at the next field; a record fault hits the first
/// record sent from then on. garbage: `count` random bytes before it
/// (default 1); lost-byte: without its byte `index` (default 2, the first
/// data byte; clamped to the record); truncate: cut to its first `count`
/// bytes (default half the record); silence: nothing goes out for `for`.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "core/device/faults.hpp"

namespace director::eye {

/// A blink: no pupil lock for `for` (every word sent as zero, spec §2.6).
inline constexpr std::string_view kBlink = "blink";
/// ISCAN: output off until the host sends a start byte (§2.5).
inline constexpr std::string_view kSilenceUntilStart = "silence-until-start";

/// Its own rows (beyond the shared table).
[[nodiscard]] std::span<const device::FaultKindInfo> faultKinds();
/// Every device fault it makes, shared and own.
[[nodiscard]] std::vector<std::string_view> supportedFaults();

}  // namespace director::eye
