// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock session: names, the event table, configuration checks,
///        records in (loss accounting, samples), the watchdog, polling,
///        requests while running, failures and recovery. The plans it runs
///        are in init_plans.cpp.
#include "drivers/flock_of_birds/session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "drivers/flock_of_birds/session_impl.hpp"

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

// --- Session::Impl ---------------------------------------------------------------------

Session::Impl::Impl(Executor& e, std::vector<link::HostEnd*> endPorts, SessionConfig config)
    : ex(e),
      cfg(std::move(config)),
      program(e,
              [this](const FlockStep& s) {
                const std::string port =
                    timedOutPort >= 0
                        ? ports[static_cast<std::size_t>(timedOutPort)].end->name()
                        : std::string("?");
                fail(s.what + ": no reply within " + formatDuration(cfg.timings.replyTimeout) +
                     " on " + port);
              }),
      watchdogTimer(e),
      pollTimer(e),
      errorTimer(e),
      retryTimer(e) {
  // An EXAMINE that timed out: the decoder stops waiting for its reply.
  program.onTimeout([this](const FlockStep&) {
    timedOutPort = awaitPort;
    if (awaitPort >= 0) ports[static_cast<std::size_t>(awaitPort)].decoder.cancelReply();
    awaitTag = 0;
    awaitPort = -1;
  });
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

double Session::Impl::fullScale() const {
  if (cfg.erc) return kFullScaleErtIn;
  return cfg.positionScale72 ? kFullScaleStandard72In : kFullScaleStandardIn;
}

Command Session::Impl::toBird(const Bird& b, Command command) const {
  // §2.2: on one port every per-sensor command carries the prefix, even
  // in group mode (§2.2 note from VRPN).
  return onePort() ? command.to(static_cast<std::uint8_t>(b.address)) : command;
}

std::vector<int> Session::Impl::dataPorts() const {
  if (cfg.configuration != Configuration::FlockPortPerBird) return {0};
  std::vector<int> out;
  for (const Bird& b : birds) out.push_back(b.port);
  return out;
}

RecordShape Session::Impl::shapeOf(const Bird& b) const {
  return RecordShape{b.format, cfg.buttonMode, cfg.metal, onePort()};
}

void Session::Impl::emit(EventCode code, std::string text, int unit, std::uint64_t count) {
  if (!eventHandler) return;
  device::Event e = device::makeEvent(eventSpec(code), ex.now(), std::move(text), unit);
  e.count = count;
  eventHandler(e);
}

void Session::Impl::setState(SessionState s) {
  if (s == state) return;
  state = s;
  emit(EventCode::State, std::string(sessionStateName(s)));
}

// --- requests, failures, recovery ---
void Session::Impl::request(std::function<std::vector<FlockStep>()> build) {
  if (state != SessionState::Running) {
    pending.push_back(std::move(build));
    return;
  }
  setState(SessionState::Reconfiguring);
  std::vector<FlockStep> steps = pausePlan();
  for (FlockStep& x : build()) steps.push_back(std::move(x));
  // A deliberate pause is not a loss: restart gap accounting.
  steps.push_back(FlockStep::call([this] {
    for (Bird& b : birds) closeSegment(b);
  }));
  for (FlockStep& x : startPlan()) steps.push_back(std::move(x));
  startProgram(std::move(steps));
}

void Session::Impl::fail(std::string reason) {
  abortProgram();
  ++c.stepFailures;
  stopTimers();
  emit(EventCode::StepFailed,
       reason + "; starting again in " + formatDuration(cfg.timings.retryDelay));
  if (!recoveringSince) recoveringSince = ex.now();
  setState(SessionState::Recovering);
  retryTimer.armAfter(cfg.timings.retryDelay, [this] { startProgram(fullPlan()); });
}

void Session::Impl::stopTimers() {
  watchdogTimer.cancel();
  pollTimer.cancel();
  errorTimer.cancel();
  retryTimer.cancel();
}

void Session::Impl::recover(std::string reason, bool watchdog) {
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
  std::vector<FlockStep> steps;
  for (int p : dataPorts()) steps.push_back(writeStep(p, cmd::streamStop()));
  steps.push_back(drainStep(cfg.timings.streamStopDrain));
  for (FlockStep& x : errorDrainPlan(true)) steps.push_back(std::move(x));
  for (FlockStep& x : fullPlan()) steps.push_back(std::move(x));
  startProgram(std::move(steps));
}

// --- watchdog, polling ---

void Session::Impl::armWatchdog() {
  watchdogTimer.armAfter(watchdogTick(), [this] { checkWatchdog(); });
}

void Session::Impl::checkWatchdog() {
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

void Session::Impl::poll() {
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

void Session::Impl::pollComplete() {
  const Instant next = std::max(lastPollAt + cfg.pointInterval, ex.now());
  pollTimer.armAt(next, [this] { poll(); });
}

// --- receiving ---
void Session::Impl::onBytes(int portIndex, std::span<const std::uint8_t> data, Instant at) {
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

void Session::Impl::closeSegment(Bird& b) {
  b.loss.pause();
  b.counters.recordsLost = b.loss.lost();
}

void Session::Impl::deliver(const DecodedRecord& r) {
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
    std::vector<FlockStep> steps;
    steps.push_back(s.writeStep(0, cmd::reportRate(divisor)));
    steps.push_back(FlockStep::call([&s, divisor] {
      s.cfg.reportRate = divisor;
      if (s.info.rateCount != 0) s.updateRate();
    }));
    return steps;
  });
}

void Session::setHemisphere(Hemisphere hemisphere) {
  Impl& s = *impl_;
  s.request([&s, hemisphere] {
    std::vector<FlockStep> steps;
    for (const Impl::Bird& b : s.birds)
      steps.push_back(s.writeStep(b.port, s.toBird(b, cmd::hemisphere(hemisphere))));
    steps.push_back(FlockStep::call([&s, hemisphere] { s.cfg.hemisphere = hemisphere; }));
    return steps;
  });
}

void Session::setMeasurementRate(double hz) {
  Impl& s = *impl_;
  s.request([&s, hz] {
    std::vector<FlockStep> steps;
    steps.push_back(s.writeStep(0, cmd::setMeasurementRate(hz)));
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
    std::vector<FlockStep> steps;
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
