// SPDX-License-Identifier: MIT
/// @file
/// @brief `director calibrate glove|body|eye --rig RIG -o FILE`: walks a person through a
///        calibration procedure of thesis 3.2.2 e on the rig's devices — each pose prompted on
///        the terminal with a progress bar and the live value being measured, a pose that was
///        not held still asked for again — and writes the subject file the rig loads
///        (rig/calibration_session.hpp). With --emulate the scripted subject performs the poses.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/body/calibration.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/scheduler.hpp"
#include "io/file.hpp"
#include "io/runner.hpp"
#include "rig/calibration_session.hpp"
#include "rig/live/live_rig.hpp"
#include "rig/sim_rig.hpp"

namespace director::app {
namespace {

using namespace std::chrono_literals;
using Phase = rig::CalibrationSession::Progress::Phase;

struct CalibrateOptions {
  std::string procedure;
  std::string rig;
  std::string out;
  std::string subject;
  std::string base;
  std::string emulatedSubject;
  bool emulate = false;
  bool virtualTime = false;
};

bool readCalibration(const std::string& path, const body::Rig& rig, body::SubjectCalibration* out) {
  Status status;
  const std::string text = io::readTextFile(path, status);
  if (status) status = body::parseCalibration(text, body::SubjectCalibration::nominal(rig), out);
  if (!status) spdlog::error("{}: {}", path, status.reason());
  return status.isOk();
}

// The terminal: a line per prompt and outcome; while settling and holding
// a progress bar redrawn in place on a terminal (every 10th update elsewhere).
class Terminal {
 public:
  Terminal() : tty_(isatty(STDOUT_FILENO) != 0) {}
  void show(const rig::CalibrationSession::Progress& p) {
    const bool running = p.phase == Phase::Settling || p.phase == Phase::Holding;
    if (!running) endBar();
    switch (p.phase) {
      case Phase::WaitingForReady:
        break;
      case Phase::Settling:
        if (p.fraction == 0.0) {
          std::printf("\nstep %zu/%zu: %s%s\n  %s\n", p.step + 1, p.steps, p.name.c_str(),
                      p.attempt > 1 ? (" (attempt " + std::to_string(p.attempt) + ")").c_str()
                                    : "",
                      p.instruction.c_str());
        }
        bar(p, "get ready");
        break;
      case Phase::Holding:
        bar(p, "hold still");
        break;
      case Phase::NotStill:
        std::printf("  not held still (spread %.2f, at most %.2f): once more\n", p.spread,
                    p.spreadLimit);
        break;
      case Phase::Accepted:
        std::printf("  held: spread %.2f (at most %.2f), %s %.1f\n", p.spread, p.spreadLimit,
                    p.liveLabel.c_str(), p.live);
        break;
      case Phase::Finished:
        if (p.status) std::printf("\ncalibration computed\n");
        break;
    }
    std::fflush(stdout);
  }

 private:
  void bar(const rig::CalibrationSession::Progress& p, const char* what) {
    if (!tty_ && ++updates_ % 10 != 1 && p.fraction < 1.0) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(p.fraction * kWidth + 0.5);
    std::string b(static_cast<std::size_t>(filled), '#');
    b.resize(kWidth, '.');
    std::printf("%s  [%s] %3.0f%% %-10s %s %7.1f  spread %.2f/%.2f%s", tty_ ? "\r" : "", b.c_str(),
                100 * p.fraction, what, p.liveLabel.c_str(), p.live, p.spread, p.spreadLimit,
                tty_ ? "" : "\n");
    open_ = tty_;
  }
  void endBar() {
    if (open_) std::printf("\n");
    open_ = false;
  }
  bool tty_;
  bool open_ = false;
  unsigned updates_ = 0;
};

int runCalibrate(const CalibrateOptions& o) {
  const auto procedure = rig::parseProcedure(o.procedure);
  if (!procedure) return kExitUsage;  // CLI11 checks the names
  if (o.virtualTime && !o.emulate) {
    spdlog::error("--virtual runs emulated devices only: add --emulate");
    return kExitUsage;
  }
  Status status;
  const std::string text = io::readTextFile(o.rig, status);
  rig::RigFile rigFile;
  if (status) status = rig::parseRigFile(text, o.rig, &rigFile);
  if (!status) {
    spdlog::error("--rig: {}", status.reason());
    return kExitUsage;
  }
  if (o.emulate) rigFile.forceEmulators();

  // The subject the result starts from: --base, else the rig's own file,
  // else the rig's nominal subject.
  body::SubjectCalibration base = body::SubjectCalibration::nominal(rigFile.body);
  std::string basePath = o.base;
  if (basePath.empty() && rigFile.calibrationFile) {
    const std::filesystem::path p(*rigFile.calibrationFile);
    basePath = p.is_absolute() ? p.string() : (std::filesystem::path(o.rig).parent_path() / p).string();
  }
  if (!basePath.empty() && !readCalibration(basePath, rigFile.body, &base)) return kExitUsage;
  if (!o.subject.empty()) base.subject = o.subject;

  // The emulated person: --emulated-subject (their true dimensions,
  // mountings and sensors), else the rig's nominal subject; performing the plan.
  body::SubjectCalibration truth = body::SubjectCalibration::nominal(rigFile.body);
  if (!o.emulatedSubject.empty() && !readCalibration(o.emulatedSubject, rigFile.body, &truth))
    return kExitUsage;
  const body::CalibrationPlan plan = rig::planOf(*procedure);
  motion::MotionScript performance;
  if (const Status s = motion::MotionScript::parse(motion::calibrationScriptText(plan), &performance);
      !s) {
    spdlog::error("calibration motion: {}", s.reason());
    return kExitCheckFailed;
  }
  motion::ScriptedSubject subject(rigFile.body, truth, performance);

  VirtualScheduler scheduler;
  io::RealtimeRunner runner;
  std::unique_ptr<rig::RigFacade> facade;
  if (o.virtualTime) {
    facade = std::make_unique<rig::SimRig>(scheduler, rigFile, subject, base, 1);
  } else {
    rig::LiveRigOptions options;
    options.serve = false;
    options.onLinkWarning = [](const std::string& device, const std::string& warning) {
      spdlog::warn("{}: {}", device, warning);
    };
    facade = std::make_unique<rig::LiveRig>(runner, rigFile, subject, base, options);
  }
  if (const Status s = facade->start(); !s) {
    spdlog::error("{}", s.reason());
    return kExitCheckFailed;
  }
  std::printf("%s calibration of %s on rig '%s' (%s%s): %zu steps, about %.0f s\n",
              std::string(rig::procedureName(*procedure)).c_str(), base.subject.c_str(),
              rigFile.name.c_str(), o.emulate ? "emulated subject, " : "",
              std::string(facade->timeBase()).c_str(), plan.steps.size(), toSeconds(plan.total()));
  std::printf("waiting for the devices...\n");
  std::fflush(stdout);
  const auto allFresh = [&] {
    const auto devices = facade->layer().status();
    if (devices.empty()) return false;
    for (const rig::DeviceStatus& d : devices)
      if (d.stale) return false;
    return true;
  };
  if (!facade->runUntil(allFresh, 30s)) {
    for (const rig::DeviceStatus& d : facade->layer().status())
      if (d.stale) spdlog::error("{}: no data ({})", d.name, d.state);
    spdlog::error("the devices did not all deliver within 30 s");
    facade->stop();
    return kExitCheckFailed;
  }

  rig::CalibrationSession session(facade->executor(), *procedure, rigFile, base, false);
  Terminal terminal;
  session.onProgress([&](const rig::CalibrationSession::Progress& p) { terminal.show(p); });
  facade->layer().onBodyInput([&](const rig::BodyInput& in) { session.add(in); });
  subject.setStart(facade->executor().now());  // the emulated subject begins the plan now
  session.start();
  const Duration limit = plan.total() * rig::CalibrationSession::kMaxAttempts + 10s;
  facade->runUntil([&] { return session.finished(); }, limit);
  facade->stop();
  if (!session.finished()) {
    spdlog::error("the calibration did not finish within {:.0f} s", toSeconds(limit));
    return kExitCheckFailed;
  }
  if (!session.status()) {
    spdlog::error("{}", session.status().reason());
    return kExitCheckFailed;
  }
  if (const Status s = io::writeTextFileAtomic(o.out, body::formatCalibration(session.result()));
      !s) {
    spdlog::error("{}", s.reason());
    return kExitCheckFailed;
  }
  std::printf("wrote %s (subject %s); the rig loads it with `calibration: %s`\n", o.out.c_str(),
              session.result().subject.c_str(), o.out.c_str());
  return kExitOk;
}

}  // namespace

void registerCalibrateCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* sub = root.add_subcommand(
      "calibrate",
      "Calibrate a subject on a rig (thesis 3.2.2 e): walks you through each pose of the glove, "
      "body or eye procedure and writes the subject file the rig loads");
  sub->add_option("procedure", o->procedure, "glove, body or eye")
      ->required()
      ->check(CLI::IsMember({"glove", "gloves", "body", "eye"}));
  sub->add_option("--rig", o->rig, "The rig file (docs/rig.md)")->required();
  sub->add_option("--out,-o", o->out, "The subject file to write (docs/body-model.md)")->required();
  sub->add_option("--subject", o->subject, "The subject's name in the file");
  sub->add_option("--base", o->base,
                  "The subject file to start from (default: the rig's calibration file, else the "
                  "rig's nominal subject); what the procedure does not measure is kept");
  sub->add_flag("--emulate", o->emulate,
                "Emulated devices on ptys, the scripted subject performing the poses");
  sub->add_option("--emulated-subject", o->emulatedSubject,
                  "With --emulate: the emulated person's true calibration (default: nominal)");
  sub->add_flag("--virtual", o->virtualTime,
                "With --emulate: in virtual time over simulated wires (as fast as it computes)");
  onChosen(sub, action, [o] { return runCalibrate(*o); });
}

}  // namespace director::app
