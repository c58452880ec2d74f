// SPDX-License-Identifier: MIT
/// @file
/// @brief `director motion list | show NAME | check FILE... | sample SCRIPT`: the built-in motions
///        and motion-script files (docs/motion-scripts.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/motion_file.hpp"
#include "core/body/text.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/script.hpp"
#include "io/file.hpp"

namespace director::app {
namespace {

namespace text = body::text;

std::string describeDuration(const motion::MotionScript& m) {
  const auto d = m.duration();
  if (!d) return "endless";
  return text::printf("%.2f s%s", *d, m.loop ? ", looping" : "");
}

int runList() {
  for (std::string_view name : motion::builtinScriptNames()) {
    motion::MotionScript m;
    (void)motion::MotionScript::parse(*motion::builtinScriptText(name), &m);
    std::printf("%-17s %-10s %s\n", std::string(name).c_str(), describeDuration(m).c_str(),
                m.description.c_str());
  }
  return kExitOk;
}

int runShow(const std::string& name) {
  const auto source = motion::builtinScriptText(name);
  if (!source) {
    spdlog::error("no built-in motion '{}' ({})", name, motion::builtinScriptList());
    return kExitUsage;
  }
  std::cout << *source;
  return kExitOk;
}

int runCheck(const std::vector<std::string>& paths) {
  int status = kExitOk;
  for (const std::string& path : paths) {
    motion::MotionScript m;
    std::string what;
    if (!loadMotionScript(path, &m, &what)) {
      status = kExitUsage;
      continue;
    }
    std::printf("%s: ok: '%s', %s, %zu keyframe tracks, %zu holds, %zu periodic terms%s\n",
                what.c_str(), m.name.c_str(), describeDuration(m).c_str(), m.keyframes.size(),
                m.holds.size(), m.periodic.size(), m.hasNoise ? ", with noise" : "");
  }
  return status;
}

struct SampleOptions {
  std::string script;
  double rateHz = 10.0;
  double durationS = 0.0;
  std::string channels;
};

int runSample(const SampleOptions& o) {
  motion::MotionScript m;
  std::string what;
  if (!loadMotionScript(o.script, &m, &what)) return kExitUsage;
  std::vector<std::size_t> columns;
  std::string_view list = o.channels;
  while (!list.empty()) {
    const auto comma = list.find(',');
    const std::string_view name = list.substr(0, comma);
    const auto c = motion::parseChannel(name);
    if (!c) {
      spdlog::error(
          "--channels: unknown channel '{}' (a DOF such as left.elbow.flex, or torso.x ... "
          "torso.yaw)",
          std::string(name));
      return kExitUsage;
    }
    columns.push_back(*c);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  if (columns.empty()) {
    for (std::size_t c = 0; c < motion::kChannelCount; ++c) columns.push_back(c);
  }
  const double length = o.durationS > 0 ? o.durationS : m.duration().value_or(10.0);
  std::printf("t");
  for (std::size_t c : columns) std::printf(",%s", std::string(motion::channelName(c)).c_str());
  std::printf(",eye.open\n");
  for (std::int64_t n = 0;; ++n) {
    const double t = static_cast<double>(n) / o.rateHz;
    if (t > length + 1e-9) break;
    const auto v = m.channelsAt(t);
    std::printf("%.4f", t);
    for (std::size_t c : columns) std::printf(",%.4f", v[c]);
    std::printf(",%d\n", m.eyeOpen(t) ? 1 : 0);
  }
  return kExitOk;
}

}  // namespace

void registerMotionCommand(CLI::App& root, Action& action) {
  CLI::App* motion = root.add_subcommand(
      "motion", "Built-in motions and motion-script files (docs/motion-scripts.md)");
  motion->require_subcommand(1);

  CLI::App* list =
      motion->add_subcommand("list", "List the built-in motions (gestures, idle, calibrations)");
  onChosen(list, action, [] { return runList(); });

  auto showName = std::make_shared<std::string>();
  CLI::App* show = motion->add_subcommand(
      "show", "Print a built-in motion's script text (a starting point for your own)");
  show->add_option("name", *showName, "Built-in motion")->required();
  onChosen(show, action, [showName] { return runShow(*showName); });

  auto checkPaths = std::make_shared<std::vector<std::string>>();
  CLI::App* check = motion->add_subcommand("check",
                                           "Parse motion scripts; report each one's length and "
                                           "contents, or its first error with line and field");
  check->add_option("files", *checkPaths, "Script files or built-in names")->required();
  onChosen(check, action, [checkPaths] { return runCheck(*checkPaths); });

  auto sample = std::make_shared<SampleOptions>();
  CLI::App* sampleCmd = motion->add_subcommand("sample",
                                               "Evaluate a script and print its channels as CSV (t "
                                               "in s, angles in degrees, torso.x/y/z in cm)");
  sampleCmd->add_option("script", sample->script, "Script file or built-in name")->required();
  sampleCmd->add_option("--rate", sample->rateHz, "Samples per second")
      ->check(CLI::Range(0.1, 10000.0))
      ->capture_default_str();
  sampleCmd
      ->add_option("--duration", sample->durationS,
                   "Seconds to print (default: the script's length, or 10 s)")
      ->check(CLI::NonNegativeNumber);
  sampleCmd->add_option("--channels", sample->channels, "Comma-separated channels (default: all)");
  onChosen(sampleCmd, action, [sample] { return runSample(*sample); });
}

}  // namespace director::app
