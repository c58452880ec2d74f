// SPDX-License-Identifier: MIT
/// @file
/// @brief Stopping when the user says so: SIGINT and SIGTERM, handled on the
///        runner's thread like everything else, for every command that
///        serves until stopped.
#pragma once

#include <functional>
#include <memory>
#include <string_view>

#include "io/runner.hpp"

namespace director::io {

/// Calls `stop` with the signal's name ("SIGINT", "SIGTERM") at the first
/// of them (later ones are ignored), on the runner's thread. Destroying it
/// stops listening.
class StopSignals {
 public:
  StopSignals(RealtimeRunner& runner, std::function<void(std::string_view signal)> stop);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs `runner` until SIGINT or SIGTERM arrives (or the runner is
/// stopped otherwise), logs the signal, stops the runner and returns 0.
/// Emulators call this after printing their `link <unit> <path>` lines.
int runUntilSignal(RealtimeRunner& runner);

}  // namespace director::io
