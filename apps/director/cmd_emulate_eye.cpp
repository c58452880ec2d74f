// SPDX-License-Identifier: MIT
/// @file
/// @brief `director emulate eye`: the emulated eye tracker (ISCAN Raw Binary or ASL Serial Out,
///        docs/eyetracker.md) on a pty or TCP port. Prints `link eye <path>`, then serves until
///        SIGINT/SIGTERM.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "apps/director/motion_file.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/device/fault_schedule.hpp"
#include "emulators/eyetracker/faults.hpp"
#include "rig/devices/eye.hpp"
#include "core/bytes.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/eyetracker/raw_script.hpp"
#include "io/file.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"
#include "io/signals.hpp"

namespace director::app {
namespace {

struct EmulateEyeOptions {
  std::string protocol = "iscan";
  double rateHz = 60.0;
  std::uint32_t baud = 0;  ///< 0: the protocol's default
  std::string link = "pty";
  bool allowRemote = false;
  std::string rawMotion;  ///< a raw eye script file
  std::string motion;     ///< a body motion (built-in name or file)
  ///< neither: the built-in nine-point tour
  std::string channels = "pupil_h,pupil_v,cr_h,cr_v";
  std::vector<std::string> faults;
  double aslCountsPerPixel = 10.0;
  std::uint64_t seed = 1;
};

int usage(const std::string& message) {
  spdlog::error("{}", message);
  return kExitUsage;
}

int runEmulateEye(const EmulateEyeOptions& o) {
  const auto protocol = eye::parseEyeProtocol(o.protocol);
  if (!protocol) return usage("--protocol must be iscan or asl");
  eye::EyeDeviceConfig config;
  config.protocol = *protocol;
  config.rateHz = o.rateHz;
  config.aslCountsPerPixel = o.aslCountsPerPixel;
  config.seed = o.seed;
  if (o.baud != 0) config.line = link::serial8N1(o.baud);
  Status status;
  const auto layout = eye::IscanLayout::parse(o.channels, &status);
  if (!layout) return usage("--channels: " + status.reason());
  config.layout = *layout;
  if (Status s = eye::EyeDevice::validate(config); !s) return usage(s.reason());

  // §4: one record per field, never faster than the wire; refuse a line
  // that cannot carry the rate rather than silently skipping fields.
  const link::LineSettings line = config.line.value_or(eye::defaultLineSettings(*protocol));
  const std::size_t recordBytes =
      *protocol == eye::EyeProtocol::Iscan ? config.layout.packetLength() : eye::kAslRecordLength;
  const Duration recordTime =
      line.charactersEnd(kTimeZero, static_cast<std::int64_t>(recordBytes)) - kTimeZero;
  const Duration period = fromSeconds(1.0 / config.rateHz);
  if (recordTime > period) {
    return usage("at " + line.toString() + " a " + std::to_string(recordBytes) +
                 "-byte record takes " + formatDuration(recordTime) + ", longer than a " +
                 formatDuration(period) + " field at " + eye::formatHz(config.rateHz) +
                 " Hz: choose a faster --baud");
  }

  if (!o.rawMotion.empty() && !o.motion.empty())
    return usage("give --motion (a body motion) or --raw-motion (a raw eye script), not both");
  std::string scriptText(eye::defaultRawEyeScript());
  if (!o.rawMotion.empty()) {
    scriptText = io::readTextFile(o.rawMotion, status);
    if (!status) return usage("--raw-motion: " + status.reason());
  }
  auto script = eye::RawEyeScript::parse(scriptText, &status);
  if (!script)
    return usage((o.rawMotion.empty() ? "built-in script" : o.rawMotion) + ": " +
                 status.reason());
  // A body motion: the eye angles of a scripted subject through the
  // inverse of the nominal nine-point calibration (forward model).
  std::optional<motion::ScriptedSubject> subject;
  std::string motionName;
  if (!o.motion.empty()) {
    motion::MotionScript bodyMotion;
    if (!loadMotionScript(o.motion, &bodyMotion, &motionName)) return kExitUsage;
    subject.emplace(motion::ScriptedSubject::nominal(body::defaultRig(), bodyMotion));
  }

  std::string specError;
  const auto spec = io::LinkSpec::parse(o.link, &specError);
  if (!spec) return usage("--link: " + specError);

  io::RealtimeRunner runner;
  auto deviceLink = openEmulatorLink(runner, *spec, line, o.allowRemote, status);
  if (!deviceLink) {
    spdlog::error("{}", status.reason());
    return openFailureExit(status);
  }

  const Instant origin = runner.now();
  std::vector<device::Fault> faults;
  for (const std::string& text : o.faults) {
    std::string error;
    const auto fault = device::parseFault(text, eye::faultKinds(), &error);
    if (!fault) return usage("--fault: " + error);
    if (fault->is(eye::kSilenceUntilStart) && *protocol != eye::EyeProtocol::Iscan)
      return usage("--fault: silence until start needs ISCAN (an ASL tracker takes no commands)");
    faults.push_back(*fault);
  }

  eye::ScriptedEyeSource rawSource(std::move(*script), origin);
  std::optional<rig::SubjectEyeSource> bodySource;
  if (subject) {
    subject->setStart(origin);
    bodySource.emplace(*subject);
  }
  eye::EyeSensorSource& source =
      bodySource ? static_cast<eye::EyeSensorSource&>(*bodySource) : rawSource;
  eye::EyeDevice tracker(runner, deviceLink->device(), source, config);
  tracker.onOutputChanged([](bool on, std::optional<std::uint8_t> hostByte, Instant) {
    const std::string cause =
        hostByte ? " (host sent " + bytes::toHex(bytes::ByteSpan(&*hostByte, 1)) + ")" : "";
    spdlog::info("eye: output {}{}", on ? "on" : "off", cause);
  });
  device::FaultSchedule schedule(runner, [&](const device::Fault& f) { return tracker.inject(f); });
  schedule.onFired([](const device::Fault& f, const Status& s) {
    if (!s) spdlog::error("eye: device fault {}: {}", f.describe(), s.reason());
  });
  for (const auto& fault : faults) {
    schedule.add(fault, origin);
    spdlog::info("eye: fault scheduled: {}", fault.describe());
  }
  if (Status s = tracker.powerOn(); !s) return usage(s.reason());

  std::cout << "link eye " << deviceLink->path() << std::endl;
  spdlog::info(
      "eye: {} at {} Hz, {}{}{}", eye::eyeProtocolName(*protocol), config.rateHz, line.toString(),
      *protocol == eye::EyeProtocol::Iscan
          ? ", channels " + config.layout.toString() + ", waiting for a start byte (0x84 or 0x80)"
          : ", streaming",
      subject                ? ", motion " + motionName
      : o.rawMotion.empty() ? ", built-in nine-point tour"
                            : ", raw motion " + o.rawMotion);
  const int rc = io::runUntilSignal(runner);
  const eye::EyeDeviceCounters& c = tracker.counters();
  spdlog::info(
      "eye: {} fields, {} records sent ({} bytes), {} skipped (line busy), {} skipped (output "
      "lagging), {} silenced, {} start / {} stop commands, {} markers, {} other host bytes, {} "
      "faults applied",
      c.fields, c.recordsSent, c.bytesSent, c.fieldsSkippedLineBusy, c.fieldsSkippedBacklog,
      c.fieldsSilenced, c.startCommands, c.stopCommands, c.markers, c.unknownBytes,
      c.faultsApplied);
  return rc;
}

}  // namespace

void registerEmulateEyeCommand(CLI::App& emulate, Action& action) {
  auto o = std::make_shared<EmulateEyeOptions>();
  CLI::App* eye = emulate.add_subcommand(
      "eye",
      "Emulated head-mounted eye tracker: ISCAN Raw Binary (default; silent until the host "
      "sends start 0x84 or 0x80) or ASL 12-byte Serial Out records (streams at once)");
  eye->add_option("--protocol", o->protocol, "iscan or asl")
      ->check(CLI::IsMember({"iscan", "asl"}))
      ->capture_default_str();
  eye->add_option("--rate", o->rateHz, "Field rate in Hz: 59.94, 60, 120 or 240")
      ->capture_default_str();
  eye->add_option("--baud", o->baud, "Line speed (8N1); default 115200 (iscan) or 57600 (asl)");
  eye->add_option("--link", o->link,
                  std::string("Where to serve: ") + std::string(io::kDeviceLinkSpecHelp))
      ->capture_default_str();
  addAllowRemoteFlag(eye, o->allowRemote);
  eye->add_option("--raw-motion", o->rawMotion,
                  "Raw eye script (docs/eyetracker.md, 'Raw motion scripts'); default: a "
                  "built-in ten-second nine-point tour with one blink");
  eye->add_option("--motion", o->motion,
                  "Body motion: a built-in (`director motion list`), a motion-script file or a "
                  "body-data recording; "
                  "the eye angles through the nominal nine-point calibration");
  eye->add_option("--channels", o->channels,
                  "ISCAN channels in DQW order: pupil_h, pupil_v, cr_h, cr_v, pupil_diameter, "
                  "pcr_h, pcr_v, serin0")
      ->capture_default_str();
  eye->add_option("--fault", o->faults,
                  "Device fault KIND@WHEN[:key=value,...], repeatable (docs/scenarios.md, "
                  "Faults): blink@5s:for=200ms, garbage@3:count=8, lost-byte@4[:index=I], "
                  "truncate@4[:count=N], silence@6:for=2s, silence-until-start@6");
  eye->add_option("--asl-counts-per-pixel", o->aslCountsPerPixel,
                  "ASL horz/vert and pupil units per eye-image pixel")
      ->capture_default_str();
  eye->add_option("--seed", o->seed, "Seed for garbage faults")->capture_default_str();
  onChosen(eye, action, [o] { return runEmulateEye(*o); });
}

}  // namespace director::app
