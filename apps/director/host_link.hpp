// SPDX-License-Identifier: MIT
/// @file
/// @brief The `--link` of the driver commands (`director flock|glove|eye
///        read`): a link spec opened as a host end, with the error told the
///        way every subcommand tells it.
#pragma once

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/command.hpp"
#include "io/link_spec.hpp"

namespace director::app {

/// Opens `text` (an io::LinkSpec) as a host end with `line`. On failure
/// logs why and sets `exitCode` (kExitUsage for a malformed spec,
/// kExitCheckFailed for a port that would not open) and returns nullptr.
inline std::unique_ptr<link::HostEnd> openHostLinkOrExplain(io::RealtimeRunner& runner,
                                                            const std::string& text,
                                                            const link::LineSettings& line,
                                                            int& exitCode) {
  std::string error;
  const auto spec = io::LinkSpec::parse(text, &error);
  if (!spec) {
    spdlog::error("--link {}: {}", text, error);
    exitCode = kExitUsage;
    return nullptr;
  }
  Status status;
  io::HostLinkOptions options;
  // The adapter's latency timer, modem lines an RFC 2217 server keeps, ...
  options.onWarning = [](const std::string& warning) { spdlog::warn("{}", warning); };
  auto end = io::openHostLink(runner, *spec, line, status, options);
  if (!end) {
    spdlog::error("{}: {}", text, status.reason());
    exitCode = kExitCheckFailed;
  }
  return end;
}

/// What every `read` command prints and for how long.
struct ReadOutputOptions {
  double durationSeconds = 0.0;  ///< 0: until SIGINT/SIGTERM
  int every = 1;                 ///< print every Nth sample
  bool quiet = false;            ///< no samples, only events and the summary
};

/// Adds --duration, --every and --quiet to a `read` subcommand.
inline void addReadOutputOptions(CLI::App& read, ReadOutputOptions& o) {
  read.add_option("--duration", o.durationSeconds,
                  "Stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  read.add_option("--every", o.every, "Print every Nth sample (of each unit)")
      ->check(CLI::PositiveNumber);
  read.add_flag("--quiet", o.quiet, "Print no samples, only events and the summary");
}

}  // namespace director::app
