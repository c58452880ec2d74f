// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements sim_wire.hpp: SimWire.
#include "core/link/sim_wire.hpp"

#include <algorithm>
#include <deque>
#include <memory>
#include <optional>
#include <utility>

#include "core/link/uart.hpp"

namespace director::link {
namespace {

struct Arrival {
  Instant at;
  std::uint8_t value;
  bool framingError;
};

}  // namespace

/// One end's receive side: a bounded buffer and the handler.
struct Receiver {
  std::size_t capacity = 0;
  bool receiving = true;
  std::deque<std::uint8_t> buffer;
  ReceiveHandler handler;
  HangupHandler hangupHandler;
  EndCounters counters;
};

/// One direction of the line: its transmitter, faults, and bytes in flight.
struct Channel {
  explicit Channel(Direction d) : direction(d), faults(d) {}

  Direction direction;
  FaultInjector faults;
  LineStats stats;
  // Transmitter timing. Characters of one burst are timed from burstStart so
  // rounding never accumulates.
  Instant txFreeAt{Instant::min()};
  Instant burstStart{};
  std::int64_t burstCount = 0;
  std::uint64_t nextWriteId = 1;
  // Bytes on their way to the receiver, in arrival order.
  std::deque<Arrival> inFlight;
  // Bit-level model, used only while the two ends' settings differ.
  std::optional<UartLineModel> garbler;
};

struct SimWire::State {
  State(Executor& e, SimWireConfig c)
      : executor(e),
        config(std::move(c)),
        hostSettings(config.host),
        deviceSettings(config.device),
        modem(config.initialModemControl),
        toDevice(Direction::HostToDevice),
        toHost(Direction::DeviceToHost),
        toDeviceTimer(e),
        toHostTimer(e),
        hangupTimer(e) {
    hostRx.capacity = config.hostReceiveBuffer;
    deviceRx.capacity = config.deviceReceiveBuffer;
  }

  Executor& executor;
  SimWireConfig config;
  LineSettings hostSettings;
  LineSettings deviceSettings;
  ModemControl modem;
  ModemStatus deviceStatus;
  bool connected = true;
  bool hostOpen = true;
  bool deviceOpen = true;
  Channel toDevice;
  Channel toHost;
  Receiver hostRx;
  Receiver deviceRx;
  Timer toDeviceTimer;
  Timer toHostTimer;
  Timer hangupTimer;
  std::vector<std::unique_ptr<Timer>> timedFaults;
  std::function<void(ModemControl, Instant)> modemHandler;
  std::unique_ptr<HostEnd> hostEnd;
  std::unique_ptr<DeviceEnd> deviceEnd;

  Channel& channel(Direction d) { return d == Direction::HostToDevice ? toDevice : toHost; }
  Timer& timer(Direction d) { return d == Direction::HostToDevice ? toDeviceTimer : toHostTimer; }
  Receiver& receiverOf(Direction d) { return d == Direction::HostToDevice ? deviceRx : hostRx; }
  Receiver& senderOf(Direction d) { return d == Direction::HostToDevice ? hostRx : deviceRx; }
  const LineSettings& txSettings(Direction d) const {
    return d == Direction::HostToDevice ? hostSettings : deviceSettings;
  }
  const LineSettings& rxSettings(Direction d) const {
    return d == Direction::HostToDevice ? deviceSettings : hostSettings;
  }

  void write(Direction d, std::span<const std::uint8_t> bytes);
  void transmitCharacter(Channel& ch, std::uint8_t value, Instant start);
  Instant startOfNext(Channel& ch, Instant now) const;
  void pump(Direction d);
  void deliver(Direction d, std::uint8_t value, bool framingError, Instant at);
  void doHangUp(std::string reason);
  void settingsChanged();
};

Instant SimWire::State::startOfNext(Channel& ch, Instant now) const {
  return ch.txFreeAt > now ? ch.txFreeAt : now;
}

void SimWire::State::transmitCharacter(Channel& ch, std::uint8_t value, Instant start) {
  const LineSettings& tx = txSettings(ch.direction);
  if (start != ch.txFreeAt) {  // the line was idle, or a stall broke the burst
    ch.burstStart = start;
    ch.burstCount = 0;
  }
  const Instant end = tx.charactersEnd(ch.burstStart, ch.burstCount + 1);
  ++ch.burstCount;
  ch.txFreeAt = end;
  ++ch.stats.bytesOnLine;
  if (ch.garbler) {
    ch.garbler->transmit(value, start);
  } else {
    ch.inFlight.push_back(Arrival{end, value, false});
  }
}

void SimWire::State::write(Direction d, std::span<const std::uint8_t> bytes) {
  Receiver& sender = senderOf(d);
  sender.counters.bytesWritten += bytes.size();
  if (!connected) {
    sender.counters.bytesDiscardedNoPeer += bytes.size();
    return;
  }
  Channel& ch = channel(d);
  const std::uint64_t writeId = ch.nextWriteId++;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    Instant start = startOfNext(ch, executor.now());
    ByteVerdict verdict = ch.faults.next(bytes[i], writeId, start);
    if (verdict.stallBefore > Duration::zero()) {
      ++ch.stats.faultStalls;
      start += verdict.stallBefore;
      ch.txFreeAt = start;
      ch.burstCount = 0;
      ch.burstStart = start;
    }
    for (std::uint8_t garbage : verdict.insertBefore) {
      ++ch.stats.faultInserted;
      transmitCharacter(ch, garbage, start);
      start = ch.txFreeAt;
    }
    if (verdict.hangUp) {
      // The cable comes out as this byte would start; nothing after it arrives.
      sender.counters.bytesDiscardedNoPeer += bytes.size() - i;
      const Instant at = start;
      hangupTimer.armAt(at, [this] { doHangUp("cable pulled by a hang-up fault"); });
      break;
    }
    if (verdict.drop) {
      // The character still occupies the line; the receiver loses it.
      ++ch.stats.faultDropped;
      const LineSettings& tx = txSettings(d);
      if (start != ch.txFreeAt) {
        ch.burstStart = start;
        ch.burstCount = 0;
      }
      ch.txFreeAt = tx.charactersEnd(ch.burstStart, ch.burstCount + 1);
      ++ch.burstCount;
      continue;
    }
    if (verdict.value != bytes[i]) ++ch.stats.faultFlipped;
    transmitCharacter(ch, verdict.value, start);
  }
  pump(d);
}

void SimWire::State::pump(Direction d) {
  Channel& ch = channel(d);
  const Instant now = executor.now();
  if (ch.garbler) {
    // Everything up to the end of what is queued is known: later writes
    // start no earlier than max(now, txFreeAt).
    const Instant horizon = startOfNext(ch, now);
    for (const ReceivedCharacter& c : ch.garbler->receiveUntil(horizon)) {
      ch.inFlight.push_back(Arrival{c.at, c.value, c.framingError || c.parityError});
    }
  }
  while (!ch.inFlight.empty() && ch.inFlight.front().at <= now) {
    const Arrival a = ch.inFlight.front();
    ch.inFlight.pop_front();
    deliver(d, a.value, a.framingError, a.at);
    if (!connected) return;
  }
  std::optional<Instant> next;
  if (!ch.inFlight.empty()) next = ch.inFlight.front().at;
  if (ch.garbler) {
    if (const auto decision = ch.garbler->nextDecision(); decision && (!next || *decision < *next)) {
      next = decision;
    }
  }
  if (next) {
    timer(d).armAt(*next, [this, d] { pump(d); });
  } else {
    timer(d).cancel();
  }
}

void SimWire::State::deliver(Direction d, std::uint8_t value, bool framingError, Instant at) {
  Channel& ch = channel(d);
  Receiver& rx = receiverOf(d);
  ++ch.stats.bytesDelivered;
  if (framingError) {
    ++ch.stats.framingErrors;
    ++rx.counters.framingErrors;
  }
  const bool open = d == Direction::HostToDevice ? deviceOpen : hostOpen;
  if (!open) return;
  if (!rx.receiving) {
    if (rx.buffer.size() < rx.capacity) {
      rx.buffer.push_back(value);
    } else {
      ++rx.counters.bytesDroppedOverflow;
    }
    return;
  }
  ++rx.counters.bytesReceived;
  if (rx.handler) {
    const std::uint8_t byte = value;
    rx.handler(std::span<const std::uint8_t>(&byte, 1), at);
  }
}

void SimWire::State::doHangUp(std::string reason) {
  if (!connected) return;
  // Bytes that finish arriving at this very instant still arrive.
  for (Direction d : {Direction::DeviceToHost, Direction::HostToDevice}) {
    Channel& ch = channel(d);
    while (!ch.inFlight.empty() && ch.inFlight.front().at <= executor.now()) {
      const Arrival a = ch.inFlight.front();
      ch.inFlight.pop_front();
      deliver(d, a.value, a.framingError, a.at);
    }
  }
  connected = false;
  const Hangup event{executor.now(), std::move(reason)};
  toHost.inFlight.clear();
  toDevice.inFlight.clear();
  toHost.garbler.reset();
  toDevice.garbler.reset();
  toHostTimer.cancel();
  toDeviceTimer.cancel();
  // Both ends learn of it in their own tasks, host first.
  executor.post([this, event] {
    if (hostRx.hangupHandler) hostRx.hangupHandler(event);
  });
  executor.post([this, event] {
    if (deviceRx.hangupHandler) deviceRx.hangupHandler(event);
  });
}

void SimWire::State::settingsChanged() {
  // Characters in flight inside the bit-level model when a setting changes
  // are lost, as on a UART being reprogrammed mid-character.
  for (Channel* ch : {&toDevice, &toHost}) {
    const LineSettings& tx = txSettings(ch->direction);
    const LineSettings& rx = rxSettings(ch->direction);
    if (tx == rx) {
      ch->garbler.reset();
    } else if (!ch->garbler || ch->garbler->transmitter() != tx || ch->garbler->receiver() != rx) {
      ch->garbler.emplace(tx, rx);
    }
  }
}

// --- the two ends ---------------------------------------------------------

namespace {

class SimHostEnd final : public HostEnd {
 public:
  explicit SimHostEnd(SimWire::State& s) : s_(s) {}
  std::string name() const override { return "sim:" + s_.config.name + "/host"; }
  Capabilities capabilities() const override { return {true, s_.config.modemLines, "sim"}; }
  void write(std::span<const std::uint8_t> bytes) override {
    if (!s_.hostOpen) return;
    s_.write(Direction::HostToDevice, bytes);
  }
  Instant transmitIdleAt() const override { return s_.toDevice.txFreeAt; }
  void onReceive(ReceiveHandler h) override { s_.hostRx.handler = std::move(h); }
  void onHangup(HangupHandler h) override { s_.hostRx.hangupHandler = std::move(h); }
  void setReceiving(bool receiving) override { setReceivingOn(s_, s_.hostRx, receiving); }
  void close() override {
    if (!s_.hostOpen) return;
    s_.doHangUp("host closed the port");
    s_.hostOpen = false;
  }
  bool isOpen() const override { return s_.hostOpen && s_.connected; }
  EndCounters counters() const override { return s_.hostRx.counters; }

  Status setLineSettings(const LineSettings& settings) override {
    if (settings.baud == 0 || settings.dataBits < 5 || settings.dataBits > 8 ||
        settings.stopBits < 1 || settings.stopBits > 2) {
      return {Errc::InvalidArgument, "bad line settings " + settings.toString()};
    }
    s_.hostSettings = settings;
    s_.settingsChanged();
    return Status::ok();
  }
  LineSettings lineSettings() const override { return s_.hostSettings; }
  Status setRts(bool asserted) override { return setModem(asserted, s_.modem.dtr); }
  Status setDtr(bool asserted) override { return setModem(s_.modem.rts, asserted); }
  ModemControl modemControl() const override { return s_.modem; }
  std::optional<ModemStatus> modemStatus() const override {
    if (!s_.config.modemLines) return std::nullopt;
    return s_.deviceStatus;
  }
  Status flushInput() override {
    s_.hostRx.buffer.clear();
    return Status::ok();
  }

  static void setReceivingOn(SimWire::State& s, Receiver& rx, bool receiving) {
    rx.receiving = receiving;
    if (!receiving || rx.buffer.empty()) return;
    s.executor.post([&s, &rx] {
      if (!rx.receiving || rx.buffer.empty()) return;
      std::vector<std::uint8_t> chunk(rx.buffer.begin(), rx.buffer.end());
      rx.buffer.clear();
      rx.counters.bytesReceived += chunk.size();
      if (rx.handler) rx.handler(chunk, s.executor.now());
    });
  }

 private:
  Status setModem(bool rts, bool dtr) {
    if (!s_.config.modemLines) {
      return {Errc::Unsupported, "RTS/DTR are not wired on " + name() + " (3-wire cable)"};
    }
    const ModemControl next{rts, dtr};
    if (next == s_.modem) return Status::ok();
    s_.modem = next;
    const Instant at = s_.executor.now();
    s_.executor.post([this, next, at] {
      if (s_.modemHandler && s_.deviceOpen) s_.modemHandler(next, at);
    });
    return Status::ok();
  }
  SimWire::State& s_;
};

class SimDeviceEnd final : public DeviceEnd {
 public:
  explicit SimDeviceEnd(SimWire::State& s) : s_(s) {}
  std::string name() const override { return "sim:" + s_.config.name + "/device"; }
  Capabilities capabilities() const override { return {true, s_.config.modemLines, "sim"}; }
  void write(std::span<const std::uint8_t> bytes) override {
    if (!s_.deviceOpen) return;
    s_.write(Direction::DeviceToHost, bytes);
  }
  Instant transmitIdleAt() const override { return s_.toHost.txFreeAt; }
  void onReceive(ReceiveHandler h) override { s_.deviceRx.handler = std::move(h); }
  void onHangup(HangupHandler h) override { s_.deviceRx.hangupHandler = std::move(h); }
  void setReceiving(bool receiving) override {
    SimHostEnd::setReceivingOn(s_, s_.deviceRx, receiving);
  }
  void close() override {
    if (!s_.deviceOpen) return;
    s_.doHangUp("device closed the line");
    s_.deviceOpen = false;
  }
  bool isOpen() const override { return s_.deviceOpen && s_.connected; }
  EndCounters counters() const override { return s_.deviceRx.counters; }

  LineSettings lineSettings() const override { return s_.deviceSettings; }
  void setLineSettings(const LineSettings& settings) override {
    s_.deviceSettings = settings;
    s_.settingsChanged();
  }
  std::optional<LineSettings> hostLineSettings() const override { return s_.hostSettings; }
  std::optional<ModemControl> modemControl() const override {
    if (!s_.config.modemLines) return std::nullopt;
    return s_.modem;
  }
  void onModemControl(std::function<void(ModemControl, Instant)> handler) override {
    s_.modemHandler = std::move(handler);
  }
  void setModemStatus(const ModemStatus& status) override { s_.deviceStatus = status; }

 private:
  SimWire::State& s_;
};

}  // namespace

// --- SimWire ----------------------------------------------------------------

SimWire::SimWire(Executor& executor, SimWireConfig config)
    : state_(std::make_unique<State>(executor, std::move(config))) {
  state_->settingsChanged();
  state_->hostEnd = std::make_unique<SimHostEnd>(*state_);
  state_->deviceEnd = std::make_unique<SimDeviceEnd>(*state_);
}

SimWire::~SimWire() = default;

HostEnd& SimWire::host() { return *state_->hostEnd; }
DeviceEnd& SimWire::device() { return *state_->deviceEnd; }

void SimWire::addFault(const Fault& fault) {
  if (fault.kind == FaultKind::HangUp && fault.atInstant && !fault.atByte) {
    // A hang-up at an instant happens whether or not bytes are flowing.
    State* s = state_.get();
    auto timer = std::make_unique<Timer>(s->executor);
    timer->armAt(*fault.atInstant, [s, fault] {
      Channel& ch = s->channel(fault.direction);
      ch.faults.recordFired(FaultEvent{fault, s->executor.now(), ch.faults.bytesSeen(), 0});
      s->doHangUp("cable pulled by a hang-up fault" +
                  (fault.label.empty() ? std::string{} : " (" + fault.label + ")"));
    });
    s->timedFaults.push_back(std::move(timer));
    return;
  }
  state_->channel(fault.direction).faults.add(fault);
}

void SimWire::setRandomFaults(const RandomFaults& random) {
  state_->channel(random.direction).faults.setRandom(random);
}

std::vector<FaultEvent> SimWire::firedFaults() const {
  std::vector<FaultEvent> all = state_->toDevice.faults.fired();
  const auto& other = state_->toHost.faults.fired();
  all.insert(all.end(), other.begin(), other.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.at < b.at; });
  return all;
}

void SimWire::hangUp(std::string reason) { state_->doHangUp(std::move(reason)); }
bool SimWire::connected() const { return state_->connected; }
LineStats SimWire::stats(Direction direction) const { return state_->channel(direction).stats; }
const SimWireConfig& SimWire::config() const { return state_->config; }

}  // namespace director::link
