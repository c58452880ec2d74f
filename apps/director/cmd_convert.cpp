// SPDX-License-Identifier: MIT
/// @file
/// @brief `director convert FILE`: a body-data recording as CSV with named columns (or JSON lines,
///        or text), one row per record; as a MATLAB v5 MAT file; or as BVH motion of the
///        graphical body.
#include <fstream>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "core/creatures/bvh.hpp"
#include "io/file.hpp"
#include "server/mat_export.hpp"
#include "server/recording_file.hpp"
#include "server/sample_format.hpp"

namespace director::app {
namespace {

struct ConvertCommand {
  std::string file;
  std::string out;
  std::string format = "csv";
  std::string level = "raw";
  double fps = 0.0;
};

int exitFor(const Status& s) {
  return s.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
}

int runMat(const ConvertCommand& o) {
  if (o.out.empty()) {
    spdlog::error("--format mat writes a binary file: give it with --out");
    return kExitUsage;
  }
  server::MatExportSummary summary;
  const Status s = server::exportMat(o.file, o.out, *bms::parseLevel(o.level), &summary);
  if (!s) {
    spdlog::error("{}", s.reason());
    return exitFor(s);
  }
  spdlog::info("{}: {} rows of {} to {}", o.file, summary.rows, bms::partList(summary.parts),
               o.out);
  if (summary.tornTail) spdlog::warn("{}: {}", o.file, *summary.tornTail);
  return kExitOk;
}

int runBvh(const ConvertCommand& o) {
  if (o.level != "raw") {
    spdlog::error("--format bvh takes the raw joint angles (no --level)");
    return kExitUsage;
  }
  Status status;
  const bytes::Bytes file = io::readFile(o.file, status, io::kMaxRecordingFileBytes);
  const bms::RecordedFrames recorded =
      status ? bms::framesFromRecording(file, status) : bms::RecordedFrames{};
  if (!status) {
    spdlog::error("{}: {}", o.file, status.reason());
    return exitFor(status);
  }
  const double frameSeconds =
      o.fps > 0 ? 1.0 / o.fps : creatures::medianFrameInterval(recorded.frames);
  const creatures::BvhText bvh = creatures::formatBvh(recorded.frames, frameSeconds);
  if (o.out.empty()) {
    std::cout << bvh.text << std::flush;
  } else if (const Status w = io::writeTextFileAtomic(o.out, bvh.text); !w) {
    spdlog::error("{}", w.reason());
    return kExitCheckFailed;
  }
  spdlog::info("{}: {} BVH frames of {} channels at {:.3f} Hz from {} model updates", o.file,
               bvh.frames, bvh.channels, 1.0 / frameSeconds, recorded.frames.size());
  if (recorded.problem) spdlog::warn("{}: {}", o.file, *recorded.problem);
  return kExitOk;
}

int runConvert(const ConvertCommand& o) {
  if (o.format == "mat") return runMat(o);
  if (o.format == "bvh") return runBvh(o);
  const auto format = server::parseSampleFormat(o.format);
  const auto level = bms::parseLevel(o.level);
  if (!format || !level) return kExitUsage;
  Status status;
  auto reader = server::RecordingReader::open(o.file, status);
  if (!reader) {
    spdlog::error("{}", status.reason());
    return kExitUnusable;
  }
  // The columns come from the first CALIBRATION (docs/bodydata-format.md:
  // every recording starts with one); without it there is no table to write.
  bms::RecordingEntry entry;
  if (!reader->next(entry) || !std::holds_alternative<bms::Calibration>(entry.message)) {
    spdlog::error(
        "{}: the recording does not start with a CALIBRATION, so its columns are "
        "unknown; nothing converted{}",
        o.file, reader->problem() ? " (" + *reader->problem() + ")" : "");
    return kExitUnusable;
  }
  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out, std::ios::trunc);
    if (!file) {
      spdlog::error("cannot write {}", o.out);
      return kExitCheckFailed;
    }
  }
  std::ostream& out = o.out.empty() ? std::cout : file;
  server::SampleFormatter formatter(*format, *level, false);
  bms::Differentiator differentiator;
  std::uint64_t rows = 0;
  for (bool more = true; more; more = reader->next(entry)) {
    if (const auto* c = std::get_if<bms::Calibration>(&entry.message)) {
      const auto text = formatter.calibration(*c);
      if (!text) {
        spdlog::error(
            "{}: the parts change to {} mid-file; one CSV holds one set of columns (stopped after "
            "{} rows)",
            o.file, bms::partList(c->config.mask), rows);
        return kExitCheckFailed;
      }
      if (!text->empty()) out << *text << '\n';
      differentiator.reset();
    } else if (auto* d = std::get_if<bms::DataRecord>(&entry.message)) {
      out << formatter.sample(differentiator.make(std::move(*d), entry.receivedAt), std::nullopt)
          << '\n';
      ++rows;
    }
  }
  out.flush();
  if (!out) {
    spdlog::error("writing {} failed", o.out.empty() ? "standard output" : o.out);
    return kExitCheckFailed;
  }
  spdlog::info("{} rows from {}", rows, o.file);
  if (reader->problem()) {
    if (reader->damaged()) {
      spdlog::error("{}: {} (the {} rows before it were converted)", o.file, *reader->problem(),
                    rows);
      return kExitDamaged;
    }
    spdlog::warn("{}: {}", o.file,
                 *reader->problem());  // a torn tail: every complete record was converted
  }
  return kExitOk;
}

}  // namespace

void registerConvertCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ConvertCommand>();
  CLI::App* sub = root.add_subcommand(
      "convert",
      "Convert a body-data recording to CSV (named columns), JSON lines, text, a MATLAB v5 MAT "
      "file or BVH motion");
  sub->add_option("file", o->file, "The recording (docs/bodydata-format.md)")->required();
  sub->add_option("--out,-o", o->out, "Output file (default: standard output)");
  sub->add_option("--format", o->format,
                  "csv, json (one object per line), text, mat (MATLAB v5: one struct per body "
                  "part with values, names and units) or bvh (the graphical body's hierarchy and "
                  "the recorded joint angles)")
      ->check(CLI::IsMember({"csv", "json", "text", "mat", "bvh"}))
      ->capture_default_str();
  sub->add_option("--fps", o->fps,
                  "bvh: frames per second (default: the recording's median update rate)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--level", o->level,
                  "raw values, velocity or acceleration (derivatives per second)")
      ->check(CLI::IsMember({"raw", "velocity", "acceleration"}))
      ->capture_default_str();
  onChosen(sub, action, [o] { return runConvert(*o); });
}

}  // namespace director::app
