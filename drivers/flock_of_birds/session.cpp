// SPDX-License-Identifier: MIT
#include "drivers/flock_of_birds/session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <utility>

#include "core/device/stream_loss.hpp"

namespace director::fob {

std::string_view configurationName(Configuration c) {
  switch (c) {
    case Configuration::Standalone:
      return "standalone";
    case Configuration::FlockOnePort:
      return "flock on one port";
    case Configuration::FlockPortPerBird:
      return "flock, one port per bird";
  }
  return "?";
}

std::string_view sessionStateName(SessionState s) {
  switch (s) {
    case SessionState::Idle:
      return "idle";
    case SessionState::Starting:
      return "starting";
    case SessionState::Running:
      return "running";
    case SessionState::Reconfiguring:
      return "reconfiguring";
    case SessionState::Recovering:
      return "recovering";
    case SessionState::Stopped:
      return "stopped";
    case SessionState::Failed:
      return "failed";
  }
  return "?";
}

const device::EventSpec& eventSpec(EventCode code) {
  using device::EventKind;
  using device::Severity;
  using C = EventCode;
  static constexpr device::EventSpec kTable[] = {
      {std::uint16_t(C::State), "state", EventKind::State, Severity::Debug},
      {std::uint16_t(C::Identified), "identified", EventKind::Info, Severity::Info},
      {std::uint16_t(C::Reset), "reset", EventKind::Reset, Severity::Info},
      {std::uint16_t(C::DeviceError), "device-error", EventKind::Error, Severity::Error},
      {std::uint16_t(C::RateMeasured), "rate", EventKind::Info, Severity::Info},
      {std::uint16_t(C::Watchdog), "watchdog", EventKind::Watchdog, Severity::Warning},
      {std::uint16_t(C::Recovered), "recovered", EventKind::Reset, Severity::Info},
      {std::uint16_t(C::StepFailed), "step-failed", EventKind::Error, Severity::Error},
      {std::uint16_t(C::Warning), "warning", EventKind::Warning, Severity::Warning},
      {std::uint16_t(C::LinkHungUp), "link-hung-up", EventKind::Disconnected,
       Severity::Warning},
      {std::uint16_t(C::Reconnected), "reconnected", EventKind::Reconnected, Severity::Info},
  };
  return kTable[static_cast<std::size_t>(code)];
}

Status validate(const SessionConfig& c, std::size_t ports) {
  auto bad = [](std::string why) { return Status{Errc::InvalidArgument, std::move(why)}; };
  const int units = c.birds + (c.erc ? 1 : 0);
  switch (c.configuration) {
    case Configuration::Standalone:
      if (c.birds != 1 || c.erc)
        return bad("a standalone configuration has exactly one bird and no ERC");
      if (ports != 1) return bad("a standalone bird has one port");
      break;
    case Configuration::FlockOnePort:
      if (ports != 1) return bad("a one-port flock has one port (on the master)");
      break;
    case Configuration::FlockPortPerBird:
      if (ports != static_cast<std::size_t>(units)) {
        return bad("one port per unit: " + std::to_string(units) + " ports needed, " +
                   std::to_string(ports) + " given");
      }
      break;
  }
  if (c.birds < 1) return bad("at least one bird");
  if (units > maxUnitAddress(c.addressing)) {
    return bad(std::to_string(units) + " units do not fit " +
               std::string(addressingModeName(c.addressing)) + " addressing (at most " +
               std::to_string(maxUnitAddress(c.addressing)) + ")");
  }
  if (c.reportRate < 1 || c.reportRate > 127) return bad("report rate must be 1..127 (param 29)");
  if (c.measurementRateHz && (*c.measurementRateHz < kMinMeasurementRateHz ||
                              *c.measurementRateHz > kMaxMeasurementRateHz)) {
    return bad("measurement rate must be 20..144 Hz (§6.3)");
  }
  if (c.erc && c.positionScale72) return bad("param 3 (72 in) does not apply with an ERT (§5.1)");
  if (c.watchdogTimeout <= Duration::zero()) return bad("the watchdog timeout must be positive");
  return Status::ok();
}

namespace {

struct Step {
  enum class Kind : std::uint8_t { Write, Wait, SetRts, SetDtr, Flush, Examine, Drain, Call };
  Kind kind = Kind::Call;
  int port = 0;
  Command command;
  Duration duration{};
  bool flag = false;
  bool optional = false;  ///< Examine: a timeout is not a failure
  std::function<void(const bytes::Bytes&)> onReply;
  std::function<void()> call;
};

Step writeStep(int port, Command c) {
  Step s;
  s.kind = Step::Kind::Write;
  s.port = port;
  s.command = c;
  return s;
}
Step waitStep(Duration d) {
  Step s;
  s.kind = Step::Kind::Wait;
  s.duration = d;
  return s;
}
Step lineStep(Step::Kind kind, int port, bool on) {
  Step s;
  s.kind = kind;
  s.port = port;
  s.flag = on;
  return s;
}
Step flushStep(int port) {
  Step s;
  s.kind = Step::Kind::Flush;
  s.port = port;
  return s;
}
Step drainStep(Duration d) {
  Step s;
  s.kind = Step::Kind::Drain;
  s.duration = d;
  return s;
}
Step callStep(std::function<void()> f) {
  Step s;
  s.call = std::move(f);
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

std::string formatHz(double hz) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f Hz", hz);
  return buf;
}

}  // namespace

struct Session::Impl {
  struct Port {
    link::HostEnd* end = nullptr;
    RecordDecoder decoder;
    int unitAddress = 0;
  };
  struct Bird {
    int address = 0;
    int port = 0;
    Format format = Format::PositionAngles;
    BirdCounters counters;
    device::StreamLossMeter loss;  ///< stream gaps and unanswered POINTs
    std::uint64_t sequence = 0;
    bool awaiting = false;  ///< point mode: requested, not yet received
  };

  Impl(Executor& e, std::vector<link::HostEnd*> endPorts, SessionConfig config)
      : ex(e),
        cfg(std::move(config)),
        stepTimer(e),
        watchdogTimer(e),
        pollTimer(e),
        errorTimer(e),
        retryTimer(e) {
    for (std::size_t i = 0; i < endPorts.size(); ++i) {
      ports.emplace_back();
      ports.back().end = endPorts[i];
      ports.back().unitAddress = isStandalone() ? 0 : static_cast<int>(i) + 1;
    }
    const int first = isStandalone() ? 0 : (cfg.erc ? 2 : 1);
    for (int i = 0; i < cfg.birds; ++i) {
      Bird b;
      b.address = first + i;
      b.port = cfg.configuration == Configuration::FlockPortPerBird ? b.address - 1 : 0;
      const auto it = cfg.formatByAddress.find(b.address);
      b.format = it == cfg.formatByAddress.end() ? cfg.format : it->second;
      b.counters.address = b.address;
      birds.push_back(b);
    }
  }

  Executor& ex;
  SessionConfig cfg;
  std::vector<Port> ports;
  std::vector<Bird> birds;
  SampleHandler sampleHandler;
  EventHandler eventHandler;
  SessionState state = SessionState::Idle;

  std::deque<Step> program;
  bool stepActive = false;
  bool inRun = false;
  Timer stepTimer;
  std::uint32_t nextTag = 1;
  std::uint32_t awaitTag = 0;
  int awaitPort = -1;
  Step awaitStep;
  bool draining = false;
  bool forceSoftwareReset = false;

  Timer watchdogTimer;
  Timer pollTimer;
  Timer errorTimer;
  Timer retryTimer;
  Instant lastPollAt{};
  std::optional<Instant> runningSince;
  std::optional<Instant> recoveringSince;

  FlockInfo info;
  ProtocolCounters c;
  device::LinkLoss linkLoss;
  std::vector<std::function<std::vector<Step>()>> pending;

  // --- configuration ---
  bool isStandalone() const { return cfg.configuration == Configuration::Standalone; }
  bool isFlock() const { return !isStandalone(); }
  bool onePort() const { return cfg.configuration == Configuration::FlockOnePort; }
  int units() const { return cfg.birds + (cfg.erc ? 1 : 0); }
  double fullScale() const {
    if (cfg.erc) return kFullScaleErtIn;
    return cfg.positionScale72 ? kFullScaleStandard72In : kFullScaleStandardIn;
  }
  Command toBird(const Bird& b, Command command) const {
    // §2.2: on one port every per-sensor command carries the prefix, even
    // in group mode (§2.2 note from VRPN).
    return onePort() ? command.to(static_cast<std::uint8_t>(b.address)) : command;
  }
  /// Ports that stream or answer POINT: the master's, or every bird's.
  std::vector<int> dataPorts() const {
    if (cfg.configuration != Configuration::FlockPortPerBird) return {0};
    std::vector<int> out;
    for (const Bird& b : birds) out.push_back(b.port);
    return out;
  }
  RecordShape shapeOf(const Bird& b) const {
    return RecordShape{b.format, cfg.buttonMode, cfg.metal, onePort()};
  }

  // --- events ---
  void emit(EventCode code, std::string text, int unit = -1, std::uint64_t count = 0) {
    if (!eventHandler) return;
    device::Event e = device::makeEvent(eventSpec(code), ex.now(), std::move(text), unit);
    e.count = count;
    eventHandler(e);
  }
  void setState(SessionState s) {
    if (s == state) return;
    state = s;
    emit(EventCode::State, std::string(sessionStateName(s)));
  }

  // --- the step machine ---
  void run() {
    if (inRun) return;
    inRun = true;
    while (!stepActive && !program.empty()) {
      Step s = std::move(program.front());
      program.pop_front();
      execute(s);
    }
    inRun = false;
  }

  void insertFront(std::vector<Step> steps) {
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) program.push_front(std::move(*it));
  }

  void abortProgram() {
    program.clear();
    stepTimer.cancel();
    if (awaitTag != 0 && awaitPort >= 0)
      ports[static_cast<std::size_t>(awaitPort)].decoder.cancelReply();
    awaitTag = 0;
    awaitPort = -1;
    stepActive = false;
    draining = false;
  }

  void execute(Step& s) {
    Port* port = s.port >= 0 && s.port < static_cast<int>(ports.size())
                     ? &ports[static_cast<std::size_t>(s.port)]
                     : nullptr;
    switch (s.kind) {
      case Step::Kind::Write:
        port->end->write(encodeCommand(s.command, cfg.addressing));
        return;
      case Step::Kind::Wait:
        stepActive = true;
        stepTimer.armAfter(s.duration, [this] {
          stepActive = false;
          run();
        });
        return;
      case Step::Kind::SetRts: {
        const Status st = port->end->setRts(s.flag);
        if (!st) {
          // §1.6 / brief: where RTS does not exist (a pty), use the
          // software path instead.
          forceSoftwareReset = true;
          emit(EventCode::Reset,
               "RTS unavailable (" + st.reason() + "); using the software reset");
          abortProgram();
          std::vector<Step> plan = fullPlan();
          program.assign(std::make_move_iterator(plan.begin()),
                         std::make_move_iterator(plan.end()));
          return;
        }
        return;
      }
      case Step::Kind::SetDtr: {
        const Status st = port->end->setDtr(s.flag);
        if (!st && st.code() != Errc::Unsupported)
          emit(EventCode::Warning, "DTR: " + st.reason());
        return;
      }
      case Step::Kind::Flush:
        (void)port->end->flushInput();
        port->decoder.reset();
        return;
      case Step::Kind::Examine: {
        const ParamInfo* p = paramInfo(s.command.data[0]);
        const std::size_t length = p ? p->replyLength(cfg.addressing) : 1;
        awaitTag = nextTag++;
        awaitPort = s.port;
        port->decoder.expectReply(length, awaitTag);
        port->end->write(encodeCommand(s.command, cfg.addressing));
        const Duration timeout =
            s.optional ? cfg.timings.diagnoseTimeout : cfg.timings.replyTimeout;
        awaitStep = std::move(s);
        stepActive = true;
        stepTimer.armAfter(timeout, [this] { onReplyTimeout(); });
        return;
      }
      case Step::Kind::Drain:
        // §3 STREAM STOP: read and discard for >= 10 ms, then flush.
        draining = true;
        stepActive = true;
        stepTimer.armAfter(s.duration, [this] {
          draining = false;
          for (Port& p : ports) {
            (void)p.end->flushInput();
            p.decoder.reset();
          }
          stepActive = false;
          run();
        });
        return;
      case Step::Kind::Call:
        if (s.call) s.call();
        return;
    }
  }

  void onReply(int portIndex, std::uint32_t tag, const bytes::Bytes& reply) {
    if (tag != awaitTag || portIndex != awaitPort) return;
    stepTimer.cancel();
    awaitTag = 0;
    awaitPort = -1;
    stepActive = false;
    Step s = std::move(awaitStep);
    if (s.onReply) s.onReply(reply);
    run();
  }

  void onReplyTimeout() {
    if (awaitPort >= 0) ports[static_cast<std::size_t>(awaitPort)].decoder.cancelReply();
    awaitTag = 0;
    awaitPort = -1;
    stepActive = false;
    Step s = std::move(awaitStep);
    if (s.optional) {
      if (s.onReply) s.onReply({});
      run();
      return;
    }
    fail(s.command.describe() + ": no reply within " + formatDuration(cfg.timings.replyTimeout) +
         " on " + ports[static_cast<std::size_t>(s.port)].end->name());
  }

  Step examineStep(int port, std::uint8_t parameter,
                   std::function<void(const bytes::Bytes&)> onReply, bool optional = false) {
    Step s;
    s.kind = Step::Kind::Examine;
    s.port = port;
    s.command = cmd::examine(parameter);
    s.onReply = std::move(onReply);
    s.optional = optional;
    return s;
  }

  // --- plans (docs/flock_of_birds.md, "Init sequences") ---
  bool hardwareResetPossible() const {
    if (forceSoftwareReset) return false;
    return std::all_of(ports.begin(), ports.end(),
                       [](const Port& p) { return p.end->capabilities().modemLines; });
  }

  std::vector<Step> resetPlan() {
    std::vector<Step> s;
    const int n = static_cast<int>(ports.size());
    if (hardwareResetPossible()) {
      s.push_back(callStep([this] {
        ++c.hardwareResets;
        emit(EventCode::Reset, "hardware reset: RTS high " +
                                            formatDuration(cfg.timings.rtsPulse) +
                                            ", then low (§1.1)");
      }));
      for (int p = 0; p < n; ++p) {
        s.push_back(
            lineStep(Step::Kind::SetDtr, p, true));  // §1.4: DTR asserted or the bird is silent
        s.push_back(lineStep(Step::Kind::SetRts, p, true));
      }
      s.push_back(waitStep(cfg.timings.rtsPulse));
      for (int p = 0; p < n; ++p) s.push_back(lineStep(Step::Kind::SetRts, p, false));
      s.push_back(waitStep(cfg.timings.afterReset));
    } else {
      s.push_back(callStep([this] {
        ++c.softwareResets;
        emit(EventCode::Reset,
             std::string("software reset (no RTS on this link): XON, STREAM STOP, drain") +
                 (isFlock() ? ", FBB RESET" : ""));
      }));
      for (int p = 0; p < n; ++p) s.push_back(lineStep(Step::Kind::SetDtr, p, true));
      s.push_back(writeStep(0, cmd::xon()));         // in case XOFF is in effect (§1.4)
      s.push_back(writeStep(0, cmd::streamStop()));  // §9 pitfall 12
      s.push_back(drainStep(cfg.timings.streamStopDrain));
      if (isFlock()) {
        s.push_back(writeStep(0, cmd::fbbReset()));  // §3: the master resets all slaves
        s.push_back(waitStep(cfg.timings.afterFbbReset));
      }
      // The flock may have just been powered on: give it the same time to
      // boot as after an RTS reset.
      s.push_back(waitStep(cfg.timings.afterReset));
    }
    for (int p = 0; p < n; ++p) s.push_back(flushStep(p));
    return s;
  }

  /// One read of param 16; a non-zero code is reported and the next read
  /// queued, up to maxErrorReads (§7: VR Juggler reads until 0).
  Step errorReadStep(int reads, bool diagnose) {
    return examineStep(
        0, param::kExpandedErrorCode,
        [this, reads, diagnose](const bytes::Bytes& r) {
          if (r.size() < 2) {
            emit(EventCode::Warning, "no reply to the error query (the flock is silent)");
            return;
          }
          if (r[0] == error::kNone) return;
          reportError(r[0], r[1], diagnose);
          if (reads + 1 < cfg.maxErrorReads) insertFront({errorReadStep(reads + 1, diagnose)});
        },
        diagnose);
  }

  std::vector<Step> errorDrainPlan(bool diagnose) {
    std::vector<Step> s;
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

  void reportError(std::uint8_t code, std::uint8_t extra, bool diagnose) {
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

  std::vector<Step> initPlan() {
    std::vector<Step> s;
    s.push_back(callStep([this] {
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
      // §6.2 notes: param 19 needs firmware >= 3.67.
      if (r[0] > 3 || (r[0] == 3 && r[1] >= 67)) {
        insertFront({examineStep(0, param::kAddressingMode, [this](const bytes::Bytes& m) {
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
                                               ", crystal " + std::to_string(info.crystalMHz) +
                                               " MHz");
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
      s.push_back(waitStep(cfg.timings.beforeAutoConfig));
      s.push_back(writeStep(0, cmd::autoConfig(static_cast<std::uint8_t>(units()))));
      s.push_back(waitStep(cfg.timings.afterAutoConfig));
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
    for (Step& e : errorDrainPlan(false)) s.push_back(std::move(e));
    s.push_back(callStep([this] {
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

  void updateRate() {
    if (info.crystalMHz == 0 || info.rateCount == 0) {
      fail("cannot compute the measurement rate: crystal " + std::to_string(info.crystalMHz) +
           " MHz, count " + std::to_string(info.rateCount));
      return;
    }
    info.measurementRateHz = measurementRateHz(info.rateCount, info.crystalMHz);
    const std::int64_t periodNs =
        measurementPeriodNumeratorNs(info.rateCount, info.crystalMHz) / info.crystalMHz;
    info.recordPeriod = Duration{periodNs * cfg.reportRate};
    emit(EventCode::RateMeasured,
         "measurement rate " + formatHz(info.measurementRateHz) + " (crystal " +
             std::to_string(info.crystalMHz) + " MHz, count " + std::to_string(info.rateCount) +
             "); a record every " + formatDuration(info.recordPeriod) + " per bird");
  }

  std::vector<Step> startPlan() {
    std::vector<Step> s;
    s.push_back(callStep([this] {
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
    s.push_back(callStep([this] {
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
          std::vector<Step> all;
          for (const auto& b : builds) {
            for (Step& x : b()) all.push_back(std::move(x));
          }
          return all;
        });
      }
    }));
    return s;
  }

  std::vector<Step> pausePlan() {
    std::vector<Step> s;
    s.push_back(callStep([this] {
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

  std::vector<Step> fullPlan() {
    std::vector<Step> all = resetPlan();
    for (Step& x : initPlan()) all.push_back(std::move(x));
    for (Step& x : startPlan()) all.push_back(std::move(x));
    return all;
  }

  void startProgram(std::vector<Step> steps) {
    abortProgram();
    program.assign(std::make_move_iterator(steps.begin()), std::make_move_iterator(steps.end()));
    run();
  }

  // --- requests, failures, recovery ---
  void request(std::function<std::vector<Step>()> build) {
    if (state != SessionState::Running) {
      pending.push_back(std::move(build));
      return;
    }
    setState(SessionState::Reconfiguring);
    std::vector<Step> steps = pausePlan();
    for (Step& x : build()) steps.push_back(std::move(x));
    // A deliberate pause is not a loss: restart gap accounting.
    steps.push_back(callStep([this] {
      for (Bird& b : birds) closeSegment(b);
    }));
    for (Step& x : startPlan()) steps.push_back(std::move(x));
    startProgram(std::move(steps));
  }

  void fail(std::string reason) {
    abortProgram();
    ++c.stepFailures;
    stopTimers();
    emit(EventCode::StepFailed,
         reason + "; starting again in " + formatDuration(cfg.timings.retryDelay));
    if (!recoveringSince) recoveringSince = ex.now();
    setState(SessionState::Recovering);
    retryTimer.armAfter(cfg.timings.retryDelay, [this] { startProgram(fullPlan()); });
  }

  void stopTimers() {
    watchdogTimer.cancel();
    pollTimer.cancel();
    errorTimer.cancel();
    retryTimer.cancel();
  }

  void recover(std::string reason, bool watchdog) {
    if (state == SessionState::Idle || state == SessionState::Stopped ||
        state == SessionState::Failed)
      return;
    stopTimers();
    ++c.reinitialisations;
    if (watchdog) ++c.watchdogExpiries;
    emit(watchdog ? EventCode::Watchdog : EventCode::Reset, reason);
    if (!recoveringSince) recoveringSince = ex.now();
    setState(SessionState::Recovering);
    for (Bird& b : birds) b.awaiting = false;
    // Diagnose: stop any stream, read what the flock says went wrong (a
    // silent flock does not answer; that is not a failure), then reset.
    std::vector<Step> steps;
    for (int p : dataPorts()) steps.push_back(writeStep(p, cmd::streamStop()));
    steps.push_back(drainStep(cfg.timings.streamStopDrain));
    for (Step& x : errorDrainPlan(true)) steps.push_back(std::move(x));
    for (Step& x : fullPlan()) steps.push_back(std::move(x));
    startProgram(std::move(steps));
  }

  // --- watchdog, polling ---
  Duration watchdogTick() const { return std::max<Duration>(cfg.watchdogTimeout / 4, 1ms); }

  void armWatchdog() {
    watchdogTimer.armAfter(watchdogTick(), [this] { checkWatchdog(); });
  }

  void checkWatchdog() {
    if (state != SessionState::Running) return;
    const Instant now = ex.now();
    for (const Bird& b : birds) {
      Instant ref = *runningSince;
      if (b.counters.lastRecord && *b.counters.lastRecord > ref) ref = *b.counters.lastRecord;
      if (now - ref > cfg.watchdogTimeout) {
        recover("no complete record from bird " + std::to_string(b.address) + " for " +
                    formatDuration(now - ref) + " (watchdog " +
                    formatDuration(cfg.watchdogTimeout) + "); resetting",
                true);
        return;
      }
    }
    armWatchdog();
  }

  void poll() {
    if (state != SessionState::Running) return;
    ++c.pointRequests;
    lastPollAt = ex.now();
    for (Bird& b : birds) b.awaiting = true;
    for (int p : dataPorts())
      ports[static_cast<std::size_t>(p)].end->write(encodeCommand(cmd::point(), cfg.addressing));
    pollTimer.armAfter(cfg.timings.pointTimeout, [this] {
      ++c.pointTimeouts;
      for (Bird& b : birds) {
        if (b.awaiting) {
          b.awaiting = false;
          b.loss.addLost(1);
          b.counters.recordsLost = b.loss.lost();
        }
      }
      poll();
    });
  }

  void pollComplete() {
    const Instant next = std::max(lastPollAt + cfg.pointInterval, ex.now());
    pollTimer.armAt(next, [this] { poll(); });
  }

  // --- receiving ---
  void onBytes(int portIndex, std::span<const std::uint8_t> data, Instant at) {
    c.bytesReceived += data.size();
    Port& port = ports[static_cast<std::size_t>(portIndex)];
    for (const DecodeEvent& e : port.decoder.feed(data, at)) {
      switch (e.kind) {
        case DecodeEvent::Kind::Reply:
          onReply(portIndex, e.replyTag, e.reply);
          break;
        case DecodeEvent::Kind::Record:
          if (draining || state != SessionState::Running) {
            ++c.recordsIgnored;
          } else {
            deliver(e.record);
          }
          break;
        case DecodeEvent::Kind::Discard:
          break;
      }
    }
  }

  void closeSegment(Bird& b) {
    b.loss.pause();
    b.counters.recordsLost = b.loss.lost();
  }

  void deliver(const DecodedRecord& r) {
    Bird* bird = nullptr;
    for (Bird& b : birds) {
      if (b.address == r.address) bird = &b;
    }
    if (!bird) {
      ++c.recordsIgnored;
      return;
    }
    Sample s = makeSample(r, fullScale(), cfg.quaternionConvention);
    s.address = bird->address;
    s.sensorIndex = static_cast<int>(bird - birds.data());
    s.sequence = bird->sequence++;
    s.timing.decoded = ex.now();
    if (cfg.mode == DataMode::Stream) {
      bird->loss.setPeriod(info.recordPeriod);
      bird->loss.record(r.firstByte);
      bird->counters.recordsLost = bird->loss.lost();
    }
    bird->counters.lastRecord = r.lastByte;
    ++bird->counters.records;
    ++c.records;
    if (cfg.mode == DataMode::Point && bird->awaiting) {
      bird->awaiting = false;
      if (std::none_of(birds.begin(), birds.end(), [](const Bird& b) { return b.awaiting; }))
        pollComplete();
    }
    if (sampleHandler) sampleHandler(s);
  }

  // --- bounds ---
  Duration planDuration(const std::vector<Step>& steps, std::size_t extraExamines) const {
    // Fixed waits plus an allowance per exchange: the bytes on the line
    // both ways and 5 ms for the bird (§8 "immediately"; §2.2 up to 2 ms
    // through the FBB).
    const Duration ch = cfg.line.characterTime();
    constexpr Duration kDeviceAllowance = 5ms;
    Duration total{};
    std::size_t examines = extraExamines;
    for (const Step& s : steps) {
      switch (s.kind) {
        case Step::Kind::Wait:
        case Step::Kind::Drain:
          total += s.duration;
          break;
        case Step::Kind::Write:
          total += ch * static_cast<std::int64_t>(encodeCommand(s.command, cfg.addressing).size());
          break;
        case Step::Kind::Examine:
          ++examines;
          break;
        default:
          break;
      }
    }
    const Duration exchange = ch * static_cast<std::int64_t>(3 + 126) + kDeviceAllowance;
    return total + exchange * static_cast<std::int64_t>(examines);
  }
};

// --- Session --------------------------------------------------------------------------

Session::Session(Executor& executor, link::HostEnd& port, SessionConfig config)
    : Session(executor, std::vector<link::HostEnd*>{&port}, std::move(config)) {}

Session::Session(Executor& executor, std::vector<link::HostEnd*> ports, SessionConfig config)
    : impl_(std::make_unique<Impl>(executor, std::move(ports), std::move(config))) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < s.ports.size(); ++i) {
    const int index = static_cast<int>(i);
    s.ports[i].end->onReceive(
        [&s, index](std::span<const std::uint8_t> b, Instant at) { s.onBytes(index, b, at); });
    s.ports[i].end->onHangup([&s](const link::Hangup& h) {
      s.abortProgram();
      s.stopTimers();
      s.linkLoss.hungUp();
      s.emit(EventCode::LinkHungUp, h.reason);
      s.setState(SessionState::Failed);
    });
  }
}

Session::~Session() {
  // The ends may outlive the session: they must not call into it.
  for (Impl::Port& p : impl_->ports) {
    p.end->onReceive(nullptr);
    p.end->onHangup(nullptr);
  }
}

void Session::onSample(SampleHandler handler) {
  impl_->sampleHandler = std::move(handler);
}
void Session::onEvent(EventHandler handler) {
  impl_->eventHandler = std::move(handler);
}

Status Session::start() {
  Impl& s = *impl_;
  if (Status st = validate(s.cfg, s.ports.size()); !st) return st;
  for (Impl::Port& p : s.ports) {
    const Status st = p.end->setLineSettings(s.cfg.line);
    if (!st && st.code() != Errc::Unsupported) return st;
  }
  s.stopTimers();
  s.recoveringSince.reset();
  if (s.linkLoss.reconnecting(s.c)) {
    s.emit(EventCode::Reconnected, "the flock's ports are back; resetting and initialising it");
  }
  s.setState(SessionState::Starting);
  s.startProgram(s.fullPlan());
  return Status::ok();
}

Status Session::stop() {
  Impl& s = *impl_;
  s.abortProgram();
  s.stopTimers();
  if (s.state == SessionState::Idle || s.state == SessionState::Failed) return Status::ok();
  // §1.6: the usual shutdown, leave stream mode then SLEEP.
  for (int p : s.dataPorts())
    s.ports[static_cast<std::size_t>(p)].end->write(
        encodeCommand(cmd::streamStop(), s.cfg.addressing));
  s.ports[0].end->write(encodeCommand(cmd::sleep(), s.cfg.addressing));
  s.setState(SessionState::Stopped);
  return Status::ok();
}

void Session::restart(std::string reason) {
  impl_->recover(std::move(reason), false);
}

void Session::checkErrors() {
  Impl& s = *impl_;
  s.request([&s] { return s.errorDrainPlan(false); });
}

void Session::setReportRate(int divisor) {
  Impl& s = *impl_;
  s.request([&s, divisor] {
    std::vector<Step> steps;
    steps.push_back(writeStep(0, cmd::reportRate(divisor)));
    steps.push_back(callStep([&s, divisor] {
      s.cfg.reportRate = divisor;
      if (s.info.rateCount != 0) s.updateRate();
    }));
    return steps;
  });
}

void Session::setHemisphere(Hemisphere hemisphere) {
  Impl& s = *impl_;
  s.request([&s, hemisphere] {
    std::vector<Step> steps;
    for (const Impl::Bird& b : s.birds)
      steps.push_back(writeStep(b.port, s.toBird(b, cmd::hemisphere(hemisphere))));
    steps.push_back(callStep([&s, hemisphere] { s.cfg.hemisphere = hemisphere; }));
    return steps;
  });
}

void Session::setMeasurementRate(double hz) {
  Impl& s = *impl_;
  s.request([&s, hz] {
    std::vector<Step> steps;
    steps.push_back(writeStep(0, cmd::setMeasurementRate(hz)));
    steps.push_back(s.examineStep(0, param::kMeasurementRateCount, [&s, hz](const bytes::Bytes& r) {
      s.cfg.measurementRateHz = hz;
      s.info.rateCount = static_cast<std::uint16_t>(getPlainWord(r, 0));
      s.updateRate();
    }));
    return steps;
  });
}

void Session::queryMeasurementRate() {
  Impl& s = *impl_;
  s.request([&s] {
    std::vector<Step> steps;
    steps.push_back(s.examineStep(0, param::kCrystalSpeed,
                                  [&s](const bytes::Bytes& r) { s.info.crystalMHz = r[0]; }));
    steps.push_back(s.examineStep(0, param::kMeasurementRateCount, [&s](const bytes::Bytes& r) {
      s.info.rateCount = static_cast<std::uint16_t>(getPlainWord(r, 0));
      s.updateRate();
    }));
    return steps;
  });
}

SessionState Session::protocolState() const {
  return impl_->state;
}

device::State Session::state() const {
  switch (impl_->state) {
    case SessionState::Idle: return device::State::Idle;
    case SessionState::Starting: return device::State::Starting;
    case SessionState::Running:
    case SessionState::Reconfiguring: return device::State::Running;
    case SessionState::Recovering: return device::State::Recovering;
    case SessionState::Stopped: return device::State::Stopped;
    case SessionState::Failed: return device::State::Failed;
  }
  return device::State::Idle;
}

std::string_view Session::stateText() const {
  return sessionStateName(impl_->state);
}

const SessionConfig& Session::config() const {
  return impl_->cfg;
}

ProtocolCounters Session::protocolCounters() const {
  ProtocolCounters out = impl_->c;
  out.recordsLost = 0;
  for (const Impl::Bird& b : impl_->birds) out.recordsLost += b.counters.recordsLost;
  for (const Impl::Port& p : impl_->ports) {
    const DecoderCounters& d = p.decoder.counters();
    out.bytesDiscarded += d.bytesDiscarded;
    out.resyncs += d.resyncs;
    out.truncatedRecords += d.truncatedRecords;
    out.badTrailers += d.badTrailers;
  }
  return out;
}

device::Counters Session::counters() const {
  return protocolCounters();
}

std::vector<BirdCounters> Session::birdCounters() const {
  std::vector<BirdCounters> out;
  for (const Impl::Bird& b : impl_->birds) out.push_back(b.counters);
  return out;
}

const FlockInfo& Session::info() const {
  return impl_->info;
}

std::vector<int> Session::sensorAddresses() const {
  std::vector<int> out;
  for (const Impl::Bird& b : impl_->birds) out.push_back(b.address);
  return out;
}

double Session::positionFullScaleIn() const {
  return impl_->fullScale();
}

Duration Session::recoveryBound() const {
  Impl& s = *impl_;
  // Detection: the timeout plus one watchdog tick.
  Duration bound = s.cfg.watchdogTimeout + s.watchdogTick();
  // Diagnosis: stop, drain, then either one timed-out error read or up to
  // maxErrorReads answered ones.
  bound +=
      s.cfg.timings.streamStopDrain +
      std::max(s.cfg.timings.diagnoseTimeout,
               s.planDuration({}, static_cast<std::size_t>(s.cfg.maxErrorReads) + s.ports.size()));
  // Reset, initialisation (with param 19 and a full error drain), start.
  bound += s.planDuration(s.resetPlan(), 0);
  bound += s.planDuration(s.initPlan(), 1 + static_cast<std::size_t>(s.cfg.maxErrorReads));
  bound += s.planDuration(s.startPlan(), 0);
  // The first record: up to one record period, then its bytes.
  const Duration period = s.info.recordPeriod > Duration::zero() ? s.info.recordPeriod : 50ms;
  bound += period +
           s.cfg.line.characterTime() * static_cast<std::int64_t>(kMaxRecordBytes * s.birds.size());
  return bound;
}

Duration Session::resyncBound() const {
  const Impl& s = *impl_;
  const Duration period = s.info.recordPeriod > Duration::zero() ? s.info.recordPeriod : 50ms;
  return 2 * period;
}

}  // namespace director::fob
