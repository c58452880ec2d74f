// SPDX-License-Identifier: MIT
/// @file
/// @brief LineSettings to and from termios, shared by the pty device end
///        (which reads the host's settings through the master) and the
///        serial-port host end (which sets them).
#pragma once

#include <termios.h>

#include <optional>
#include <string>

#include "core/link/link.hpp"
#include "core/status.hpp"

namespace director::io {

/// cfmakeraw semantics (no IXON/IXOFF, ICRNL, ISTRIP, OPOST, canonical
/// mode, echo or signals), plus CLOCAL|CREAD, no hardware flow control,
/// VMIN=1/VTIME=0.
void makeRaw(termios& t);

/// Writes baud, data bits, parity and stop bits into `t`. InvalidArgument
/// for a baud termios has no constant for, or a malformed frame.
Status applyLineSettings(termios& t, const link::LineSettings& settings);

/// The settings `t` describes; nullopt if its speed is not one we know.
[[nodiscard]] std::optional<link::LineSettings> lineSettingsOf(const termios& t);

/// "strerror(errno)" with the errno name, for reasons.
[[nodiscard]] std::string errnoText(int error);

}  // namespace director::io
