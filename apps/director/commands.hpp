// SPDX-License-Identifier: MIT
/// @file
/// @brief The registration function of every subcommand (one per file).
#pragma once

#include "apps/director/command.hpp"

namespace director::app {

void registerCaptureCommand(CLI::App& root, Action& action);  // cmd_capture.cpp
void registerEmulateCommand(CLI::App& root, Action& action);  // cmd_emulate.cpp
void registerPortsCommand(CLI::App& root, Action& action);    // cmd_ports.cpp
void registerMotionCommand(CLI::App& root, Action& action);   // cmd_motion.cpp
void registerBodyCommand(CLI::App& root, Action& action);     // cmd_body.cpp
void registerBeeCommand(CLI::App& root, Action& action);      // cmd_bee.cpp
void registerDirectCommand(CLI::App& root, Action& action);   // cmd_direct.cpp
void registerListenCommand(CLI::App& root, Action& action);   // cmd_listen.cpp
void registerFlockCommand(CLI::App& root, Action& action);    // cmd_flock.cpp
void registerGloveCommand(CLI::App& root, Action& action);    // cmd_glove.cpp
void registerEyeCommand(CLI::App& root, Action& action);      // cmd_eye.cpp
void registerClientCommand(CLI::App& root, Action& action);   // cmd_client.cpp
void registerRecordCommand(CLI::App& root, Action& action);   // cmd_client.cpp
void registerPlayCommand(CLI::App& root, Action& action);     // cmd_play.cpp
void registerConvertCommand(CLI::App& root, Action& action);  // cmd_convert.cpp
void registerCalibrateCommand(CLI::App& root, Action& action);  // cmd_calibrate.cpp
void registerServeCommand(CLI::App& root, Action& action);    // cmd_serve.cpp
void registerBenchCommand(CLI::App& root, Action& action);    // cmd_bench.cpp
void registerViewCommand(CLI::App& root, Action& action);     // cmd_view.cpp
void registerLiveCommand(CLI::App& root, Action& action);     // cmd_live.cpp

// Devices under `director emulate`, one per cmd_emulate_<device>.cpp.
void registerEmulateEyeCommand(CLI::App& emulate, Action& action);    // cmd_emulate_eye.cpp
void registerEmulateFlockCommand(CLI::App& emulate, Action& action);  // cmd_emulate_flock.cpp
void registerEmulateGloveCommand(CLI::App& emulate, Action& action);  // cmd_emulate_glove.cpp
/// `director emulate --replay CAPTURE` and its options.
void addEmulateReplayOptions(CLI::App& emulate, Action& action);      // cmd_emulate_replay.cpp

}  // namespace director::app
