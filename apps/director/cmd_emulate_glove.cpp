// SPDX-License-Identifier: MIT
/// @file
/// @brief `director emulate glove`: one emulated CyberGlove (CGIU + 18- or 22-sensor glove) on a
///        pty or TCP port, until SIGINT/SIGTERM. Prints `link glove-<hand> <path>` first, for
///        scripts and the bench to read.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "apps/director/motion_file.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/device/fault_schedule.hpp"
#include "emulators/cyberglove/faults.hpp"
#include "rig/devices/glove.hpp"
#include "emulators/cyberglove/device.hpp"
#include "emulators/cyberglove/raw_script.hpp"
#include "io/file.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"
#include "io/signals.hpp"

namespace director::app {
namespace {

struct GloveOptions {
  std::string hand = "right";
  int sensors = 18;
  std::uint32_t baud = 115200;
  std::string link = "pty";
  bool allowRemote = false;
  std::string rawMotion;
  std::string motion;
  std::vector<std::string> faults;
  int restValue = 128;
};

int runEmulateGlove(const GloveOptions& o) {
  const glove::Hand hand = *glove::parseHand(o.hand);
  std::string error;
  const auto spec = io::LinkSpec::parse(o.link, &error);
  if (!spec) {
    spdlog::error("--link {}: {}", o.link, error);
    return kExitUsage;
  }
  std::vector<device::Fault> faults;
  for (const std::string& text : o.faults) {
    const auto f = device::parseFault(text, glove::faultKinds(), &error);
    if (!f) {
      spdlog::error("--fault: {}", error);
      return kExitUsage;
    }
    faults.push_back(*f);
  }
  if (!o.rawMotion.empty() && !o.motion.empty()) {
    spdlog::error("give --motion (a body motion) or --raw-motion (raw sensor values), not both");
    return kExitUsage;
  }
  std::optional<glove::RawScript> script;
  if (!o.rawMotion.empty()) {
    Status status;
    const std::string text = io::readTextFile(o.rawMotion, status);
    if (!status) {
      spdlog::error("--raw-motion: {}", status.reason());
      return kExitUsage;
    }
    script = glove::RawScript::parse(text, &error);
    if (!script) {
      spdlog::error("{}: {}", o.rawMotion, error);
      return kExitUsage;
    }
  }
  // A body motion: the forward model of a scripted subject wearing this
  // glove (the default rig's, with this glove's sensor count).
  std::optional<motion::ScriptedSubject> subject;
  std::string motionName;
  if (!o.motion.empty()) {
    motion::MotionScript bodyMotion;
    if (!loadMotionScript(o.motion, &bodyMotion, &motionName)) return kExitUsage;
    body::Rig rig = body::defaultRig();
    for (auto& g : rig.gloves) g.sensors = o.sensors;
    subject.emplace(motion::ScriptedSubject::nominal(rig, bodyMotion));
  }

  io::RealtimeRunner runner;
  const link::LineSettings line = link::serial8N1(o.baud);
  Status status;
  auto deviceLink = openEmulatorLink(runner, *spec, line, o.allowRemote, status);
  if (!deviceLink) {
    spdlog::error("cannot open {}: {}", spec->toString(), status.reason());
    return openFailureExit(status);
  }
  // Script time 0 is when the emulator starts serving.
  const Instant start = runner.now();
  std::unique_ptr<glove::SensorSource> source;
  if (script) {
    source = std::make_unique<glove::RawScriptSource>(*script, start);
  } else if (subject) {
    subject->setStart(start);
    source = std::make_unique<rig::SubjectGloveSource>(
        *subject, hand == glove::Hand::Left ? body::Side::Left : body::Side::Right);
  } else {
    source = std::make_unique<glove::ConstantSource>(
        glove::ConstantSource::uniform(static_cast<std::uint8_t>(o.restValue)));
  }
  glove::DeviceConfig config;
  config.sensors = static_cast<std::uint8_t>(o.sensors);
  config.hand = hand;
  config.baud = o.baud;
  glove::GloveDevice cgiu(runner, deviceLink->device(), *source, config);
  device::FaultSchedule schedule(runner, [&](const device::Fault& f) { return cgiu.inject(f); });
  schedule.onFired([](const device::Fault& f, const Status& s) {
    if (!s) spdlog::error("device fault {}: {}", f.describe(), s.reason());
  });
  for (const auto& f : faults) schedule.add(f, start);

  std::cout << "link glove-" << glove::handName(hand) << " " << deviceLink->path() << std::endl;
  spdlog::info(
      "emulating a {}-sensor {}-hand CyberGlove at {} on {} ({})", o.sensors, glove::handName(hand),
      line.toString(), deviceLink->path(),
      script    ? "raw motion " + o.rawMotion
      : subject ? "motion " + motionName
                : "hand at rest, every sensor " + std::to_string(o.restValue));
  for (const auto& f : faults) spdlog::info("device fault scheduled: {}", f.describe());

  const int rc = io::runUntilSignal(runner);
  const auto& c = cgiu.counters();
  spdlog::info(
      "served {} commands, {} records ({} with e s, {} with e g), {} unknown, {} bad numbers, "
      "{} resets",
      c.commands, c.records, c.recordsTooFast, c.recordsUnplugged, c.unknownCommands, c.badNumbers,
      c.resets);
  return rc;
}

}  // namespace

void registerEmulateGloveCommand(CLI::App& emulate, Action& action) {
  auto o = std::make_shared<GloveOptions>();
  CLI::App* glove = emulate.add_subcommand(
      "glove",
      "Emulate a CyberGlove (CGIU with an 18- or 22-sensor glove) byte-exactly: binary and ASCII "
      "commands, G/S records at the T period, e s when T is too short for the line. Prints "
      "'link glove-<hand> <path>', then serves until SIGINT/SIGTERM (docs/cyberglove.md)");
  glove->add_option("--hand", o->hand, "Which glove: left or right")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  glove->add_option("--sensors", o->sensors, "18 or 22 sensors (spec §5)")
      ->check(CLI::IsMember({18, 22}))
      ->capture_default_str();
  std::vector<std::uint32_t> bauds;
  for (std::uint32_t b : glove::listedBauds()) bauds.push_back(b);
  glove->add_option("--baud", o->baud, "The CGIU's line rate (8N1; spec §1, §6.2)")
      ->check(CLI::IsMember(bauds))
      ->capture_default_str();
  glove
      ->add_option("--link", o->link,
                   std::string("Where to serve: ") + std::string(io::kDeviceLinkSpecHelp))
      ->capture_default_str();
  addAllowRemoteFlag(glove, o->allowRemote);
  glove->add_option("--motion", o->motion,
                    "Body motion: a built-in (`director motion list`), a motion-script file or a "
                    "body-data recording, "
                    "through the body model's forward model");
  glove
      ->add_option("--raw-motion", o->rawMotion,
                   "Raw-value script: timed raw sensor values, linearly interpolated, with "
                   "switch and plug events (format in docs/cyberglove.md)")
      ->check(CLI::ExistingFile);
  glove
      ->add_option("--rest", o->restValue,
                   "Without --motion or --raw-motion: the raw value of every sensor")
      ->check(CLI::Range(1, 254))
      ->capture_default_str();
  glove->add_option("--fault", o->faults,
                    "Device fault KIND@WHEN[:key=value,...], repeatable (docs/scenarios.md, "
                    "Faults): unplug@5:for=1.5, replug@6, garbage@10:count=32, "
                    "lost-byte@3:index=5, truncate@4:count=10, silence@20:for=1.5, reset@30");
  onChosen(glove, action, [o] { return runEmulateGlove(*o); });
}

}  // namespace director::app
