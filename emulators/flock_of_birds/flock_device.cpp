// SPDX-License-Identifier: MIT
#include "emulators/flock_of_birds/flock_device.hpp"

#include "emulators/flock_of_birds/faults.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace director::fob::emu {
namespace {

constexpr std::size_t kErrorQueueDepth = 8;
constexpr double kDeg = std::numbers::pi / 180.0;

/// Bytes waiting to leave one port, in order.
struct OutItem {
  bytes::Bytes data;
  std::size_t sent = 0;
  bool record = false;  ///< XOFF holds output at a record boundary (§1.4)
  Instant notBefore{};  ///< §2.2: replies through the FBB leave a little later
};

}  // namespace

FlockConfig FlockConfig::standalone(std::uint32_t baud) {
  FlockConfig c;
  c.line = link::serial8N1(baud);
  UnitConfig u;
  u.address = 0;
  u.transmitter = true;
  c.units.push_back(u);
  return c;
}

FlockConfig FlockConfig::flock(int birds, bool erc, std::uint32_t baud, PortLayout ports) {
  FlockConfig c;
  c.line = link::serial8N1(baud);
  c.ports = ports;
  int address = 1;
  if (erc) {
    UnitConfig e;
    e.address = address++;
    e.kind = UnitKind::Erc;
    e.sensor = false;
    e.erts = 1;
    c.units.push_back(e);
  }
  for (int i = 0; i < birds; ++i) {
    UnitConfig b;
    b.address = address++;
    b.transmitter = !erc && i == 0;
    b.birdSerial = static_cast<std::uint16_t>(1001 + i);
    b.sensorSerial = static_cast<std::uint16_t>(2001 + i);
    c.units.push_back(b);
  }
  return c;
}

// --- state -------------------------------------------------------------------------

struct Unit {
  explicit Unit(Executor& e, UnitConfig c)
      : config(std::move(c)), address(config.address), bootTimer(e) {}

  UnitConfig config;
  int address;
  enum class Power : std::uint8_t { Reset, Booting, Up } power = Power::Booting;
  Timer bootTimer;
  bool illegalBaud = false;
  int port = -1;  ///< index of its own RS-232 port, if it has one

  // Flock membership (§1.5, §6.3 param 50).
  bool inFlock = false;
  bool initialised = false;

  // Per-sensor settings, §1.5 power-up values (see powerUpDefaults).
  Format format = Format::PositionAngles;
  bool buttonMode = false;
  std::uint8_t metalFlag = 0;
  std::array<std::int16_t, 5> metalParams{};
  Hemisphere hemisphere = Hemisphere::Forward;
  std::optional<std::array<std::uint8_t, 2>> hemisphereParam;  ///< last CHANGE 22 (§9 pitfall 18)
  Matrix3 align = identityMatrix();
  std::optional<std::array<std::int16_t, 3>> align2Param;  ///< last CHANGE 23
  std::array<double, 3> offsetIn{};
  bool positionScale72 = false;
  std::uint8_t filterFlags = 0x04;
  std::array<std::int16_t, 7> alphaMin{}, vm{}, alphaMax{};
  std::uint8_t suddenLock = 0;
  std::uint8_t xyzReference = 0;
  std::uint8_t lineFrequency = 60;
  std::uint8_t errorMask = 0;
  std::int16_t hostDelay = 0;

  // §7 errors: a queue for param 16, its front for param 10.
  std::deque<std::pair<std::uint8_t, std::uint8_t>> errors;
  bool statusError = false;

  std::optional<BirdReading> latest;
  std::uint64_t recordsSent = 0;

  [[nodiscard]] bool up() const { return power == Power::Up; }
  [[nodiscard]] bool hasSensor() const { return config.kind == UnitKind::Bird && config.sensor; }
  [[nodiscard]] bool hasTransmitter() const {
    return config.kind == UnitKind::Erc || config.transmitter;
  }
  [[nodiscard]] int transmitters() const {
    return config.kind == UnitKind::Erc ? std::clamp(config.erts, 1, 4)
                                        : (config.transmitter ? 1 : 0);
  }

  void powerUpDefaults() {
    // §1.5 power-up table.
    format = Format::PositionAngles;
    buttonMode = false;
    metalFlag = 0;
    metalParams = {0, 32, 0, 0, 12};
    hemisphere = Hemisphere::Forward;
    hemisphereParam.reset();
    align = identityMatrix();
    align2Param.reset();
    offsetIn = {};
    positionScale72 = false;
    filterFlags = 0x04;     // AC NARROW off, AC WIDE on, DC on
    alphaMin.fill(0x028F);  // 0.02
    vm = {2, 4, 8, 32, 64, 256, 512};
    alphaMax.fill(0x7333);  // 0.9
    suddenLock = 0;
    xyzReference = 0;
    lineFrequency = 60;
    errorMask = 0;
    hostDelay = 0;
    errors.clear();
    statusError = false;
    inFlock = false;
    initialised = false;
    latest.reset();
  }
};

struct Port {
  Port(Executor& e, AddressingMode mode) : parser(mode), txTimer(e) {}

  link::DeviceEnd* end = nullptr;
  int owner = 0;  ///< index into units
  CommandParser parser;
  std::deque<OutItem> queue;
  Timer txTimer;
  bool xoff = false;
  bool dtr = true;  ///< §1.1: pulled up, so an unconnected pin means "go"
  bool rtsHeld = false;
  /// With modem lines on a link that paces in the executor's own time
  /// (SimWire) the device hands the link one byte at a time, each when the
  /// previous has left, so DTR low stops output at once (§1.4). Otherwise
  /// (a pty or TCP: no DTR; RFC 2217: DTR, but in real time, where a timer
  /// per byte runs late under load and would starve the line) it hands
  /// whole records as they are made and the link paces them; XOFF and DTR
  /// then take effect after the records already handed over (at most one
  /// record set).
  bool byteByByte = true;
  Instant streamLineFree{};  ///< byteByByte off: when the last stream set ends, from its cycle's
                             ///< instant

  struct Stream {
    bool group = false;
    int unit = 0;
    std::int64_t cycles = 0;
  };
  std::optional<Stream> stream;
};

struct FlockDevice::Impl {
  Impl(Executor& e, FlockConfig c, SensorSource& s)
      : ex(e),
        config(std::move(c)),
        sensors(s),
        measureTimer(e),
        silenceTimer(e),
        rng(config.seed) {}

  Executor& ex;
  FlockConfig config;
  SensorSource& sensors;
  std::vector<std::unique_ptr<Unit>> units;  ///< ascending address
  std::vector<std::unique_ptr<Port>> ports;

  // Flock-wide state kept by the master (or the standalone unit).
  std::uint16_t rateCount = 12125;
  int divisor = 1;
  bool group = false;
  bool sleeping = false;
  std::uint8_t syncType = 0;
  bool dataReady = false;
  std::uint8_t dataReadyChar = 0x2C;
  Matrix3 referenceFrame = identityMatrix();
  std::optional<std::array<std::int16_t, 3>> reference2Param;
  std::uint8_t transmitterMode = 0;
  int configuredUnits = 0;  ///< N of the last good CHANGE 50; 0: not configured
  Instant busyUntil{};
  int activeTransmitterUnit = -1;
  int activeTransmitterNumber = 0;
  bool fatal = false;  ///< a FATAL error stopped the flock (§7)
  PeriodicTimer measureTimer;

  std::optional<Instant> silentUntil;
  Timer silenceTimer;
  std::vector<device::Fault> recordFaults;

  DeviceCounters counters;
  bool lineSaturated = false;
  Rng rng;

  // --- lookups ---
  Unit* unitAt(int address) {
    for (auto& u : units) {
      if (u->address == address) return u.get();
    }
    return nullptr;
  }
  int indexOf(const Unit& u) const {
    for (std::size_t i = 0; i < units.size(); ++i) {
      if (units[i].get() == &u) return static_cast<int>(i);
    }
    return -1;
  }
  bool standalone() const { return units.size() == 1 && units[0]->address == 0; }
  Unit* master() { return standalone() ? units[0].get() : unitAt(1); }
  /// Takes master-or-standalone commands (§2.3: RUN, SLEEP, params 6, 8...).
  static bool masterLike(const Unit& u) { return u.address <= 1; }
  bool flockRunning() {
    Unit* m = master();
    if (!m || !m->up()) return false;
    return standalone() || configuredUnits > 0;
  }
  bool unitRunning(const Unit& u) {
    return u.up() && flockRunning() && (standalone() || u.inFlock);
  }
  bool silent() const { return silentUntil.has_value(); }
  double fullScale(const Unit& u) {
    // §5.1: 144 in with an ERT; otherwise param 3.
    const bool ert =
        activeTransmitterUnit >= 0 &&
        units[static_cast<std::size_t>(activeTransmitterUnit)]->config.kind == UnitKind::Erc;
    if (ert) return kFullScaleErtIn;
    return u.positionScale72 ? kFullScaleStandard72In : kFullScaleStandardIn;
  }

  // --- errors (§7) ---
  void raise(Unit& u, std::uint8_t code, std::uint8_t extra = 0) {
    ++counters.errorsRaised;
    if (code == error::kInvalidCommand) ++counters.invalidCommands;
    auto push = [](Unit& at, std::uint8_t c, std::uint8_t x) {
      if (at.errors.size() == kErrorQueueDepth) at.errors.pop_front();
      at.errors.emplace_back(c, x);
      at.statusError = true;
    };
    push(u, code, extra);
    // Our model: an error a slave detects also reaches the master's
    // expanded error code (param 16 is master-only, §2.3), with the
    // slave's address as the extra byte, as error 13 carries it.
    Unit* m = master();
    if (m && m != &u) push(*m, code, static_cast<std::uint8_t>(u.address));
    const ErrorInfo* info = errorInfo(code);
    if (info && info->type == ErrorType::Fatal) {
      fatal = true;  // §7: the flock stops
      for (auto& p : ports) endStream(*p);
    }
  }

  // --- lifecycle ---
  void startBoot(Unit& u) {
    u.power = Unit::Power::Booting;
    setModemStatus(u, false);
    u.bootTimer.armAfter(config.bootTime, [this, &u] { powerUp(u); });
  }

  void holdReset(Unit& u) {
    // §11.1: discard input, no output, no CD/DSR/CTS.
    u.bootTimer.cancel();
    u.power = Unit::Power::Reset;
    setModemStatus(u, false);
    if (u.port >= 0) {
      Port& p = *ports[static_cast<std::size_t>(u.port)];
      p.queue.clear();
      p.parser.reset();
      p.stream.reset();
      p.xoff = false;
    }
    leaveFlock(u);
  }

  void leaveFlock(Unit& u) {
    if (masterLike(u)) {
      flockDown();  // without its master the flock is no longer configured
      return;
    }
    u.inFlock = false;
    u.initialised = false;
    for (auto& p : ports) {
      if (p->stream && !p->stream->group && p->stream->unit == indexOf(u)) p->stream.reset();
    }
  }

  void flockDown() {
    configuredUnits = 0;
    for (auto& x : units) {
      x->inFlock = false;
      x->initialised = false;
    }
    for (auto& p : ports) p->stream.reset();
    measureTimer.stop();
  }

  void powerUp(Unit& u) {
    // §1.5: the state after the boot blinks.
    ++counters.resets;
    u.power = Unit::Power::Up;
    u.powerUpDefaults();
    if (u.port >= 0) {
      Port& p = *ports[static_cast<std::size_t>(u.port)];
      p.parser.reset();
      p.queue.clear();
      p.xoff = false;  // XON at power-up
    }
    setModemStatus(u, true);
    if (masterLike(u)) {
      rateCount = config.powerUpRateCount;
      divisor = 1;
      group = false;
      sleeping = false;
      syncType = 0;
      dataReady = false;
      dataReadyChar = 0x2C;
      referenceFrame = identityMatrix();
      reference2Param.reset();
      transmitterMode = 0;
      fatal = false;
      activeTransmitterUnit = -1;
      flockDown();
      if (standalone()) {
        // §1.5: a standalone unit runs at once.
        u.inFlock = true;
        activeTransmitterUnit = 0;
        restartMeasurement(ex.now());
      }
    }
    if (u.illegalBaud) raise(u, error::kIllegalBaud);
  }

  void setModemStatus(Unit& u, bool flying) {
    // §1.1: CD, DSR and CTS are high while the bird FLYs.
    if (u.port < 0) return;
    Port& p = *ports[static_cast<std::size_t>(u.port)];
    if (p.end) p.end->setModemStatus({flying, flying, flying, false});
  }

  // --- measurement (§4.5, §6.3) ---
  void restartMeasurement(Instant first) {
    measureTimer.start(first, measurementPeriodNumeratorNs(rateCount, config.crystalMHz),
                       config.crystalMHz, [this](std::int64_t, Instant t) { onMeasurement(t); });
  }

  BirdReading measure(Unit& u, Instant t) {
    if (!u.latest) u.latest = sensors.read(u.address, t);
    return *u.latest;
  }

  void onMeasurement(Instant t) {
    if (!flockRunning() || fatal || sleeping) return;  // §3 SLEEP: the data no longer changes
    ++counters.measurements;
    for (auto& u : units) {
      if (u->hasSensor() && unitRunning(*u)) u->latest = sensors.read(u->address, t);
    }
    for (auto& p : ports) streamCycle(*p, t);
    if (dataReady) {
      // §6.2 param 8: one character per measurement cycle.
      if (Unit* m = master(); m && m->port >= 0) {
        enqueue(*ports[static_cast<std::size_t>(m->port)], {dataReadyChar}, false, ex.now());
      }
    }
  }

  void streamCycle(Port& p, Instant cycleAt) {
    if (!p.stream) return;
    Port::Stream& s = *p.stream;
    const std::int64_t k = s.cycles++;
    if (k % divisor != 0) return;  // §4.5: one record set per `divisor` cycles
    if (silent() || !p.dtr || p.xoff) {
      ++counters.cyclesSuppressed;
      return;
    }
    // §4.5 UNCERTAIN, our choice: the bird never queues stream data behind
    // a set still on the line; it skips the cycle whole, so records stay
    // whole and fresh and the line is never asked for more than it carries.
    // Where the link is paced by the device (SimWire) its idle instant is
    // exact. Where the executor may run late (real time over a pty) the
    // line is judged from the cycle's scheduled instant, so a stalled
    // process does not make the device skip cycles the line could carry.
    const bool busy =
        p.byteByByte ? p.end->transmitIdleAt() > ex.now() : p.streamLineFree > cycleAt;
    if (!p.queue.empty() || busy) {
      ++counters.cyclesSkippedLineBusy;
      lineSaturated = true;
      return;
    }
    const std::size_t bytesOut =
        s.group ? emitSet(p, ex.now())
                : emitRecord(p, *units[static_cast<std::size_t>(s.unit)], false, ex.now());
    p.streamLineFree =
        p.end->lineSettings().charactersEnd(cycleAt, static_cast<std::int64_t>(bytesOut));
  }

  // --- records ---
  RecordValues valuesFor(Unit& u) {
    RecordValues v;
    if (u.config.kind == UnitKind::Erc) {
      // §2.3: the ERC has no sensor: a fixed position and zero orientation.
      v.positionIn = config.ercFixedPositionIn;
      v.angles = {};
      v.matrix = identityMatrix();
      v.quaternion = {};
      return v;
    }
    const BirdReading r = measure(u, ex.now());
    std::array<double, 3> p = r.positionIn;
    const Matrix3& rTS = r.orientation;
    // §5.5: mirror through the origin when the hemisphere's axis has the
    // wrong sign (MANUAL).
    const HemisphereInfo& h = hemisphereInfo(u.hemisphere);
    if (p[static_cast<std::size_t>(h.coordinate)] * h.forcedSign < 0) p = {-p[0], -p[1], -p[2]};
    // OFFSET (§3; our reading of the manual): the reported point is offset
    // from the sensor centre by the given vector in sensor axes.
    const auto off = applyMatrix(rTS, u.offsetIn);
    for (int i = 0; i < 3; ++i) p[i] += off[i];
    // REFERENCE FRAME (§3): orientation relative to the reference frame;
    // position too when param 17 is set.
    const Matrix3 refT = transpose(referenceFrame);
    Matrix3 out = multiply(refT, rTS);
    if (u.xyzReference) p = applyMatrix(refT, p);
    // ANGLE ALIGN / BORESIGHT (§3): the orientation of what the sensor is
    // mounted on, R * A^T.
    out = multiply(out, transpose(u.align));
    // §1.3, §9 pitfall 19: in expanded addressing a sensor closer than 10 in
    // (32 in with an ERT) outputs all zeros.
    const double range = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (config.addressing != AddressingMode::Normal &&
        range < (fullScale(u) == kFullScaleErtIn ? 32.0 : 10.0)) {
      v.positionIn = {};
      v.angles = {};
      v.matrix.fill(0.0);
      v.quaternion = {0, 0, 0, 0};
      return v;
    }
    v.positionIn = p;
    v.angles = anglesFromRotation(out);
    v.matrix = transpose(out);  // §5.3: M = R^T
    v.quaternion = birdQuaternion(out, config.quaternion);
    return v;
  }

  bytes::Bytes buildRecord(Unit& u, bool groupByte) {
    const RecordShape shape{u.format, u.buttonMode, u.metalFlag >= 1, groupByte};
    const BirdReading reading = u.hasSensor() ? measure(u, ex.now()) : BirdReading{};
    const RecordValues values = valuesFor(u);
    bytes::Bytes out;
    out.reserve(shape.length());
    const RecordTrailer trailer{isButtonValue(reading.buttons) ? reading.buttons : std::uint8_t{0},
                                static_cast<std::uint8_t>(reading.metal & 0x7F),
                                static_cast<std::uint8_t>(u.address)};
    encodeRecord(shape, quantise(shape.layout(), values, fullScale(u)), trailer, out);
    return out;
  }

  void applyRecordFaults(int address, bytes::Bytes& rec) {
    namespace k = device::fault;
    for (auto it = recordFaults.begin(); it != recordFaults.end(); ++it) {
      if (it->bird != 0 && it->bird != address) continue;
      const device::Fault f = *it;
      recordFaults.erase(it);
      ++counters.faultsFired;
      if (f.is(k::kLoseByte)) {
        // Default: the phasing byte, the one the host frames records by (§4.1).
        const std::size_t i = std::min<std::size_t>(f.index.value_or(0), rec.size() - 1);
        rec.erase(rec.begin() + static_cast<std::ptrdiff_t>(i));
      } else if (f.is(k::kTruncate)) {
        rec.resize(std::min<std::size_t>(f.count.value_or(8), rec.size() - 1));
      } else if (f.is(k::kFlip)) {
        rec[f.index.value_or(0) % rec.size()] ^= f.mask.value_or(0x01);
      } else if (f.is(k::kGarbage)) {
        bytes::Bytes garbage(f.count.value_or(8));
        for (auto& b : garbage) b = rng.byte();
        rec.insert(rec.begin(), garbage.begin(), garbage.end());
      }
      return;
    }
  }

  /// Returns the bytes queued.
  std::size_t emitRecord(Port& p, Unit& u, bool groupByte, Instant notBefore) {
    bytes::Bytes rec = buildRecord(u, groupByte);
    applyRecordFaults(u.address, rec);
    ++u.recordsSent;
    ++counters.recordsSent;
    const std::size_t n = rec.size();
    enqueue(p, std::move(rec), true, notBefore);
    return n;
  }

  std::size_t emitSet(Port& p, Instant notBefore) {
    // §4.4: one record per running bird with a sensor, ascending address,
    // each ending with its address byte.
    std::size_t n = 0;
    for (auto& u : units) {
      if (u->hasSensor() && unitRunning(*u)) n += emitRecord(p, *u, true, notBefore);
    }
    return n;
  }

  // --- output ---
  void enqueue(Port& p, bytes::Bytes data, bool record, Instant notBefore) {
    if (!p.end || data.empty()) return;
    if (!record) counters.replyBytesSent += data.size();
    p.queue.push_back(OutItem{std::move(data), 0, record, notBefore});
    pump(p);
  }

  bool canTransmit(const Port& p) {
    const Unit& owner = *units[static_cast<std::size_t>(p.owner)];
    if (!owner.up() || silent() || !p.dtr) return false;    // §1.4, §11.2: DTR low stops at once
    if (p.xoff && p.queue.front().sent == 0) return false;  // §1.4: XOFF at the end of a record
    return true;
  }

  void pump(Port& p) {
    while (!p.queue.empty()) {
      if (!canTransmit(p)) {
        p.txTimer.cancel();
        return;
      }
      OutItem& item = p.queue.front();
      const Instant now = ex.now();
      const Instant ready =
          p.byteByByte ? std::max(item.notBefore, p.end->transmitIdleAt()) : item.notBefore;
      if (ready > now) {
        p.txTimer.armAt(ready, [this, &p] { pump(p); });
        return;
      }
      const std::size_t n = p.byteByByte ? 1 : item.data.size() - item.sent;
      p.end->write(std::span(item.data).subspan(item.sent, n));
      item.sent += n;
      if (item.sent == item.data.size()) p.queue.pop_front();
    }
  }

  void endStream(Port& p) { p.stream.reset(); }

  // --- input ---
  void onBytes(Port& p, std::span<const std::uint8_t> data) {
    counters.bytesReceived += data.size();
    for (std::size_t i = 0; i < data.size(); ++i) {
      Unit& owner = *units[static_cast<std::size_t>(p.owner)];
      if (!owner.up() || silent() || ex.now() < busyUntil) {
        ++counters.bytesIgnored;
        p.parser.reset();
        continue;
      }
      for (const auto& item : p.parser.feed(data.subspan(i, 1))) handle(p, item);
    }
  }

  void onModem(Port& p, link::ModemControl mc) {
    Unit& owner = *units[static_cast<std::size_t>(p.owner)];
    if (mc.rts && !p.rtsHeld) {
      // §1.1: RTS high holds the bird in standby/reset.
      p.rtsHeld = true;
      endSilence();
      holdReset(owner);
    } else if (!mc.rts && p.rtsHeld) {
      p.rtsHeld = false;
      ++counters.rtsResets;
      startBoot(owner);  // §11.1: power-up sequence on release
    }
    p.dtr = mc.dtr;
    pump(p);
  }

  void endSilence() {
    silentUntil.reset();
    silenceTimer.cancel();
  }

  // --- commands (§3) ---
  void handle(Port& p, const CommandParser::Item& item) {
    ++counters.commands;
    Unit& owner = *units[static_cast<std::size_t>(p.owner)];
    const Command& c = item.command;
    Unit* target = &owner;
    bool viaFbb = false;
    if (c.address && *c.address != owner.address) {
      // §2.2: route through the FBB; a prefix to the master itself behaves
      // like no prefix.
      if (*c.address >= broadcastAddress(config.addressing)) {
        raise(owner, error::kInvalidCommand);
        return;
      }
      target = unitAt(*c.address);
      if (!target || !target->up()) {
        raise(owner, error::kNoFbbResponse, *c.address);  // §7 error 13
        return;
      }
      viaFbb = true;
    }
    if (item.issue != CommandParser::Issue::None) {
      raise(*target, error::kInvalidCommand);  // §2.1
      return;
    }
    execute(p, *target, c, viaFbb ? ex.now() + config.fbbResponseDelay : ex.now());
  }

  bool requireMaster(Unit& t) {
    if (masterLike(t)) return true;
    raise(t, error::kNotMaster);  // §7 error 7
    return false;
  }
  bool requireFbbMaster(Unit& t) {
    // FBB-only commands (/, params 35, 50) need a flock master; a
    // standalone unit is not one (§6.3 example: its status lacks B15).
    if (t.address == 1 && !standalone()) return true;
    raise(t, error::kNotMaster);
    return false;
  }
  bool requireGroupTarget(Unit& t) {
    // §2.3: master only in group mode.
    if (!group || masterLike(t)) return true;
    raise(t, error::kNotMaster);
    return false;
  }
  bool checkTarget(Unit& t, Target target) {
    switch (target) {
      case Target::Any:
      case Target::Sensor:
        return true;
      case Target::MasterOnly:
        return requireMaster(t);
      case Target::MasterInGroup:
        return requireGroupTarget(t);
    }
    return true;
  }

  void dataRequest(Port& p, Unit& t, Instant notBefore) {
    if (fatal) return;  // §7: the flock has stopped
    if (!unitRunning(t)) {
      // §11.5 UNCERTAIN: a data request before auto-configuration raises
      // error 9 and sends nothing.
      raise(t, error::kNotInitialised);
      return;
    }
    if (group && masterLike(t)) {
      emitSet(p, notBefore);
    } else {
      emitRecord(p, t, false, notBefore);
    }
  }

  static Angles anglesFromWords(std::span<const std::uint8_t> d) {
    return {fromCount(getPlainWord(d, 0), Quantity::Angle, 0),
            fromCount(getPlainWord(d, 2), Quantity::Angle, 0),
            fromCount(getPlainWord(d, 4), Quantity::Angle, 0)};
  }
  static Angles anglesFromSinCos(std::span<const std::uint8_t> d) {
    auto angle = [&](std::size_t at) {
      return std::atan2(getPlainWord(d, at), getPlainWord(d, at + 2)) / kDeg;
    };
    return {angle(0), angle(4), angle(8)};
  }

  void execute(Port& p, Unit& t, const Command& c, Instant replyAt) {
    const CommandInfo* info = commandInfo(c.code);
    if (info && c.code != code::kExamine && c.code != code::kChange &&
        !checkTarget(t, info->target)) {
      return;
    }
    const auto d = c.payload();
    if (const RecordLayout* layout = layoutForCommand(c.code)) {
      t.format = layout->format;
      endStream(p);  // §3 STREAM: any output-format command stops it
      return;
    }
    if (const auto div = reportRateDivisor(c.code)) {
      divisor = *div;
      return;
    }
    switch (c.code) {
      case code::kPoint:
        endStream(p);  // §3: POINT also ends stream mode and still outputs a record
        dataRequest(p, t, replyAt);
        return;
      case code::kStream:
        if (fatal) return;
        if (!unitRunning(t)) {
          raise(t, error::kNotInitialised);
          return;
        }
        // §4.5: records from the next measurement cycle on.
        p.stream = Port::Stream{group && masterLike(t), indexOf(t), 0};
        return;
      case code::kStreamStop:
        endStream(p);
        return;
      case code::kRun:
        if (!standalone() && configuredUnits == 0) {
          raise(t, error::kNotInitialised);
          return;
        }
        sleeping = false;
        return;
      case code::kSleep:
        sleeping = true;
        return;
      case code::kExamine:
        examine(p, t, d[0], replyAt);
        return;
      case code::kChange:
        change(t, d[0], d.subspan(1));
        return;
      case code::kHemisphere: {
        const HemisphereInfo* h = hemisphereFromBytes(d[0], d[1]);
        if (!h) {
          raise(t, error::kInvalidCommand);
          return;
        }
        t.hemisphere = h->hemisphere;
        return;
      }
      case code::kButtonMode:
        if (d[0] > 1) {
          raise(t, error::kInvalidCommand);
          return;
        }
        t.buttonMode = d[0] == 1;
        return;
      case code::kButtonRead: {
        const std::uint8_t b = t.hasSensor() ? measure(t, ex.now()).buttons : 0;
        enqueue(p, {b}, false, replyAt);
        return;
      }
      case code::kAngleAlign1:
        t.align = rotationFromAngles(anglesFromSinCos(d));
        return;
      case code::kAngleAlign2:
        t.align = rotationFromAngles(anglesFromWords(d));
        return;
      case code::kReferenceFrame1:
        referenceFrame = rotationFromAngles(anglesFromSinCos(d));
        return;
      case code::kReferenceFrame2:
        referenceFrame = rotationFromAngles(anglesFromWords(d));
        return;
      case code::kBoresight:
        // Output becomes zero orientation at this instant.
        if (t.hasSensor())
          t.align = multiply(transpose(referenceFrame), measure(t, ex.now()).orientation);
        return;
      case code::kBoresightRemove:
        t.align = identityMatrix();
        return;
      case code::kOffset:
        for (std::size_t i = 0; i < 3; ++i) {
          t.offsetIn[i] = fromCount(getPlainWord(d, 2 * i), Quantity::Position, fullScale(t));
        }
        return;
      case code::kMetal:
        // §3: flag >= 1 appends the metal byte. The data byte's meaning
        // (sensitivity, offset, ... by flag value) is not in the spec; it is
        // accepted and not modelled.
        t.metalFlag = d[0];
        t.metalParams[0] = t.metalFlag >= 1 ? 1 : 0;
        return;
      case code::kMetalError: {
        const std::uint8_t m = t.hasSensor() ? (measure(t, ex.now()).metal & 0x7F) : 0;
        enqueue(p, {m}, false, replyAt);
        return;
      }
      case code::kNextTransmitter: {
        const int address = d[0] >> 4;
        const int number = d[0] & 0x0F;
        Unit* x = unitAt(address);
        if (!x || !x->up() || number >= x->transmitters()) {
          raise(t, error::kTransmitterNotAccessible);  // §3: error 29
          return;
        }
        activeTransmitterUnit = indexOf(*x);
        activeTransmitterNumber = number;
        return;
      }
      case code::kFbbReset:
        if (!requireFbbMaster(t)) return;
        // §3: the master resets all slaves; the flock must be configured again.
        for (auto& u : units) {
          if (u->address > 1) {
            holdReset(*u);
            startBoot(*u);
          }
        }
        flockDown();
        return;
      case code::kSync:
        if (d[0] == 255) {
          // §3: pickup placement: scan voltage and scan-rate count, plain
          // words. No CRT pickup is emulated, so both are 0.
          enqueue(p, {0, 0, 0, 0}, false, replyAt);
        } else if (d[0] <= 3 || d[0] == 8) {
          syncType = d[0];
        } else {
          raise(t, error::kInvalidCommand);
        }
        return;
      case code::kXoff:
        p.xoff = true;
        return;
      case code::kXon:
        p.xoff = false;
        pump(p);
        return;
      default:
        raise(t, error::kInvalidCommand);
        return;
    }
  }

  // --- EXAMINE / CHANGE (§6) ---
  std::uint16_t statusWord(Unit& u, const Port& p) {
    using namespace status;
    std::uint16_t w = 0;
    if (u.address == 1 && !standalone()) w |= kMaster;
    if (u.initialised) w |= kInitialised;
    if (u.statusError) w |= kError;
    const bool running = unitRunning(u) && !sleeping && !fatal;
    if (running) w |= kRunning;
    if (syncType == 8) w |= kHostSync;
    if (config.addressing != AddressingMode::Normal) w |= kExpandedAddressing;
    if (syncType >= 1 && syncType <= 3) w |= kCrtSync;
    if (syncType == 0) w |= kNoSync;
    if (p.xoff && masterLike(u)) w |= kXoff;
    // §6.3 UNCERTAIN: "B5 same as B12" read as B5 = NOT B12.
    if (!running) w |= kSleep;
    w |= static_cast<std::uint16_t>(static_cast<unsigned>(u.format) << kFormatShift);
    const bool streaming =
        std::any_of(ports.begin(), ports.end(), [&](const std::unique_ptr<Port>& q) {
          return q->stream && (q->stream->unit == indexOf(u) || (q->stream->group && u.inFlock));
        });
    if (streaming) w |= kStream;
    return w;
  }

  std::uint8_t systemStatusByte(Unit& u) {
    using namespace system_status;
    if (!u.up()) return 0;
    std::uint8_t b = kAccessible;
    // §11.5: before auto-configuration only bit 7 is reported.
    if (!standalone() && configuredUnits == 0) return b;
    if (!standalone() && !u.inFlock) return b;
    if (!sleeping && !fatal) b |= kRunning;
    if (u.hasSensor()) b |= kHasSensor;
    if (u.config.kind == UnitKind::Erc) b |= kErt;
    for (int i = 0; i < u.transmitters(); ++i) b |= static_cast<std::uint8_t>(1U << i);
    return b;
  }

  bytes::Bytes autoConfigReply() {
    // §6.3: mode byte, then "devices" and "dependents" words (LS byte
    // first, UNCERTAIN). Dependents (our reading): running units whose
    // sensor uses the flock's transmitter.
    const int n = std::max(configuredUnits, 0);
    std::vector<std::uint16_t> devices(8, 0), dependents(8, 0);
    auto setBit = [](std::vector<std::uint16_t>& words, int address) {
      if (address <= 14) {
        words[0] |= static_cast<std::uint16_t>(1U << address);
      } else if (address <= 30) {
        words[1] |= static_cast<std::uint16_t>(1U << (address - 15));
      } else {
        const int k = address - 31;
        words[static_cast<std::size_t>(2 + k / 16)] |= static_cast<std::uint16_t>(1U << (k % 16));
      }
    };
    for (auto& u : units) {
      if (u->address >= 1 && u->address <= n && u->inFlock) {
        setBit(devices, u->address);
        if (u->hasSensor()) setBit(dependents, u->address);
      }
    }
    bytes::Bytes out{static_cast<std::uint8_t>(n > 0 ? 1 : 0)};
    bytes::putU16LE(out, devices[0]);
    bytes::putU16LE(out, dependents[0]);
    if (config.addressing != AddressingMode::Normal) bytes::putU16LE(out, devices[1]);
    if (config.addressing == AddressingMode::SuperExpanded) {
      for (std::size_t k = 2; k < 8; ++k) bytes::putU16LE(out, devices[k]);
    }
    return out;
  }

  void examine(Port& p, Unit& t, std::uint8_t number, Instant replyAt) {
    const ParamInfo* info = paramInfo(number);
    if (!info) {
      raise(t, error::kInvalidCommand);
      return;
    }
    if (!checkTarget(t, info->target)) return;
    bytes::Bytes out;
    auto words = [&out](std::span<const std::int16_t> ws) {
      for (std::int16_t w : ws) putPlainWord(out, w);
    };
    auto word = [&out](std::int64_t v) {
      putPlainWord(out, static_cast<std::int16_t>(static_cast<std::uint16_t>(v)));
    };
    switch (number) {
      case param::kBirdStatus:
        word(statusWord(t, p));
        t.statusError = false;  // §6.3: reading the status clears B13
        break;
      case param::kSoftwareRevision:
        out = {static_cast<std::uint8_t>(config.firmwareMajor +
                                         (t.config.kind == UnitKind::Erc ? 1 : 0)),
               config.firmwareMinor};
        break;
      case param::kCrystalSpeed:
        out = {static_cast<std::uint8_t>(config.crystalMHz), 0};
        break;
      case param::kPositionScaling:
        out = {static_cast<std::uint8_t>(t.positionScale72 ? 1 : 0), 0};
        break;
      case param::kFilterOnOff:
        out = {t.filterFlags, 0};
        break;
      case param::kAlphaMin:
        words(t.alphaMin);
        break;
      case param::kMeasurementRateCount:
        word(rateCount);
        break;
      case param::kMeasurementRate:
        word(std::lround(measurementRateHz(rateCount, config.crystalMHz) * 256.0));
        break;
      case param::kDataReadyOutput:
        out = {static_cast<std::uint8_t>(dataReady ? 1 : 0)};
        break;
      case param::kDataReadyCharacter:
        out = {dataReadyChar};
        break;
      case param::kErrorCode:
        // §7: reading param 10 resets the error register to 0.
        out = {t.errors.empty() ? std::uint8_t{0} : t.errors.front().first};
        t.errors.clear();
        break;
      case param::kErrorDetectMask:
        out = {t.errorMask};
        break;
      case param::kDcFilterVm:
        words(t.vm);
        break;
      case param::kAlphaMax:
        words(t.alphaMax);
        break;
      case param::kSuddenOutputLock:
        out = {t.suddenLock};
        break;
      case param::kSystemModelId: {
        const std::string_view model = t.config.kind == UnitKind::Erc ? kModelErc : kModelBird;
        out.assign(model.begin(), model.end());
        break;
      }
      case param::kExpandedErrorCode:
        // §7: VR Juggler reads this until 0, draining queued errors.
        if (t.errors.empty()) {
          out = {0, 0};
        } else {
          out = {t.errors.front().first, t.errors.front().second};
          t.errors.pop_front();
        }
        break;
      case param::kXyzReferenceFrame:
        out = {t.xyzReference};
        break;
      case param::kTransmitterMode:
        out = {transmitterMode};
        break;
      // §6.2 UNCERTAIN: binary 0/1/3 (the majority), not VESS's ASCII digit.
      case param::kAddressingMode:
        out = {static_cast<std::uint8_t>(config.addressing)};
        break;
      case param::kLineFrequency:
        out = {t.lineFrequency};
        break;
      case param::kFbbAddress:
        out = {static_cast<std::uint8_t>(t.address)};
        break;
      case param::kHemisphere: {
        // §9 pitfall 18: meaningful only if last set through param 22.
        const auto h = t.hemisphereParam.value_or(std::array<std::uint8_t, 2>{0, 0});
        out = {h[0], h[1]};
        break;
      }
      case param::kAngleAlign2:
        words(t.align2Param.value_or(std::array<std::int16_t, 3>{}));
        break;
      case param::kReferenceFrame2:
        words(reference2Param.value_or(std::array<std::int16_t, 3>{}));
        break;
      case param::kBirdSerial:
        word(t.config.birdSerial);
        break;
      case param::kSensorSerial:
        word(t.config.sensorSerial);
        break;
      case param::kTransmitterSerial:
        word(t.config.transmitterSerial);
        break;
      case param::kMetalDetection:
        words(t.metalParams);
        break;
      case param::kReportRate:
        out = {static_cast<std::uint8_t>(divisor)};
        break;
      case param::kHostResponseDelay:
        word(t.hostDelay);
        break;
      case param::kGroupMode:
        out = {static_cast<std::uint8_t>(group ? 1 : 0)};
        break;
      case param::kSystemStatus: {
        const std::size_t n = info->replyLength(config.addressing);
        out.assign(n, 0);
        if (standalone()) {
          // §6.3 UNCERTAIN for a standalone unit; it reports itself first.
          out[0] = systemStatusByte(t);
        } else {
          for (std::size_t a = 1; a <= n; ++a) {
            if (Unit* u = unitAt(static_cast<int>(a))) out[a - 1] = systemStatusByte(*u);
          }
        }
        break;
      }
      case param::kAutoConfig:
        out = autoConfigReply();
        break;
      default:
        raise(t, error::kInvalidCommand);
        return;
    }
    enqueue(p, std::move(out), false, replyAt);
  }

  bool checkRate(double hz, Unit& t) {
    if (hz >= kMinMeasurementRateHz && hz <= kMaxMeasurementRateHz) return true;
    raise(t, error::kInvalidCommand);  // our choice: outside 20..144 Hz is refused
    return false;
  }

  void change(Unit& t, std::uint8_t number, std::span<const std::uint8_t> d) {
    const ParamInfo* info = paramInfo(number);
    if (!info || !info->changeData) {
      raise(t, error::kInvalidCommand);
      return;
    }
    if (number == param::kGroupMode || number == param::kAutoConfig) {
      if (!requireFbbMaster(t)) return;
    } else if (!checkTarget(t, info->target)) {
      return;
    }
    auto wordAt = [&](std::size_t i) { return getPlainWord(d, 2 * i); };
    auto readWords = [&](auto& arr) {
      for (std::size_t i = 0; i < arr.size(); ++i) arr[i] = wordAt(i);
    };
    switch (number) {
      case param::kPositionScaling:
        t.positionScale72 = d[0] != 0;
        return;
      case param::kFilterOnOff:
        t.filterFlags = d[0] & 0x07;
        return;
      case param::kAlphaMin:
        readWords(t.alphaMin);
        return;
      case param::kDcFilterVm:
        readWords(t.vm);
        return;
      case param::kAlphaMax:
        readWords(t.alphaMax);
        return;
      case param::kMeasurementRateCount: {
        const auto count = static_cast<std::uint16_t>(wordAt(0));
        if (count == 0 || !checkRate(measurementRateHz(count, config.crystalMHz), t)) {
          if (count == 0) raise(t, error::kInvalidCommand);
          return;
        }
        rateCount = count;
        if (flockRunning()) restartMeasurement(ex.now());
        return;
      }
      case param::kMeasurementRate: {
        const double hz = static_cast<std::uint16_t>(wordAt(0)) / 256.0;
        if (!checkRate(hz, t)) return;
        rateCount = measurementCountFor(hz, config.crystalMHz);  // §6.3: keep 6 and 7 consistent
        if (flockRunning()) restartMeasurement(ex.now());
        return;
      }
      case param::kDataReadyOutput:
        dataReady = d[0] != 0;
        return;
      case param::kDataReadyCharacter:
        dataReadyChar = d[0];
        return;
      case param::kErrorDetectMask:
        if (d[0] != 0 && d[0] != 1 && d[0] != 3) {
          raise(t, error::kInvalidCommand);
          return;
        }
        t.errorMask = d[0];
        return;
      case param::kSuddenOutputLock:
        t.suddenLock = d[0] ? 1 : 0;
        return;
      case param::kXyzReferenceFrame:
        t.xyzReference = d[0] ? 1 : 0;
        return;
      case param::kTransmitterMode:
        if (d[0] > 2) {
          raise(t, error::kInvalidCommand);
          return;
        }
        transmitterMode = d[0];
        return;
      case param::kLineFrequency:
        t.lineFrequency = d[0];
        return;
      case param::kHemisphere: {
        const HemisphereInfo* h = hemisphereFromBytes(d[0], d[1]);
        if (!h) {
          raise(t, error::kInvalidCommand);
          return;
        }
        t.hemisphere = h->hemisphere;
        t.hemisphereParam = std::array<std::uint8_t, 2>{d[0], d[1]};
        return;
      }
      case param::kAngleAlign2:
        t.align2Param = std::array<std::int16_t, 3>{wordAt(0), wordAt(1), wordAt(2)};
        t.align = rotationFromAngles(anglesFromWords(d));
        return;
      case param::kReferenceFrame2:
        reference2Param = std::array<std::int16_t, 3>{wordAt(0), wordAt(1), wordAt(2)};
        referenceFrame = rotationFromAngles(anglesFromWords(d));
        return;
      case param::kMetalDetection:
        readWords(t.metalParams);
        t.metalFlag = t.metalParams[0] >= 1 ? 1 : 0;
        return;
      case param::kReportRate:
        if (d[0] < 1 || d[0] > 127) {
          raise(t, error::kInvalidCommand);
          return;
        }
        divisor = d[0];
        return;
      case param::kHostResponseDelay:
        t.hostDelay = wordAt(0);
        return;
      case param::kGroupMode:
        if (d[0] > 1) {
          raise(t, error::kInvalidCommand);
          return;
        }
        group = d[0] == 1;
        return;
      case param::kAutoConfig:
        autoConfigure(t, d[0]);
        return;
      default:
        raise(t, error::kInvalidCommand);
        return;
    }
  }

  void autoConfigure(Unit& t, int n) {
    // §6.3 CHANGE 50: use the units at 1..N (contiguous; an ERC counts).
    if (n < 1 || n > maxUnitAddress(config.addressing)) {
      raise(t, error::kInvalidCommand);
      return;
    }
    for (auto& p : ports) endStream(*p);  // "stream mode must be stopped first"
    flockDown();
    fatal = false;  // "re-sending it reconfigures the flock or clears errors"
    for (int a = 1; a <= n; ++a) {
      Unit* u = unitAt(a);
      if (!u || !u->up()) {
        raise(t, error::kNoFbbResponse, static_cast<std::uint8_t>(a));
        return;
      }
    }
    int transmitterUnit = -1;
    for (auto& u : units) {
      if (u->address >= 1 && u->address <= n && u->hasTransmitter()) {
        transmitterUnit = indexOf(*u);
        break;
      }
    }
    if (transmitterUnit < 0) {
      raise(t, error::kTransmitterNotAccessible);
      return;
    }
    for (auto& u : units) {
      u->inFlock = u->address >= 1 && u->address <= n;
      u->initialised = u->inFlock;
    }
    configuredUnits = n;
    activeTransmitterUnit = transmitterUnit;
    activeTransmitterNumber = 0;
    sleeping = false;
    ++counters.autoConfigs;
    busyUntil = ex.now() + config.autoConfigBusy;
    restartMeasurement(busyUntil);
  }

  // --- faults (faults.hpp) ---
  Status inject(const device::Fault& f) {
    namespace k = device::fault;
    if (f.bird != 0 && !unitAt(f.bird))
      return {Errc::InvalidArgument, "no unit at FBB address " + std::to_string(f.bird)};
    if (f.is(k::kLoseByte) || f.is(k::kGarbage) || f.is(k::kTruncate) || f.is(k::kFlip)) {
      recordFaults.push_back(f);
      return Status::ok();
    }
    if (f.is(kBirdError)) {
      const std::uint32_t raw = f.code.value_or(error::kSensorSaturated);
      const auto code = static_cast<std::uint8_t>(raw);
      if (raw == 0 || raw > 0xFF || !errorInfo(code))
        return {Errc::InvalidArgument, "error code must be 1..35 (§7)"};
      ++counters.faultsFired;
      Unit* u = f.bird != 0 ? unitAt(f.bird) : master();
      if (u) raise(*u, code);
      return Status::ok();
    }
    if (f.is(k::kSilence)) {
      ++counters.faultsFired;
      silentUntil = ex.now() + f.duration.value_or(1s);
      for (auto& p : ports) {
        p->queue.clear();
        p->txTimer.cancel();
      }
      silenceTimer.armAt(*silentUntil, [this] {
        silentUntil.reset();
        for (auto& p : ports) pump(*p);
      });
      return Status::ok();
    }
    if (f.is(k::kReset)) {
      ++counters.faultsFired;
      Unit* u = f.bird != 0 ? unitAt(f.bird) : master();
      if (!u) return Status::ok();
      endSilence();
      holdReset(*u);
      startBoot(*u);
      return Status::ok();
    }
    return device::unsupportedFault("the flock", f.kind, supportedFaults());
  }
};

// --- FlockDevice -----------------------------------------------------------------------

FlockDevice::FlockDevice(Executor& executor, FlockConfig config, SensorSource& sensors)
    : impl_(std::make_unique<Impl>(executor, std::move(config), sensors)) {
  Impl& s = *impl_;
  for (UnitConfig u : s.config.units) {
    bool illegal = false;
    if (u.dip) {
      const DipDecoded d = decodeDipSwitches(s.config.addressing, *u.dip);
      u.address = d.address;
      illegal = d.baud == 0;
    }
    auto unit = std::make_unique<Unit>(executor, u);
    unit->illegalBaud = illegal;
    s.units.push_back(std::move(unit));
  }
  std::sort(s.units.begin(), s.units.end(),
            [](const auto& a, const auto& b) { return a->address < b->address; });
  s.rateCount = s.config.powerUpRateCount;
  // Power on: every unit boots (§1.5); a port attached with RTS high puts
  // its unit back into reset.
  for (auto& u : s.units) s.startBoot(*u);
}

FlockDevice::~FlockDevice() {
  // The links may outlive the device: they must not call into it.
  for (auto& p : impl_->ports) {
    p->end->onReceive(nullptr);
    p->end->onModemControl(nullptr);
  }
}

Status FlockDevice::attach(link::DeviceEnd& end) {
  if (impl_->config.ports != PortLayout::OnePort) {
    return {Errc::InvalidArgument, "this flock has one port per bird: attach(address, end)"};
  }
  Impl& s = *impl_;
  if (s.units.empty()) return {Errc::InvalidArgument, "the flock has no units"};
  Unit* m = s.master();
  if (!m) return {Errc::InvalidArgument, "a one-port flock needs a master at FBB address 1"};
  return attach(m->address, end);
}

Status FlockDevice::attach(int fbbAddress, link::DeviceEnd& end) {
  Impl& s = *impl_;
  Unit* u = s.unitAt(fbbAddress);
  if (!u) return {Errc::InvalidArgument, "no unit at FBB address " + std::to_string(fbbAddress)};
  if (u->port >= 0)
    return {Errc::Busy, "unit " + std::to_string(fbbAddress) + " already has a port"};
  auto port = std::make_unique<Port>(s.ex, s.config.addressing);
  Port& p = *port;
  p.end = &end;
  p.owner = s.indexOf(*u);
  p.byteByByte = end.capabilities().modemLines && end.capabilities().kind == "sim";
  u->port = static_cast<int>(s.ports.size());
  s.ports.push_back(std::move(port));

  link::LineSettings line = s.config.line;
  if (u->config.dip) {
    const DipDecoded d = decodeDipSwitches(s.config.addressing, *u->config.dip);
    if (d.baud != 0) line.baud = d.baud;
  }
  end.setLineSettings(line);
  end.onReceive([&s, &p](std::span<const std::uint8_t> b, Instant) { s.onBytes(p, b); });
  end.onModemControl([&s, &p](link::ModemControl mc, Instant) { s.onModem(p, mc); });
  if (const auto mc = end.modemControl()) {
    // The host's lines as they are now; §11.1 RTS high holds the unit.
    if (mc->rts) {
      p.rtsHeld = true;
      s.holdReset(*u);
    }
    p.dtr = mc->dtr;
  }  // else: no modem lines (a pty): as if unconnected, RTS low and DTR high.
  s.setModemStatus(*u, u->up());
  return Status::ok();
}

Status FlockDevice::inject(const device::Fault& fault) { return impl_->inject(fault); }

DeviceStatus FlockDevice::status() const {
  Impl& s = *impl_;
  DeviceStatus out;
  for (const auto& u : s.units) {
    UnitStatus us;
    us.address = u->address;
    us.kind = u->config.kind;
    us.up = u->up();
    us.running = s.unitRunning(*u) && !s.sleeping && !s.fatal;
    us.format = u->format;
    us.errorCode = u->errors.empty() ? 0 : u->errors.front().first;
    us.recordsSent = u->recordsSent;
    for (const auto& p : s.ports) {
      if (p->stream && (p->stream->unit == s.indexOf(*u) || (p->stream->group && u->inFlock))) {
        us.streaming = true;
      }
    }
    out.units.push_back(us);
  }
  out.measurementRateHz = measurementRateHz(s.rateCount, s.config.crystalMHz);
  out.reportRateDivisor = s.divisor;
  out.groupMode = s.group;
  out.sleeping = s.sleeping;
  out.configured = s.flockRunning();
  out.lineSaturated = s.lineSaturated;
  out.counters = s.counters;
  return out;
}

const DeviceCounters& FlockDevice::counters() const {
  return impl_->counters;
}
const FlockConfig& FlockDevice::config() const {
  return impl_->config;
}

std::uint64_t FlockDevice::recordsSent(int fbbAddress) const {
  const Unit* u = impl_->unitAt(fbbAddress);
  return u ? u->recordsSent : 0;
}

}  // namespace director::fob::emu
