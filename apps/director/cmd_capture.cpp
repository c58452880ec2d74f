// SPDX-License-Identifier: MIT
/// @file
/// @brief `director capture show FILE`: print a byte capture as timestamped hex.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/capture/capture.hpp"
#include "core/text.hpp"
#include "io/capture_file.hpp"

namespace director::app {
namespace {

struct ShowOptions {
  std::string path;
  bool absolute = false;
  double coalesceMicroseconds = 0.0;
};

int runShow(const ShowOptions& options) {
  Status status;
  auto capture = io::readCaptureFile(options.path, status);
  if (!capture) {
    spdlog::error("{}", status.reason());
    return kExitUnusable;
  }
  if (options.coalesceMicroseconds > 0) {
    capture->events =
        capture::coalesce(capture->events, fromSeconds(options.coalesceMicroseconds * 1e-6));
  }
  std::cout << capture::formatCapture(*capture, !options.absolute);
  if (capture->problem && capture->damaged) {
    spdlog::error("{}: {} (every event before it was shown)", options.path,
                  text::printable(*capture->problem));
    return kExitDamaged;
  }
  if (capture->problem) {
    spdlog::warn("{}: {} (every complete event before it was shown)", options.path,
                 text::printable(*capture->problem));
  }
  return kExitOk;
}

}  // namespace

void registerCaptureCommand(CLI::App& root, Action& action) {
  CLI::App* capture = root.add_subcommand("capture", "Inspect byte captures of a link");
  capture->require_subcommand(1);
  auto options = std::make_shared<ShowOptions>();
  CLI::App* show = capture->add_subcommand(
      "show",
      "Print a capture as timestamped hex, one event per line: instant (s), direction "
      "(H>D host to device, D>H device to host), bytes");
  show->add_option("file", options->path, "Capture file (DIRECTOR-CAPTURE format)")->required();
  show->add_flag("--absolute", options->absolute,
                 "Print instants as recorded, not relative to the first event");
  show->add_option("--coalesce-us", options->coalesceMicroseconds,
                   "Join bytes of one direction that arrive within this many microseconds")
      ->check(CLI::NonNegativeNumber);
  onChosen(show, action, [options] { return runShow(*options); });
}

}  // namespace director::app
