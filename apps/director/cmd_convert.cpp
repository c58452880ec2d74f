// SPDX-License-Identifier: MIT
/// @file
/// @brief `director convert FILE`: a body-data recording as CSV with named columns (or JSON lines,
///        or text), one row per record.
#include <fstream>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/bms/values.hpp"
#include "server/recording_file.hpp"
#include "server/sample_format.hpp"

namespace director::app {
namespace {

struct ConvertCommand {
  std::string file;
  std::string out;
  std::string format = "csv";
  std::string level = "raw";
};

int runConvert(const ConvertCommand& o) {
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
      "convert", "Convert a body-data recording to CSV (named columns), JSON lines or text");
  sub->add_option("file", o->file, "The recording (docs/bodydata-format.md)")->required();
  sub->add_option("--out,-o", o->out, "Output file (default: standard output)");
  sub->add_option("--format", o->format, "csv, json (one object per line) or text")
      ->check(CLI::IsMember({"csv", "json", "text"}))
      ->capture_default_str();
  sub->add_option("--level", o->level,
                  "raw values, velocity or acceleration (derivatives per second)")
      ->check(CLI::IsMember({"raw", "velocity", "acceleration"}))
      ->capture_default_str();
  onChosen(sub, action, [o] { return runConvert(*o); });
}

}  // namespace director::app
