// SPDX-License-Identifier: MIT
/// @file
/// @brief `director emulate <device>`: the parent of the per-device emulator commands
///        (cmd_emulate_<device>.cpp), and of `--replay CAPTURE` (cmd_emulate_replay.cpp). Each
///        prints one `link <unit> <path>` line per port it opens, then serves until
///        SIGINT/SIGTERM.
#include "apps/director/commands.hpp"

namespace director::app {

void registerEmulateCommand(CLI::App& root, Action& action) {
  CLI::App* emulate = root.add_subcommand(
      "emulate",
      "Run a device emulator (or replay a byte capture) on a pty or TCP port until "
      "SIGINT/SIGTERM");
  emulate->require_subcommand(0, 1);
  addEmulateReplayOptions(*emulate, action);
  // One line per device; each function lives in cmd_emulate_<device>.cpp.
  registerEmulateEyeCommand(*emulate, action);
  registerEmulateFlockCommand(*emulate, action);
  registerEmulateGloveCommand(*emulate, action);
}

}  // namespace director::app
