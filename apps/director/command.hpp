// SPDX-License-Identifier: MIT
/// @file
/// @brief How `director` subcommands plug into the program.
///
/// Each subcommand lives in its own file and exposes one registration
/// function (listed in commands.hpp). It adds a CLI11 subcommand to the root
/// app and, when that subcommand is chosen, stores the action to run in
/// `Action`. main() parses, configures logging, then runs the action and
/// returns its exit status.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace director::app {

/// Exit statuses shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;  ///< a check failed, or the work could not be done
inline constexpr int kExitUsage = 2;        ///< bad command line or bad input file

/// Every command that reads a capture or a recording ends by one rule
/// (README, "Exit status"): 0 the file was read to its end (a torn tail, a
/// writer stopped mid-entry, is an end: every complete entry was read, and
/// a warning says so); kExitDamaged the file is damaged part way and was
/// read up to the damage (an error says where); kExitUsage the file is
/// unusable (cannot be opened, a directory, too large, not that kind of
/// file, no header or calibration): nothing was read from it.
inline constexpr int kExitDamaged = kExitCheckFailed;
inline constexpr int kExitUnusable = kExitUsage;

using Action = std::function<int()>;

/// Stores `run` as the program's action when `sub` is the chosen subcommand.
inline void onChosen(CLI::App* sub, Action& action, Action run) {
  sub->callback([&action, run = std::move(run)] { action = run; });
}

}  // namespace director::app
