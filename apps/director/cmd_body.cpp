// SPDX-License-Identifier: MIT
/// @file
/// @brief `director body rig | calibration | ranges`: the body model's data files
///        (docs/body-model.md): check and print rig descriptions and subject calibrations, start a
///        calibration file for a subject, list joint ranges.
#include <cstdio>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/body/calibration.hpp"
#include "core/body/ranges.hpp"
#include "core/body/rig.hpp"
#include "core/body/sides.hpp"
#include "io/file.hpp"

namespace director::app {
namespace {

// The default rig, or the one in `path`.
bool loadRig(const std::string& path, body::Rig* rig) {
  if (path.empty()) {
    *rig = body::defaultRig();
    return true;
  }
  Status status;
  const std::string source = io::readTextFile(path, status);
  if (!status) {
    spdlog::error("{}", status.reason());
    return false;
  }
  if (Status s = body::parseRig(source, rig); !s) {
    spdlog::error("{}: {}", path, s.reason());
    return false;
  }
  return true;
}

int runRig(const std::string& path) {
  body::Rig rig;
  if (!loadRig(path, &rig)) return kExitUsage;
  std::cout << body::formatRig(rig);
  return kExitOk;
}

struct CalibrationOptions {
  std::string rig;
  std::string check;
  std::string subject;
  double statureCm = 175.0;
};

int runCalibration(const CalibrationOptions& o) {
  body::Rig rig;
  if (!loadRig(o.rig, &rig)) return kExitUsage;
  body::SubjectCalibration c = body::SubjectCalibration::nominal(rig, o.statureCm);
  if (!o.subject.empty()) c.subject = o.subject;
  if (!o.check.empty()) {
    Status status;
    const std::string source = io::readTextFile(o.check, status);
    if (!status) {
      spdlog::error("{}", status.reason());
      return kExitUsage;
    }
    body::SubjectCalibration parsed;
    if (Status s = body::parseCalibration(source, c, &parsed); !s) {
      spdlog::error("{}: {}", o.check, s.reason());
      return kExitUsage;
    }
    for (const body::GloveBinding& g : rig.gloves) {
      if (parsed.glove(g.side).sensors != g.sensors) {
        spdlog::error("{}: the {} glove is calibrated for {} sensors but the rig has {}", o.check,
                      body::sideName(g.side), parsed.glove(g.side).sensors, g.sensors);
        return kExitCheckFailed;
      }
    }
    c = parsed;
  }
  std::cout << body::formatCalibration(c);
  return kExitOk;
}

int runRanges(double statureCm) {
  const body::BodyDimensions dims = body::BodyDimensions::fromStature(statureCm);
  const body::Rig rig = body::defaultRig();
  std::printf("%-34s %9s %9s\n", "value", "min", "max");
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto part = static_cast<body::Part>(p);
    for (const body::Field& f : body::partLayout(part)) {
      const body::Range r = body::fieldRange(f, dims, rig.standingCm);
      std::printf("%-34s %9.1f %9.1f\n", body::fieldName(part, f).c_str(), r.min, r.max);
    }
  }
  return kExitOk;
}

}  // namespace

void registerBodyCommand(CLI::App& root, Action& action) {
  CLI::App* body = root.add_subcommand(
      "body", "The body model's rig and calibration files, and its joint ranges");
  body->require_subcommand(1);

  auto rigPath = std::make_shared<std::string>();
  CLI::App* rig = body->add_subcommand(
      "rig", "Check a rig file and print it in full (no file: the default rig)");
  rig->add_option("file", *rigPath, "Rig file (YAML)");
  onChosen(rig, action, [rigPath] { return runRig(*rigPath); });

  auto cal = std::make_shared<CalibrationOptions>();
  CLI::App* calibration =
      body->add_subcommand("calibration",
                           "Print a subject's calibration file: the nominal one for a stature, or "
                           "--check FILE to check one and print it in "
                           "full (fields it leaves out come from the nominal subject)");
  calibration->add_option("--rig", cal->rig, "Rig file (default: the built-in rig)");
  calibration->add_option("--stature", cal->statureCm, "Stature of the nominal subject, cm")
      ->check(CLI::Range(100.0, 230.0))
      ->capture_default_str();
  calibration->add_option("--subject", cal->subject, "Subject's name");
  calibration->add_option("--check", cal->check, "Calibration file to check");
  onChosen(calibration, action, [cal] { return runCalibration(*cal); });

  auto stature = std::make_shared<double>(175.0);
  CLI::App* ranges = body->add_subcommand(
      "ranges",
      "Print the range of every value a client receives, in Appendix B order (docs/body-model.md)");
  ranges->add_option("--stature", *stature, "Stature for the position ranges, cm")
      ->check(CLI::Range(100.0, 230.0))
      ->capture_default_str();
  onChosen(ranges, action, [stature] { return runRanges(*stature); });
}

}  // namespace director::app
