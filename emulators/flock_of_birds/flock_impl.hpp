// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock's insides, shared by the files that each do
///        one job: unit state (unit_state.cpp), the measurement clock and
///        records (measurement.cpp), transmit queues and pacing
///        (transmit.cpp), command dispatch (dispatch.cpp), EXAMINE and
///        CHANGE (parameters.cpp). Internal to emulators/flock_of_birds/.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "emulators/flock_of_birds/faults.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"

namespace director::fob::emu {

/// §7 errors a unit queues for param 16 (ours: the manual gives no depth).
inline constexpr std::size_t kErrorQueueDepth = 8;
inline constexpr double kDeg = std::numbers::pi / 180.0;

/// Bytes waiting to leave one port, in order.
struct OutItem {
  bytes::Bytes data;
  std::size_t sent = 0;
  bool record = false;  ///< XOFF holds output at a record boundary (§1.4)
  Instant notBefore{};  ///< §2.2: replies through the FBB leave a little later
};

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
  /// Overruns and framing errors the port's UART has counted so far
  /// (link::EndCounters), so each new one raises §7 error 11 once.
  std::uint64_t uartErrorsSeen = 0;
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

  // --- lookups (unit_state.cpp) ---
  Unit* unitAt(int address);
  int indexOf(const Unit& u) const;
  bool standalone() const { return units.size() == 1 && units[0]->address == 0; }
  Unit* master() { return standalone() ? units[0].get() : unitAt(1); }
  /// Takes master-or-standalone commands (§2.3: RUN, SLEEP, params 6, 8...).
  static bool masterLike(const Unit& u) { return u.address <= 1; }
  bool flockRunning();
  bool unitRunning(const Unit& u);
  bool silent() const { return silentUntil.has_value(); }
  double fullScale(const Unit& u);


  // --- errors (§7, unit_state.cpp) ---
  void raise(Unit& u, std::uint8_t code, std::uint8_t extra = 0);


  // --- lifecycle (unit_state.cpp) ---
  void startBoot(Unit& u);
  void holdReset(Unit& u);
  void leaveFlock(Unit& u);
  void flockDown();
  void powerUp(Unit& u);
  void setModemStatus(Unit& u, bool flying);


  // --- measurement (§4.5, §6.3; measurement.cpp) ---
  void restartMeasurement(Instant first);
  BirdReading measure(Unit& u, Instant t);
  void onMeasurement(Instant t);
  void streamCycle(Port& p, Instant cycleAt);


  // --- records (measurement.cpp) ---
  RecordValues valuesFor(Unit& u);
  bytes::Bytes buildRecord(Unit& u, bool groupByte);
  void applyRecordFaults(int address, bytes::Bytes& rec);

  /// Returns the bytes queued.
  std::size_t emitRecord(Port& p, Unit& u, bool groupByte, Instant notBefore);
  std::size_t emitSet(Port& p, Instant notBefore);


  // --- output (transmit.cpp) ---
  void enqueue(Port& p, bytes::Bytes data, bool record, Instant notBefore);
  bool canTransmit(const Port& p);
  void pump(Port& p);
  void endStream(Port& p) { p.stream.reset(); }


  // --- input (transmit.cpp) ---
  void onBytes(Port& p, std::span<const std::uint8_t> data);
  void onModem(Port& p, link::ModemControl mc);
  void endSilence();


  // --- commands (§3, dispatch.cpp) ---
  void handle(Port& p, const CommandParser::Item& item);
  bool requireMaster(Unit& t);
  bool requireFbbMaster(Unit& t);
  bool requireGroupTarget(Unit& t);
  bool checkTarget(Unit& t, Target target);
  void dataRequest(Port& p, Unit& t, Instant notBefore);
  static Angles anglesFromWords(std::span<const std::uint8_t> d);
  static Angles anglesFromSinCos(std::span<const std::uint8_t> d);
  void execute(Port& p, Unit& t, const Command& c, Instant replyAt);


  // --- EXAMINE / CHANGE (§6, parameters.cpp) ---
  std::uint16_t statusWord(Unit& u, const Port& p);
  std::uint8_t systemStatusByte(Unit& u);
  bytes::Bytes autoConfigReply();
  /// The parameter exists on this flock's firmware (§6.2 notes).
  [[nodiscard]] bool hasParameter(const ParamInfo* info) const;
  void examine(Port& p, Unit& t, std::uint8_t number, Instant replyAt);
  void change(Unit& t, std::uint8_t number, std::span<const std::uint8_t> d);
  void autoConfigure(Unit& t, int n);


  // --- faults (faults.hpp; measurement.cpp) ---
  Status inject(const device::Fault& f);
};

}  // namespace director::fob::emu
