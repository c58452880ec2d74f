// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock session's plans, one per sequence of
///        docs/flock_of_birds.md "Init sequences": reset (hardware or
///        software), initialise (identify, auto-configure, set up every
///        bird, read the rate, drain the errors), start, pause; and how
///        long they take at most.
#include <algorithm>
#include <cstdio>

#include "drivers/flock_of_birds/session_impl.hpp"

namespace director::fob {
namespace {

std::string trimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

std::string hzText(double hz) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f Hz", hz);
  return buf;
}

}  // namespace

// --- steps ---------------------------------------------------------------------------

FlockStep Session::Impl::writeStep(int port, Command command) const {
  const bytes::Bytes bytes = encodeCommand(command, cfg.addressing);
  FlockStep s;
  s.what = command.describe();
  s.bytesOut = bytes.size();
  s.act = [this, port, bytes] {
    ports[static_cast<std::size_t>(port)].end->write(bytes);
    return true;
  };
  return s;
}

FlockStep Session::Impl::lineStep(bool rts, int port, bool on) {
  return FlockStep::call([this, rts, port, on] {
    link::HostEnd& end = *ports[static_cast<std::size_t>(port)].end;
    if (!rts) {
      const Status st = end.setDtr(on);
      if (!st && st.code() != Errc::Unsupported) emit(EventCode::Warning, "DTR: " + st.reason());
      return;
    }
    if (const Status st = end.setRts(on); !st) {
      // §1.6 / brief: where RTS does not exist (a pty), use the software
      // path instead.
      forceSoftwareReset = true;
      emit(EventCode::Reset, "RTS unavailable (" + st.reason() + "); using the software reset");
      abortProgram();
      program.start(fullPlan());
    }
  });
}

FlockStep Session::Impl::flushStep(int port) {
  return FlockStep::call([this, port] {
    Port& p = ports[static_cast<std::size_t>(port)];
    (void)p.end->flushInput();
    p.decoder.reset();
  });
}

FlockStep Session::Impl::drainStep(Duration d) {
  // §3 STREAM STOP: read and discard for >= 10 ms, then flush.
  FlockStep s = FlockStep::call([this] { draining = true; }, "drain");
  s.wait = d;
  s.afterWait = [this] {
    draining = false;
    for (Port& p : ports) {
      (void)p.end->flushInput();
      p.decoder.reset();
    }
  };
  return s;
}

FlockStep Session::Impl::examineStep(int port, std::uint8_t parameter,
                                     std::function<void(const bytes::Bytes&)> onReply,
                                     bool optional) {
  const Command command = cmd::examine(parameter);
  FlockStep s;
  s.what = command.describe();
  s.exchange = true;
  s.optional = optional;
  s.timeout = optional ? cfg.timings.diagnoseTimeout : cfg.timings.replyTimeout;
  s.act = [this, port, command] {
    const ParamInfo* p = paramInfo(command.data[0]);
    const std::size_t length = p ? p->replyLength(cfg.addressing) : 1;
    awaitTag = nextTag++;
    awaitPort = port;
    Port& at = ports[static_cast<std::size_t>(port)];
    at.decoder.expectReply(length, awaitTag);
    at.end->write(encodeCommand(command, cfg.addressing));
    return true;
  };
  s.onReply = [handler = onReply](const bytes::Bytes& r) {
    if (handler) handler(r);
    return true;
  };
  // A silent flock does not answer an optional diagnosis: the handler sees
  // no bytes and the plan goes on.
  if (optional) {
    s.onTimeout = [handler = std::move(onReply)] {
      if (handler) handler({});
    };
  }
  return s;
}

void Session::Impl::abortProgram() {
  program.abort();
  if (awaitTag != 0 && awaitPort >= 0)
    ports[static_cast<std::size_t>(awaitPort)].decoder.cancelReply();
  awaitTag = 0;
  awaitPort = -1;
  draining = false;
}

void Session::Impl::startProgram(std::vector<FlockStep> steps) {
  abortProgram();
  program.start(std::move(steps));
}

void Session::Impl::onReply(int portIndex, std::uint32_t tag, const bytes::Bytes& reply) {
  if (tag != awaitTag || portIndex != awaitPort) return;
  awaitTag = 0;
  awaitPort = -1;
  program.reply(reply);
}

// --- reset ---------------------------------------------------------------------------

bool Session::Impl::hardwareResetPossible() const {
  if (forceSoftwareReset) return false;
  return std::all_of(ports.begin(), ports.end(),
                     [](const Port& p) { return p.end->capabilities().modemLines; });
}

std::vector<FlockStep> Session::Impl::resetPlan() {
  std::vector<FlockStep> s;
  const int n = static_cast<int>(ports.size());
  if (hardwareResetPossible()) {
    s.push_back(FlockStep::call([this] {
      ++c.hardwareResets;
      emit(EventCode::Reset, "hardware reset: RTS high " + formatDuration(cfg.timings.rtsPulse) +
                                 ", then low (§1.1)");
    }));
    for (int p = 0; p < n; ++p) {
      s.push_back(lineStep(false, p, true));  // §1.4: DTR asserted or the bird is silent
      s.push_back(lineStep(true, p, true));
    }
    s.push_back(FlockStep::pause(cfg.timings.rtsPulse));
    for (int p = 0; p < n; ++p) s.push_back(lineStep(true, p, false));
    s.push_back(FlockStep::pause(cfg.timings.afterReset));
  } else {
    s.push_back(FlockStep::call([this] {
      ++c.softwareResets;
      emit(EventCode::Reset,
           std::string("software reset (no RTS on this link): XON, STREAM STOP, drain") +
               (isFlock() ? ", FBB RESET" : ""));
    }));
    for (int p = 0; p < n; ++p) s.push_back(lineStep(false, p, true));
    s.push_back(writeStep(0, cmd::xon()));         // in case XOFF is in effect (§1.4)
    s.push_back(writeStep(0, cmd::streamStop()));  // §9 pitfall 12
    s.push_back(drainStep(cfg.timings.streamStopDrain));
    if (isFlock()) {
      s.push_back(writeStep(0, cmd::fbbReset()));  // §3: the master resets all slaves
      s.push_back(FlockStep::pause(cfg.timings.afterFbbReset));
    }
    // The flock may have just been powered on: give it the same time to
    // boot as after an RTS reset.
    s.push_back(FlockStep::pause(cfg.timings.afterReset));
  }
  for (int p = 0; p < n; ++p) s.push_back(flushStep(p));
  return s;
}

// --- errors (§7) ---------------------------------------------------------------------

/// One read of param 16; a non-zero code is reported and the next read
/// queued, up to maxErrorReads (§7: VR Juggler reads until 0).
FlockStep Session::Impl::errorReadStep(int reads, bool diagnose) {
  return examineStep(
      0, param::kExpandedErrorCode,
      [this, reads, diagnose](const bytes::Bytes& r) {
        if (r.size() < 2) {
          emit(EventCode::Warning, "no reply to the error query (the flock is silent)");
          return;
        }
        if (r[0] == error::kNone) return;
        reportError(r[0], r[1], diagnose);
        if (reads + 1 < cfg.maxErrorReads) program.prepend({errorReadStep(reads + 1, diagnose)});
      },
      diagnose);
}

std::vector<FlockStep> Session::Impl::errorDrainPlan(bool diagnose) {
  std::vector<FlockStep> s;
  s.push_back(errorReadStep(0, diagnose));
  if (cfg.configuration == Configuration::FlockPortPerBird) {
    // Param 16 is master-only (§2.3); each other unit's own port gives
    // param 10.
    for (int p = 1; p < static_cast<int>(ports.size()); ++p) {
      const int address = ports[static_cast<std::size_t>(p)].unitAddress;
      s.push_back(examineStep(
          p, param::kErrorCode,
          [this, address, diagnose](const bytes::Bytes& r) {
            if (!r.empty() && r[0] != error::kNone)
              reportError(r[0], static_cast<std::uint8_t>(address), diagnose);
          },
          diagnose));
    }
  }
  return s;
}

void Session::Impl::reportError(std::uint8_t code, std::uint8_t extra, bool diagnose) {
  ++c.deviceErrors;
  const Bird* from = nullptr;
  for (const Bird& b : birds) {
    if (b.address == extra) from = &b;
  }
  std::string text =
      describeError(code, code == error::kNoFbbResponse ? std::optional(extra) : std::nullopt);
  if (from && code != error::kNoFbbResponse) text = "bird " + std::to_string(extra) + ": " + text;
  if (diagnose) text += " (read after the watchdog fired)";
  emit(EventCode::DeviceError, text, from ? from->address : (isStandalone() ? 0 : 1), code);
}

// --- initialisation ------------------------------------------------------------------

std::vector<FlockStep> Session::Impl::initPlan() {
  std::vector<FlockStep> s;
  s.push_back(FlockStep::call([this] {
    info = {};
    for (Port& p : ports) p.decoder.setExpected({});
  }));
  // A flock that ignored the reset (busy, hung) may still be streaming:
  // quiet the line before asking questions (§9 pitfall 12).
  for (int p : dataPorts()) s.push_back(writeStep(p, cmd::streamStop()));
  s.push_back(drainStep(cfg.timings.streamStopDrain));
  // Identify the master (§10.5): revision, crystal, model.
  s.push_back(examineStep(0, param::kSoftwareRevision, [this](const bytes::Bytes& r) {
    info.firmwareMajor = r[0];
    info.firmwareMinor = r[1];
    // §6.2 notes: the firmware this master runs may lack param 19; the
    // parameter table says which (the emulator reads the same row).
    if (paramInfo(param::kAddressingMode)->availableOn(r[0], r[1])) {
      program.prepend({examineStep(0, param::kAddressingMode, [this](const bytes::Bytes& m) {
        if (m[0] != static_cast<std::uint8_t>(cfg.addressing)) {
          fail("the flock uses addressing mode " + std::to_string(m[0]) +
               ", the session is set for " + std::string(addressingModeName(cfg.addressing)));
        }
      })});
    }
  }));
  s.push_back(examineStep(0, param::kCrystalSpeed,
                          [this](const bytes::Bytes& r) { info.crystalMHz = r[0]; }));
  s.push_back(examineStep(0, param::kSystemModelId, [this](const bytes::Bytes& r) {
    info.model = trimRight(std::string(r.begin(), r.end()));
    char rev[16];
    std::snprintf(rev, sizeof rev, "%d.%02d", info.firmwareMajor, info.firmwareMinor);
    emit(EventCode::Identified, "master: model '" + info.model + "', firmware " + rev +
                                    ", crystal " + std::to_string(info.crystalMHz) + " MHz");
    const bool isErc = info.model.rfind("6DERC", 0) == 0;
    if (cfg.erc != isErc) {
      emit(EventCode::Warning,
           cfg.erc ? "an ERC was expected at address 1, the master is '" + info.model + "'"
                   : "the master is an ERC but the session expects no ERC");
    }
  }));
  if (isFlock()) {
    s.push_back(examineStep(0, param::kSystemStatus, [this](const bytes::Bytes& r) {
      for (int a = 1; a <= units(); ++a) {
        if (!(r[static_cast<std::size_t>(a - 1)] & system_status::kAccessible)) {
          fail("FBB address " + std::to_string(a) +
               " is not accessible (param 36): is the unit powered, its FLY switch on, its "
               "address set?");
          return;
        }
      }
    }));
    // §6.3 CHANGE 50 with waits of §8 around it.
    s.push_back(FlockStep::pause(cfg.timings.beforeAutoConfig));
    s.push_back(writeStep(0, cmd::autoConfig(static_cast<std::uint8_t>(units()))));
    s.push_back(FlockStep::pause(cfg.timings.afterAutoConfig));
  }
  // Per-bird output: formats, hemisphere, button, metal, scale (§2.2:
  // prefixed on one port, even in group mode).
  for (const Bird& b : birds) {
    s.push_back(writeStep(b.port, toBird(b, cmd::format(b.format))));
    s.push_back(writeStep(b.port, toBird(b, cmd::hemisphere(cfg.hemisphere))));
    s.push_back(writeStep(b.port, toBird(b, cmd::buttonMode(cfg.buttonMode))));
    s.push_back(writeStep(b.port, toBird(b, cmd::metal(cfg.metal ? 1 : 0, 0))));
    if (!cfg.erc) {
      s.push_back(writeStep(b.port, toBird(b, cmd::changeWord(param::kPositionScaling,
                                                              cfg.positionScale72 ? 1 : 0))));
    }
  }
  if (isFlock()) s.push_back(writeStep(0, cmd::groupMode(onePort())));  // §4.4
  if (cfg.erc) {
    // §9 pitfall 8: switch on the ERC's transmitter.
    s.push_back(
        writeStep(0, cmd::nextTransmitter(1, static_cast<std::uint8_t>(cfg.ercTransmitter))));
  }
  if (cfg.measurementRateHz)
    s.push_back(writeStep(0, cmd::setMeasurementRate(*cfg.measurementRateHz)));
  s.push_back(writeStep(0, cmd::reportRate(cfg.reportRate)));
  s.push_back(examineStep(0, param::kMeasurementRateCount, [this](const bytes::Bytes& r) {
    info.rateCount = static_cast<std::uint16_t>(getPlainWord(r, 0));
    updateRate();
  }));
  if (isFlock()) {
    s.push_back(examineStep(0, param::kSystemStatus, [this](const bytes::Bytes& r) {
      info.systemStatus.assign(r.begin(), r.end());
      constexpr std::uint8_t kUp = system_status::kAccessible | system_status::kRunning;
      for (int a = 1; a <= units(); ++a) {
        if ((r[static_cast<std::size_t>(a - 1)] & kUp) != kUp) {
          fail("FBB address " + std::to_string(a) +
               " is not running after auto-configuration (param 36 = " +
               describeSystemStatus(r[static_cast<std::size_t>(a - 1)]) + ")");
          return;
        }
      }
    }));
  }
  for (FlockStep& e : errorDrainPlan(false)) s.push_back(std::move(e));
  s.push_back(FlockStep::call([this] {
    ++c.initialisations;
    for (Port& p : ports) {
      std::vector<ExpectedRecord> expected;
      for (const Bird& b : birds) {
        if (&ports[static_cast<std::size_t>(b.port)] == &p) {
          expected.push_back({shapeOf(b), static_cast<std::uint8_t>(b.address)});
        }
      }
      p.decoder.setExpected(std::move(expected));
    }
  }));
  return s;
}

void Session::Impl::updateRate() {
  if (info.crystalMHz == 0 || info.rateCount == 0) {
    fail("cannot compute the measurement rate: crystal " + std::to_string(info.crystalMHz) +
         " MHz, count " + std::to_string(info.rateCount));
    return;
  }
  info.measurementRateHz = measurementRateHz(info.rateCount, info.crystalMHz);
  const std::int64_t periodNs =
      measurementPeriodNumeratorNs(info.rateCount, info.crystalMHz) / info.crystalMHz;
  info.recordPeriod = Duration{periodNs * cfg.reportRate};
  emit(EventCode::RateMeasured, "measurement rate " + hzText(info.measurementRateHz) +
                                    " (crystal " + std::to_string(info.crystalMHz) +
                                    " MHz, count " + std::to_string(info.rateCount) +
                                    "); a record every " + formatDuration(info.recordPeriod) +
                                    " per bird");
}

// --- start, pause --------------------------------------------------------------------

std::vector<FlockStep> Session::Impl::startPlan() {
  std::vector<FlockStep> s;
  s.push_back(FlockStep::call([this] {
    runningSince = ex.now();
    setState(SessionState::Running);
    if (recoveringSince) {
      emit(EventCode::Recovered,
           "running again after " + formatDuration(ex.now() - *recoveringSince));
      recoveringSince.reset();
    }
  }));
  if (cfg.mode == DataMode::Stream) {
    for (int p : dataPorts()) s.push_back(writeStep(p, cmd::stream()));
  }
  s.push_back(FlockStep::call([this] {
    armWatchdog();
    if (cfg.errorCheckInterval) {
      errorTimer.armAfter(*cfg.errorCheckInterval,
                          [this] { request([this] { return errorDrainPlan(false); }); });
    }
    if (cfg.mode == DataMode::Point) pollTimer.armAt(ex.now(), [this] { poll(); });
    if (!pending.empty()) {
      auto builds = std::move(pending);
      pending.clear();
      request([builds] {
        std::vector<FlockStep> all;
        for (const auto& b : builds) {
          for (FlockStep& x : b()) all.push_back(std::move(x));
        }
        return all;
      });
    }
  }));
  return s;
}

std::vector<FlockStep> Session::Impl::pausePlan() {
  std::vector<FlockStep> s;
  s.push_back(FlockStep::call([this] {
    pollTimer.cancel();
    watchdogTimer.cancel();
    errorTimer.cancel();
    for (Bird& b : birds) b.awaiting = false;
  }));
  if (cfg.mode == DataMode::Stream) {
    for (int p : dataPorts()) s.push_back(writeStep(p, cmd::streamStop()));
  }
  s.push_back(drainStep(cfg.timings.streamStopDrain));
  return s;
}

std::vector<FlockStep> Session::Impl::fullPlan() {
  std::vector<FlockStep> all = resetPlan();
  for (FlockStep& x : initPlan()) all.push_back(std::move(x));
  for (FlockStep& x : startPlan()) all.push_back(std::move(x));
  return all;
}

// --- bounds --------------------------------------------------------------------------

Duration Session::Impl::planDuration(const std::vector<FlockStep>& steps,
                                     std::size_t extraExamines) const {
  // Fixed waits plus an allowance per exchange: the bytes on the line
  // both ways and 5 ms for the bird (§8 "immediately"; §2.2 up to 2 ms
  // through the FBB).
  const Duration ch = cfg.line.characterTime();
  constexpr Duration kDeviceAllowance = 5ms;
  Duration total{};
  std::size_t examines = extraExamines;
  for (const FlockStep& s : steps) {
    total += s.wait + ch * static_cast<std::int64_t>(s.bytesOut);
    if (s.exchange) ++examines;
  }
  const Duration exchange = ch * static_cast<std::int64_t>(3 + 126) + kDeviceAllowance;
  return total + exchange * static_cast<std::int64_t>(examines);
}

}  // namespace director::fob
