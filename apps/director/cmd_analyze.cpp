// SPDX-License-Identifier: MIT
/// @file
/// @brief `director analyze RECORDING [--view HOST:PORT] [--segmenter FILE] [--report DIR]`: the
///        analyzer (thesis 3.4.1, docs/analyzer.md). Serves the analyzer page for a body-data
///        recording — speeds and energies of body parts, angles and energies of joints, a region
///        segmented by the real segmenter, settings saved as a segmenter file — and prints
///        `analyzer URL`; or, with --report, writes the same plots as a static page and exits.
#include <filesystem>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/segmenter_input.hpp"
#include "core/segment/segmenter_file.hpp"
#include "io/signals.hpp"
#include "server/viewer/analyzer.hpp"
#include "server/viewer/viewer_server.hpp"

namespace director::app {
namespace {

namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::string file;
  std::string view = "127.0.0.1:" + std::to_string(viewer::kDefaultAnalyzerPort);
  std::string webRoot = DIRECTOR_WEB_ROOT;
  std::string segmenter;
  std::string report;
  std::vector<double> region;
  std::size_t points = 2000;
};

int runAnalyze(const AnalyzeOptions& o) {
  viewer::WebServerConfig web;
  std::string error;
  if (!viewer::parseViewAddress(o.view, web, error)) {
    spdlog::error("--view: {}", error);
    return kExitUsage;
  }
  viewer::LoadedRecording recording;
  if (Status s = viewer::loadRecording(o.file, recording); !s) {
    spdlog::error("{}", s.reason());
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  if (recording.problem) spdlog::warn("{}: {}", o.file, *recording.problem);

  // The settings to start from: the segmenter file if it exists (it is
  // also where the page saves), else the thesis's.
  viewer::AnalyzerOptions options;
  options.segmenterFile = o.segmenter;
  if (o.segmenter.empty()) options.segmenterFile = fs::path(o.file).replace_extension(".segmenter.yaml");
  std::error_code ec;
  if (fs::exists(options.segmenterFile, ec)) {
    if (const Status s = readSegmenterFile(options.segmenterFile.string(), &options.settings); !s) {
      spdlog::error("--segmenter: {}", s.reason());
      return kExitUsage;
    }
  } else if (!o.segmenter.empty() && !o.report.empty()) {
    spdlog::error("--segmenter: {} does not exist", o.segmenter);
    return kExitUsage;
  }

  if (!o.report.empty()) {
    const double from = o.region.empty() ? 0.0 : o.region[0];
    const double to = o.region.empty() ? recording.durationS() : o.region[1];
    viewer::Analysis analysis;
    if (Status s = viewer::analyze(recording, options.settings, from, to, o.points, &analysis); !s) {
      spdlog::error("{}", s.reason());
      return kExitUsage;
    }
    if (Status s = viewer::writeAnalyzerReport(o.report, o.webRoot, recording, analysis); !s) {
      spdlog::error("--report: {}", s.reason());
      return kExitCheckFailed;
    }
    std::cout << "report " << (fs::path(o.report) / "index.html").string() << ": "
              << analysis.keptCount() << " segments kept, "
              << analysis.segments.size() - analysis.keptCount() << " discarded in [" << from
              << ", " << to << "] s" << std::endl;
    return kExitOk;
  }

  io::RealtimeRunner runner;
  web.root = o.webRoot;
  const std::size_t frames = recording.frames.size();
  const double duration = recording.durationS();
  viewer::AnalyzerSession session(std::move(recording), options);
  viewer::AnalyzerServer server(runner, web, session);
  if (Status s = server.start(); !s) {
    spdlog::error("{}", s.reason());
    return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  std::cout << "analyzer " << server.url() << std::endl;
  std::cout << "recording " << o.file << ": " << frames << " updates, " << duration
            << " s; segmenter file " << options.segmenterFile.string() << std::endl;
  spdlog::info("analyzer: open {} in a browser; Ctrl-C stops", server.url());
  const int rc = io::runUntilSignal(runner);
  spdlog::info("analyzer: {} requests, {} refused", session.requests(), session.refused());
  server.stop();
  return rc;
}

}  // namespace

void registerAnalyzeCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* sub = root.add_subcommand(
      "analyze",
      "The analyzer (thesis 3.4.1): plot a body-data recording's body parts and joints, segment "
      "a region with the segmenter's settings and save them as a segmenter file, in the "
      "browser; or write the plots as a static report. Prints `analyzer URL`.");
  sub->add_option("recording", o->file, "The recording (docs/bodydata-format.md)")->required();
  sub->add_option("--view", o->view,
                  "HOST:PORT the page is served on (loopback by default; port 0: any free port)")
      ->capture_default_str();
  sub->add_option("--web-root", o->webRoot, "The page's files (the build's web/ folder)")
      ->capture_default_str();
  sub->add_option("--segmenter", o->segmenter,
                  "Segmenter file to start from and to save to (docs/segmenter-file.md; default "
                  "RECORDING.segmenter.yaml beside the recording, created by Save)");
  sub->add_option("--report", o->report,
                  "Write the plots as a static page into this folder (no server) and exit");
  sub->add_option("--region", o->region, "--report: the region FROM TO in seconds")
      ->expected(2);
  sub->add_option("--points", o->points, "--report: samples per plotted series")
      ->capture_default_str()
      ->check(CLI::Range(2, static_cast<int>(viewer::kMaxAnalysisPoints)));
  onChosen(sub, action, [o] { return runAnalyze(*o); });
}

}  // namespace director::app
