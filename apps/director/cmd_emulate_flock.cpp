// SPDX-License-Identifier: MIT
/// @file
/// @brief `director emulate flock`: a whole Flock of Birds on ptys or TCP ports, served until
///        SIGINT/SIGTERM. Prints one `link <unit> <path>` line per port (unit = the FBB address of
///        the unit on that cable; 0 standalone).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "apps/director/motion_file.hpp"
#include "core/motion/scripted_subject.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"
#include "io/link_spec.hpp"
#include "io/signals.hpp"
#include "core/device/fault_schedule.hpp"
#include "emulators/flock_of_birds/faults.hpp"
#include "rig/devices/flock.hpp"

namespace director::app {
namespace {

struct FlockOptions {
  int birds = 4;  // the thesis rig: both glove cuffs, base of the neck, head
  bool standalone = false;
  bool ert = false;
  std::uint32_t baud = 115200;
  double rateHz = 100.0;
  std::string ports = "one";
  std::string link = "pty";
  bool allowRemote = false;
  std::string addressing = "normal";
  std::string quaternion = "matrix";
  std::vector<std::string> faults;
  double statusSeconds = 0.0;
  std::string motion = "idle";
};

/// The link of the unit on the `index`th port: pty:PATH and tcp:HOST:PORT
/// are numbered per port when there is more than one (PATH1, PATH2, ...;
/// PORT, PORT+1, ...; port 0 picks a free port for each).
io::LinkSpec specForPort(io::LinkSpec spec, int index, int address, bool several) {
  if (!several) return spec;
  if (spec.kind == io::LinkSpec::Kind::Pty && !spec.path.empty())
    spec.path += std::to_string(address);
  const bool tcp =
      spec.kind == io::LinkSpec::Kind::Tcp || spec.kind == io::LinkSpec::Kind::Rfc2217Server;
  if (tcp && spec.port != 0) {
    spec.port = static_cast<std::uint16_t>(spec.port + index);
  }
  return spec;
}

std::string statusLine(const fob::emu::DeviceStatus& s) {
  std::string line = "flock: " + std::string(s.configured ? "running" : "not configured") +
                     (s.sleeping ? " (asleep)" : "") + ", " +
                     fmt::format("{:.2f}", s.measurementRateHz) + " Hz, report rate " +
                     std::to_string(s.reportRateDivisor) + (s.groupMode ? ", group mode" : "") +
                     "; records sent";
  for (const auto& u : s.units) {
    line += " " + std::to_string(u.address) + ":" + std::to_string(u.recordsSent) +
            (u.streaming ? "s" : "") + (u.errorCode ? "!" + std::to_string(u.errorCode) : "");
  }
  const auto& c = s.counters;
  line +=
      "; commands " + std::to_string(c.commands) + " (invalid " +
      std::to_string(c.invalidCommands) + "), RTS resets " + std::to_string(c.rtsResets) +
      ", cycles skipped (line busy) " + std::to_string(c.cyclesSkippedLineBusy) +
      (s.lineSaturated ? " [LINE SATURATED: the baud cannot carry formats x birds x rate]" : "");
  return line;
}

int runEmulateFlock(const FlockOptions& o) {
  using namespace fob;
  std::string error;
  const auto spec = io::LinkSpec::parse(o.link, &error);
  if (!spec) {
    spdlog::error("--link: {}", error);
    return kExitUsage;
  }
  if (spec->kind == io::LinkSpec::Kind::Serial || spec->kind == io::LinkSpec::Kind::Usb ||
      spec->kind == io::LinkSpec::Kind::Rfc2217) {
    spdlog::error("--link {}: an emulator serves {}", o.link, io::kDeviceLinkSpecHelp);
    return kExitUsage;
  }
  AddressingMode addressing = AddressingMode::Normal;
  if (o.addressing == "expanded") addressing = AddressingMode::Expanded;
  if (o.addressing == "super-expanded") addressing = AddressingMode::SuperExpanded;
  if (o.standalone && (o.ert || o.birds != 1 || o.ports != "one")) {
    spdlog::error("--standalone is one bird (--birds 1) on one port, without --ert");
    return kExitUsage;
  }
  const int units = o.birds + (o.ert ? 1 : 0);
  if (!o.standalone && units > maxUnitAddress(addressing)) {
    spdlog::error("{} units do not fit {} addressing (at most {})", units, o.addressing,
                  maxUnitAddress(addressing));
    return kExitUsage;
  }
  if (!encodeDipSwitches(addressing, o.baud, o.standalone ? 0 : 1)) {
    spdlog::error("--baud {}: not a DIP-switch setting of {} addressing (§1.3)", o.baud,
                  o.addressing);
    return kExitUsage;
  }
  std::vector<device::Fault> faults;
  for (const std::string& text : o.faults) {
    const auto f = device::parseFault(text, emu::faultKinds(), &error);
    if (!f) {
      spdlog::error("--fault: {}", error);
      return kExitUsage;
    }
    faults.push_back(*f);
  }

  const bool perBird = o.ports == "per-bird";
  emu::FlockConfig config = o.standalone
                                ? emu::FlockConfig::standalone(o.baud)
                                : emu::FlockConfig::flock(o.birds, o.ert, o.baud,
                                                          perBird ? emu::PortLayout::PortPerBird
                                                                  : emu::PortLayout::OnePort);
  config.addressing = addressing;
  config.powerUpRateCount = measurementCountFor(o.rateHz, config.crystalMHz);
  config.quaternion = *parseQuaternionConvention(o.quaternion);

  motion::MotionScript script;
  std::string motionName;
  if (!loadMotionScript(o.motion, &script, &motionName)) return kExitUsage;
  // The default rig's sites (neck base, left cuff, right cuff, head band,
  // Figure 3.3) on the sensor birds in address order.
  const motion::ScriptedSubject subject =
      motion::ScriptedSubject::nominal(rig::bindBirdsInAddressOrder(body::defaultRig(), config),
                                       script);

  io::RealtimeRunner runner;
  std::vector<std::unique_ptr<io::DeviceLink>> links;  // outlive the device (declared first)
  rig::SubjectBirdSource motion(subject);  // the forward model of the scripted subject
  emu::FlockDevice flock(runner, config, motion);

  const std::vector<int> portUnits = rig::portAddresses(config);
  std::vector<link::DeviceEnd*> ends;
  for (std::size_t i = 0; i < portUnits.size(); ++i) {
    Status status;
    const io::LinkSpec s =
        specForPort(*spec, static_cast<int>(i), portUnits[i], portUnits.size() > 1);
    auto link = openEmulatorLink(runner, s, config.line, o.allowRemote, status);
    if (!link) {
      spdlog::error("{}: {}", s.toString(), status.reason());
      return openFailureExit(status);
    }
    std::cout << "link " << portUnits[i] << " " << link->path() << "\n";
    ends.push_back(&link->device());
    links.push_back(std::move(link));
  }
  if (const Status attached = rig::attachPorts(flock, ends); !attached) {
    spdlog::error("{}", attached.reason());
    return kExitCheckFailed;
  }
  std::cout.flush();
  spdlog::info("Flock of Birds: {} at {} 8N1, {} Hz, {} addressing; motion: {}",
               o.standalone ? std::string("standalone bird")
                            : std::to_string(o.birds) + " birds" + (o.ert ? " + ERC" : "") +
                                  (perBird ? ", one port per unit" : ", one port on the master"),
               o.baud, o.rateHz, o.addressing, motionName);
  device::FaultSchedule schedule(runner, [&](const device::Fault& f) { return flock.inject(f); });
  schedule.onFired([](const device::Fault& f, const Status& s) {
    if (!s) spdlog::error("device fault {}: {}", f.describe(), s.reason());
  });
  for (const auto& f : faults) {
    schedule.add(f, runner.now());
    spdlog::info("device fault scheduled: {}", f.describe());
  }
  PeriodicTimer statusTimer(runner);
  if (o.statusSeconds > 0) {
    statusTimer.startHz(
        runner.now() + fromSeconds(o.statusSeconds), 1.0 / o.statusSeconds,
        [&](std::int64_t, Instant) { spdlog::info("{}", statusLine(flock.status())); });
  }
  const int rc = io::runUntilSignal(runner);
  spdlog::info("{}", statusLine(flock.status()));
  return rc;
}

}  // namespace

void registerEmulateFlockCommand(CLI::App& emulate, Action& action) {
  auto o = std::make_shared<FlockOptions>();
  CLI::App* flock = emulate.add_subcommand(
      "flock",
      "Ascension Flock of Birds: a flock (or one standalone bird) answering every RS-232 command "
      "byte for byte. Prints `link <FBB address> <path>` per port, then serves until "
      "SIGINT/SIGTERM.");
  flock
      ->add_option("--birds", o->birds,
                   "Birds with sensors (FBB addresses 1..N, or 2..N+1 with --ert)")
      ->check(CLI::Range(1, 126))
      ->capture_default_str();
  flock->add_flag("--standalone", o->standalone,
                  "One standalone bird (FBB address 0) instead of a flock");
  flock->add_flag("--ert,--erc", o->ert,
                  "An extended-range controller with one ERT at address 1 (144 in full scale)");
  flock->add_option("--baud", o->baud, "DIP-switch baud of every unit (2400..115200)")
      ->capture_default_str();
  flock->add_option("--rate", o->rateHz, "Power-up measurement rate in Hz (the host can change it)")
      ->check(CLI::Range(20.0, 144.0))
      ->capture_default_str();
  flock->add_option("--ports", o->ports, "one: one cable on the master; per-bird: a cable per unit")
      ->check(CLI::IsMember({"one", "per-bird"}))
      ->capture_default_str();
  flock
      ->add_option(
          "--link", o->link,
          "pty, pty:LINKPATH, tcp:HOST:PORT or rfc2217-server:HOST:PORT (with several ports: "
          "LINKPATH<address>, PORT+i)")
      ->capture_default_str();
  addAllowRemoteFlag(flock, o->allowRemote);
  flock->add_option("--addressing", o->addressing, "FBB addressing mode (§1.3)")
      ->check(CLI::IsMember({"normal", "expanded", "super-expanded"}))
      ->capture_default_str();
  flock
      ->add_option(
          "--quaternion", o->quaternion,
          "Quaternion convention (§5.4, UNCERTAIN): matrix = the quaternion of M (default), "
          "sensor = of the sensor orientation")
      ->check(CLI::IsMember({"matrix", "sensor"}))
      ->capture_default_str();
  flock->add_option(
      "--fault", o->faults,
      "Device fault KIND@WHEN[:key=value,...] (docs/scenarios.md, Faults); kinds lost-byte, "
      "garbage, truncate, flip, silence, reset, error; keys bird, count, index, mask, code, for. "
      "Repeatable.");
  flock
      ->add_option("--motion", o->motion,
                    "What the subject does: a built-in motion (`director motion list`) or a "
                    "motion-script file or body-data recording; birds in address order sit on the neck base, left "
                    "cuff, right cuff and head band (Figure 3.3)")
      ->capture_default_str();
  flock
      ->add_option("--status", o->statusSeconds, "Log the flock's counters every this many seconds")
      ->check(CLI::NonNegativeNumber);
  onChosen(flock, action, [o] { return runEmulateFlock(*o); });
}

}  // namespace director::app
