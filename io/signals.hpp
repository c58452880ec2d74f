// SPDX-License-Identifier: MIT
/// @file
/// @brief Serving until the user says stop.
#pragma once

#include "io/runner.hpp"

namespace director::io {

/// Runs `runner` until SIGINT or SIGTERM arrives (through an Asio
/// signal_set, so the handler runs on the runner thread like everything
/// else), then stops it and returns 0. Emulators call this after printing
/// their `link <unit> <path>` lines.
int runUntilSignal(RealtimeRunner& runner);

}  // namespace director::io
