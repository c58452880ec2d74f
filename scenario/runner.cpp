// SPDX-License-Identifier: MIT
/// @file
/// @brief The one scenario run body, over a rig facade: SimRig in virtual
///        time, LiveRig in real time (runner.hpp).
#include "scenario/runner.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <sys/resource.h>
#include <unistd.h>
#include <utility>

#include "core/device/fault_schedule.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/scheduler.hpp"
#include "io/runner.hpp"
#include "rig/live/live_rig.hpp"
#include "rig/sim_rig.hpp"
#include "scenario/assertions.hpp"
#include "scenario/director_wiring.hpp"
#include "scenario/observer.hpp"

namespace director::scenario {
namespace {

// This process's user and system CPU seconds so far (all its threads).
std::pair<double, double> cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
  };
  return {s(u.ru_utime), s(u.ru_stime)};
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

link::Fault lineFault(const FaultSpec& f, Instant at) {
  using link::FaultKind;
  const device::Fault& d = f.fault;
  link::Fault lf;
  lf.kind = d.is(device::fault::kDrop)       ? FaultKind::DropBytes
            : d.is(device::fault::kFlip)     ? FaultKind::FlipBits
            : d.is(device::fault::kGarbage)  ? FaultKind::InsertGarbage
            : d.is(device::fault::kTruncate) ? FaultKind::Truncate
            : d.is(device::fault::kStall)    ? FaultKind::Stall
                                             : FaultKind::HangUp;
  lf.direction = f.direction;
  lf.atInstant = at;
  lf.count = std::max<std::uint32_t>(1, d.count.value_or(1));
  if (d.mask) lf.flipMask = *d.mask;
  lf.stall = d.lasting();
  lf.label = f.label;
  return lf;
}

// The device a fault's target names: a link's device ("flock-2" → "flock").
std::string deviceOfTarget(const rig::DeviceLayer& layer, const std::string& target) {
  for (const auto& a : layer.adapters()) {
    if (a->name() == target) return target;
    for (const auto& l : a->links()) {
      if (l.name == target) return a->name();
    }
  }
  return target;
}

std::vector<std::uint64_t> emittedSoFar(rig::RigFacade& rig) {
  std::vector<std::uint64_t> out;
  for (const auto& a : rig.layer().adapters()) out.push_back(rig.emulators().recordsSent(a->name()));
  return out;
}

void header(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  r.scenario = l.scenario.name;
  r.file = l.file.string();
  r.description = l.scenario.description;
  r.mode = o.mode == RunMode::Virtual    ? "virtual"
           : o.mode == RunMode::Realtime ? "realtime"
                                         : "against-rig";
  r.rig = l.rig.name;
  r.seed = o.seed.value_or(l.scenario.seed);
  r.durationSeconds = l.scenario.durationSeconds;
  r.plannedChecks = l.scenario.checks.size();
  r.wall.startedAt = utcNow();
}

// The one run body. `subject` is the scripted subject (nullptr: a real
// rig's wearer, whose truth is unknown); it starts at scenario time 0.
Status run(rig::RigFacade& rig, motion::ScriptedSubject& subject, bool scripted,
           Duration streamingLimit, const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  Executor& ex = rig.executor();
  const std::string file = l.file.string();
  if (const Status s = rig.start(); !s) return s;
  Observer obs(l, r, rig.layer(), scripted ? &subject : nullptr);
  for (const std::string& note : rig.notes()) r.notes.push_back(note);
  // Scenario time 0: every device of the rig delivering and a frame out
  // (not SimRig::runUntilStreaming, which also waits for a frame with no
  // stale part: never, on a partial rig).
  if (!rig.runUntil([&] { return rig.layer().streaming(); }, streamingLimit)) {
    r.notes.push_back("not every device was streaming after " +
                      std::to_string(std::chrono::duration_cast<std::chrono::seconds>(
                                         streamingLimit).count()) +
                      " s of " + std::string(rig.timeBase()));
  }
  const Instant origin = ex.now();
  subject.setStart(origin);
  obs.begin(origin, emittedSoFar(rig));

  DirectorWiring director(ex, l, origin, r);
  bms::ClientSession::Handlers handlers;
  handlers.sample = [&](const bms::BodySample& s) { obs.onClientSample(s, director.mc); };
  Status cs;
  auto client = rig.connect(
      bms::SessionConfig{body::kMaskAll, bms::toMilliHz(l.rig.everyFrameClientHz()), bms::Mode::Stream},
      handlers, cs);
  if (!client) return {cs.code(), "BMS client: " + cs.reason()};

  // Faults, at their instants.
  std::vector<std::unique_ptr<device::FaultSchedule>> schedules;
  for (const FaultSpec& f : l.scenario.faults) {
    const std::string where = file + ": fault at line " + std::to_string(f.line) + ": ";
    const std::string device = deviceOfTarget(rig.layer(), f.isLineFault() ? f.link : f.device);
    if (obs.indexOfName(device) >= obs.devices())
      return {Errc::InvalidArgument, where + "no device '" + device + "' in the rig"};
    const Instant at = origin + f.fault.at;
    if (f.isLineFault()) {
      auto* wire = rig.wire(f.link);
      if (!wire) {
        if (std::string(rig.timeBase()) != "virtual time") {
          r.notes.push_back("fault '" + f.label + "' not applied: line faults run in virtual time only");
          continue;
        }
        return {Errc::InvalidArgument, where + "no link '" + f.link + "'"};
      }
      wire->addFault(lineFault(f, at));
      obs.fault(f, at, device);
      continue;
    }
    const rig::DeviceAdapter* adapter = rig.layer().adapter(device);
    const auto kinds = adapter->faultKinds();
    if (std::find(kinds.begin(), kinds.end(), f.fault.kind) == kinds.end())
      return {Errc::InvalidArgument, where + device::unsupportedFault(device, f.fault.kind, kinds).reason()};
    rig::EmulatedDevice* emulated = rig.emulators().device(device);
    if (!scripted || !emulated) {
      r.notes.push_back("fault '" + f.label + "' not applied: the device is not emulated");
      continue;
    }
    obs.fault(f, at, device);
    auto schedule = std::make_unique<device::FaultSchedule>(
        ex, [emulated](const device::Fault& fault) { return emulated->inject(fault); });
    schedule->add(f.fault, origin);
    schedules.push_back(std::move(schedule));
  }

  const Instant end = origin + fromSeconds(l.scenario.durationSeconds);
  PeriodicTimer tick(ex);
  tick.startHz(origin + std::chrono::seconds(1), 1.0, [&](std::int64_t, Instant) {
    if (!o.progress) return;
    RunResult partial = r;
    obs.progress(partial, ex.now());
    o.progress(partial, toSeconds(ex.now() - origin));
  });
  rig.runUntil(end);
  tick.stop();
  for (const auto& s : schedules) {
    if (!s->status()) return {Errc::InvalidArgument, file + ": " + s->status().reason()};
  }
  obs.finish(std::min(ex.now(), end), emittedSoFar(rig));
  client->close();
  rig.stop();
  return Status::ok();
}

Status runVirtual(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  VirtualScheduler scheduler;
  motion::MotionScript script = l.motion;
  script.noise.seed = r.seed;
  motion::ScriptedSubject subject(l.rig.body, l.calibration, script, kTimeZero);
  subject.setNoise(l.scenario.noise);
  rig::SimRig sim(scheduler, l.rig, subject, l.calibration, r.seed);
  return run(sim, subject, true, std::chrono::seconds(30), l, o, r);
}

Status runLive(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  io::RealtimeRunner runner;
  motion::MotionScript script = l.motion;
  script.noise.seed = r.seed;
  motion::ScriptedSubject subject(l.rig.body, l.calibration, script, kTimeZero);
  subject.setNoise(l.scenario.noise);
  rig::LiveRigOptions lo;
  lo.server.port = 0;
  lo.seed = r.seed;
  lo.onLinkWarning = [&r](const std::string& device, const std::string& warning) {
    r.notes.push_back("link " + device + ": " + warning);
  };
  rig::LiveRig live(runner, l.rig, subject, l.calibration, lo);
  return run(live, subject, o.mode != RunMode::AgainstRig, std::chrono::seconds(20), l, o, r);
}

}  // namespace

Status runScenario(const LoadedScenario& l, const RunOptions& o, RunResult* out) {
  RunResult r;
  header(l, o, r);
  const auto wall0 = std::chrono::steady_clock::now();
  const auto [user0, system0] = cpuSeconds();
  const Status s = o.mode == RunMode::Virtual ? runVirtual(l, o, r) : runLive(l, o, r);
  if (!s) return s;
  r.wall.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto [user1, system1] = cpuSeconds();
  ProcessCpu self;
  self.name = "director bench (emulators, drivers, model, server, client)";
  self.pid = static_cast<int>(getpid());
  self.userSeconds = user1 - user0;
  self.systemSeconds = system1 - system0;
  self.percentOfOneCore =
      r.wall.seconds > 0 ? (self.userSeconds + self.systemSeconds) / r.wall.seconds * 100.0 : 0.0;
  r.wall.cpuSeconds = self.userSeconds + self.systemSeconds;
  r.wall.processes = {self};
  r.wall.scenarioSecondsPerCpuSecond =
      r.wall.cpuSeconds > 0 ? r.durationSeconds / r.wall.cpuSeconds : 0.0;
  JudgeOptions jo;
  jo.scriptedSubject = o.mode != RunMode::AgainstRig;
  judge(l.scenario, r, jo);
  *out = std::move(r);
  return Status::ok();
}

}  // namespace director::scenario
