// SPDX-License-Identifier: MIT
/// @file
/// @brief director: the one program. Subcommands are registered from their own files
///        (commands.hpp); this file parses, sets up logging and runs the choice.
#include <malloc.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"

int main(int argc, char** argv) {
  using namespace director::app;
  // Buffers of 256 KiB and more (a bee client's long line, a capture read
  // whole) are mapped on their own and go back to the system when freed.
  // Without a fixed threshold glibc raises it to the size of the first
  // such buffer freed, and later ones stay in the heap after their client
  // has gone (docs/limits.md, "Memory returns when clients leave").
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  CLI::App app{
      "Director: emulators, drivers and test bench for the Flock of Birds, CyberGlove and eye "
      "tracker rig of Bers (1995).",
      "director"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every subcommand");

  std::string logLevel = "info";
  app.add_option("--log-level", logLevel, "Log verbosity on stderr")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();

  Action action;
  registerCaptureCommand(app, action);
  registerEmulateCommand(app, action);
  registerPortsCommand(app, action);
  registerMotionCommand(app, action);
  registerBodyCommand(app, action);
  registerBeeCommand(app, action);
  registerDirectCommand(app, action);
  registerListenCommand(app, action);
  registerFlockCommand(app, action);
  registerGloveCommand(app, action);
  registerEyeCommand(app, action);
  registerClientCommand(app, action);
  registerRecordCommand(app, action);
  registerPlayCommand(app, action);
  registerConvertCommand(app, action);
  registerCalibrateCommand(app, action);
  registerServeCommand(app, action);
  registerBenchCommand(app, action);
  registerViewCommand(app, action);
  registerLiveCommand(app, action);
  registerAnalyzeCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int printed = app.exit(error);
    return printed == 0 ? kExitOk : kExitUsage;
  }

  auto logger = spdlog::stderr_color_mt("director");
  logger->set_pattern("%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(logLevel));

  if (!action) return kExitUsage;
  try {
    return action();
  } catch (const std::exception& error) {
    spdlog::critical("{}", error.what());
    return kExitCheckFailed;
  }
}
