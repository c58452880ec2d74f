// SPDX-License-Identifier: MIT
/// @file
/// @brief The device model of a whole Flock of Birds: up to 14 (30, 126)
///        units by FBB address, optionally an extended-range controller,
///        on one RS-232 port through the master or on one port per bird.
///
/// Built on the driver's codec in the other direction: CommandParser reads
/// what the host sends, encodeRecord writes what the birds answer. Time
/// comes from the Executor; bytes go out through link::DeviceEnd, which
/// paces them at the DIP-switch baud. What each bird senses comes from a
/// SensorSource at the flock's measurement instants.
///
/// Choices where the spec is silent or UNCERTAIN are listed in
/// docs/flock_of_birds.md and marked at the code that makes them.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/random.hpp"
#include "drivers/flock_of_birds/codec.hpp"
#include "core/device/faults.hpp"
#include "emulators/flock_of_birds/sensor_source.hpp"

namespace director::fob::emu {

enum class UnitKind : std::uint8_t {
  Bird,  ///< a bird electronics unit (sensor, optional standard transmitter)
  Erc,   ///< an extended-range controller: no sensor, 1..4 ERTs
};

struct UnitConfig {
  int address = 1;  ///< FBB address; 0 = standalone
  UnitKind kind = UnitKind::Bird;
  bool sensor = true;        ///< Bird: a sensor is plugged in
  bool transmitter = false;  ///< Bird: a standard-range transmitter is plugged in
  int erts = 1;              ///< Erc: number of extended-range transmitters (1..4)
  /// DIP switches (§1.3); when set they decide the address and the port's
  /// baud, and an illegal baud setting raises error 18 at power-up.
  std::optional<DipSwitches> dip;
  std::uint16_t birdSerial = 1001;
  std::uint16_t sensorSerial = 2001;
  std::uint16_t transmitterSerial = 3001;
};

enum class PortLayout : std::uint8_t {
  OnePort,      ///< one RS-232 cable on the master (or the standalone unit)
  PortPerBird,  ///< every unit has its own RS-232 cable
};

struct FlockConfig {
  std::vector<UnitConfig> units;
  AddressingMode addressing = AddressingMode::Normal;
  /// The DIP-switch line settings of every port (8N1, §1.2). §1.3: the
  /// factory baud is UNCERTAIN; this is a configuration value.
  link::LineSettings line = link::serial8N1(115200);
  PortLayout ports = PortLayout::OnePort;
  /// §6.3: 40 MHz keeps params 2, 6 and 7 consistent with the manual's
  /// worked numbers (count 12125 = 100.0 Hz).
  std::uint32_t crystalMHz = 40;
  /// §1.5: "100 measurements/sec" at power-up (UNCERTAIN against p.116's
  /// 103; the defaults table wins, and the thesis rig ran at 100 Hz).
  std::uint16_t powerUpRateCount = 12125;
  std::uint8_t firmwareMajor = 3;  ///< param 1; an ERC reports major + 1 (§6.2 notes)
  std::uint8_t firmwareMinor = 67;
  QuaternionConvention quaternion = QuaternionConvention::MatrixQuaternion;  ///< §5.4
  /// §11.1: time from RTS release (or power) to accepting commands. 200 ms
  /// is below the shortest wait any driver studied allows (300 ms, §8).
  Duration bootTime = 200ms;
  /// After CHANGE 50 the flock ignores the host while it configures.
  /// §8 asks hosts to wait >= 600 ms (older manual: 300 ms); we are busy
  /// for 300 ms so that every driver studied works.
  Duration autoConfigBusy = 300ms;
  /// §2.2: a slave's reply through the master "may be delayed up to 2 ms".
  Duration fbbResponseDelay = 1ms;
  /// Position a data request to the ERC returns (§2.3: "a fixed position").
  std::array<double, 3> ercFixedPositionIn{};
  std::uint64_t seed = 1;  ///< for garbage-burst faults

  /// One standalone bird (address 0) with transmitter and sensor.
  [[nodiscard]] static FlockConfig standalone(std::uint32_t baud = 115200);
  /// `birds` birds at 1..N (bird 1 has the standard transmitter), or with
  /// `erc` an ERC with one ERT at address 1 and the birds at 2..N+1.
  [[nodiscard]] static FlockConfig flock(int birds, bool erc = false, std::uint32_t baud = 115200,
                                         PortLayout ports = PortLayout::OnePort);
};

/// What the device has done, for tests, the bench and `director emulate`.
struct DeviceCounters {
  std::uint64_t bytesReceived = 0;
  std::uint64_t commands = 0;
  std::uint64_t invalidCommands = 0;  ///< error 6 raised
  std::uint64_t errorsRaised = 0;     ///< any §7 code raised
  std::uint64_t bytesIgnored = 0;     ///< received while in reset, booting, configuring or hung
  std::uint64_t measurements = 0;     ///< measurement cycles computed
  std::uint64_t recordsSent = 0;      ///< records queued for the line (all birds)
  std::uint64_t replyBytesSent = 0;   ///< EXAMINE / BUTTON READ / METAL ERROR / SYNC bytes
  /// §4.5 (UNCERTAIN, our choice): a stream cycle whose record set would
  /// start while the previous set is still on the line is skipped whole.
  std::uint64_t cyclesSkippedLineBusy = 0;
  std::uint64_t cyclesSuppressed = 0;  ///< stream cycles not sent: XOFF, DTR low or silence
  std::uint64_t resets = 0;            ///< power-ups after RTS, FBB RESET or a reset fault
  std::uint64_t rtsResets =
      0;  ///< §1.1: power-ups because the host dropped RTS after holding it high
  std::uint64_t autoConfigs = 0;
  std::uint64_t faultsFired = 0;
};

/// One unit as the host could see it, for status displays.
struct UnitStatus {
  int address = 0;
  UnitKind kind = UnitKind::Bird;
  bool up = false;       ///< powered, out of reset, booted
  bool running = false;  ///< auto-configured (or standalone) and awake
  bool streaming = false;
  Format format = Format::PositionAngles;
  std::uint8_t errorCode = 0;  ///< param 10 view
  std::uint64_t recordsSent = 0;
};

struct DeviceStatus {
  std::vector<UnitStatus> units;
  double measurementRateHz = 0.0;
  int reportRateDivisor = 1;
  bool groupMode = false;
  bool sleeping = false;
  bool configured = false;  ///< flock auto-configured (always true once a standalone bird is up)
  /// Set when a stream cycle had to be skipped because the line could not
  /// carry the records (baud too low for formats x birds x rate, §4.5).
  bool lineSaturated = false;
  DeviceCounters counters;
};

class FlockDevice {
 public:
  /// Powers the flock on: every unit starts its boot sequence. `sensors`
  /// must outlive the device.
  FlockDevice(Executor& executor, FlockConfig config, SensorSource& sensors);
  ~FlockDevice();
  FlockDevice(const FlockDevice&) = delete;
  FlockDevice& operator=(const FlockDevice&) = delete;

  /// PortLayout::OnePort: the cable on the master (or the standalone unit).
  /// Attached ends must outlive the device.
  Status attach(link::DeviceEnd& end);
  /// PortLayout::PortPerBird: the cable of the unit at `fbbAddress`.
  Status attach(int fbbAddress, link::DeviceEnd& end);

  /// A device fault, now (emulators/flock_of_birds/faults.hpp lists the
  /// kinds and their defaults; `fault.at` is the caller's business, e.g.
  /// device::FaultSchedule). InvalidArgument for a kind the flock does not
  /// make, or a bad bird or error code.
  Status inject(const device::Fault& fault);

  [[nodiscard]] DeviceStatus status() const;
  [[nodiscard]] const DeviceCounters& counters() const;
  [[nodiscard]] const FlockConfig& config() const;
  /// Records the unit at `fbbAddress` has sent.
  [[nodiscard]] std::uint64_t recordsSent(int fbbAddress) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace director::fob::emu
