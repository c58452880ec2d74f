// SPDX-License-Identifier: MIT
/// @file
/// @brief The host-side Flock of Birds session: reset, initialisation per
///        configuration, stream and point modes, resynchronisation, error
///        reports and a watchdog. Sans-I/O: it talks to link::HostEnd and
///        takes time from an Executor, so it runs the same over SimWire in
///        virtual time and over a serial port or pty in real time.
///
/// Every sequence it sends (reset, identify, configure, start, pause,
/// resume) is a plan: a list of steps (write a command, wait, set RTS,
/// examine a parameter, drain) that a device::StepProgram runs one after
/// the other (core/device/step_program.hpp, the glove session's too). The
/// plans are init_plans.cpp, as docs/flock_of_birds.md "Init sequences"
/// lists them.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/device/vocabulary.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "drivers/flock_of_birds/sample.hpp"

namespace director::fob {

enum class Configuration : std::uint8_t {
  Standalone,       ///< one bird at FBB address 0 with its own transmitter
  FlockOnePort,     ///< N birds (+ ERC) on one RS-232 cable through the master, group mode
  FlockPortPerBird  ///< N birds (+ ERC), one RS-232 cable per unit
};
[[nodiscard]] std::string_view configurationName(Configuration c);

enum class DataMode : std::uint8_t { Stream, Point };

/// The waits of §8, all configurable. Defaults follow the majority of
/// drivers studied; in virtual time they cost nothing.
struct SessionTimings {
  Duration rtsPulse = 1s;             ///< §8: RTS high for 1 s (VRPN, VR Juggler, IGSTK)
  Duration afterReset = 1s;           ///< §8: 1 s after RTS drops (VR Juggler, VESS)
  Duration beforeAutoConfig = 600ms;  ///< §8: >= 600 ms (manual Rev B p.130)
  Duration afterAutoConfig = 600ms;   ///< §8: >= 600 ms
  Duration afterFbbReset = 600ms;     ///< §8: IGSTK
  Duration streamStopDrain = 20ms;    ///< §3: read and discard >= 10 ms after STREAM STOP
  Duration replyTimeout =
      500ms;  ///< §8: EXAMINE replies come "immediately"; drivers allow 100-500 ms
  Duration diagnoseTimeout = 100ms;  ///< reading the error of a silent bird before resetting it
  Duration pointTimeout = 100ms;     ///< a POINT request whose records do not all come in time
  Duration retryDelay = 1s;          ///< after a failed initialisation
};

struct SessionConfig {
  Configuration configuration = Configuration::Standalone;
  int birds = 1;     ///< sensor birds
  bool erc = false;  ///< an extended-range controller at FBB address 1 (birds at 2..N+1)
  int ercTransmitter = 0;
  AddressingMode addressing = AddressingMode::Normal;
  Format format = Format::PositionAngles;
  std::map<int, Format> formatByAddress;  ///< per-bird overrides (§4.4: formats may differ)
  Hemisphere hemisphere = Hemisphere::Forward;
  DataMode mode = DataMode::Stream;
  int reportRate = 1;  ///< stream: 1 (Q), 2 (R), 8 (S), 32 (T) or any 1..127 (param 29)
  std::optional<double> measurementRateHz;  ///< CHANGE 7 at start (the thesis rig: 100 Hz)
  bool positionScale72 = false;             ///< param 3 (not with an ERC)
  bool buttonMode = false;
  bool metal = false;
  QuaternionConvention quaternionConvention = QuaternionConvention::MatrixQuaternion;
  /// No complete record from some bird for this long while running: reset
  /// and initialise again.
  Duration watchdogTimeout = 250ms;
  /// Point mode: one request per interval; the next only after the last
  /// record of the previous one (§9 pitfall 3).
  Duration pointInterval = 10ms;
  /// If set, errors are read (and reported) this often while running.
  std::optional<Duration> errorCheckInterval;
  link::LineSettings line = link::serial8N1(115200);
  SessionTimings timings;
  int maxErrorReads = 16;  ///< draining param 16 (§7) stops after this many codes
};

/// Problems with a configuration, before anything is sent.
[[nodiscard]] Status validate(const SessionConfig& config, std::size_t ports);

/// The session's own states; state() gives the shared device::State.
enum class SessionState : std::uint8_t {
  Idle,           ///< not started
  Starting,       ///< reset and initialisation in progress
  Running,        ///< samples flowing
  Reconfiguring,  ///< paused for a request (rate, hemisphere, error check), then resumes
  Recovering,     ///< after a watchdog or a failed step: reset and initialise again
  Stopped,        ///< stop() was called
  Failed,         ///< the link closed
};
[[nodiscard]] std::string_view sessionStateName(SessionState s);

/// What the session reports (device::Event::code); kinds and severities
/// are decided once, in eventSpec()'s table.
enum class EventCode : std::uint16_t {
  State,         ///< the state changed (text: the new state)
  Identified,    ///< model, firmware, crystal, addressing of the master
  Reset,         ///< which reset path was taken and why
  DeviceError,   ///< a §7 error the flock reported (unit: the bird; count: the §7 code)
  RateMeasured,  ///< the measurement rate read from params 2 and 6
  Watchdog,      ///< no complete record in time
  Recovered,     ///< running again after a watchdog, with the time it took
  StepFailed,    ///< a step failed (no reply, bad reply); the session retries
  Warning,       ///< something odd that does not stop the session
  LinkHungUp,    ///< a port went away; the session is Failed until started again
  Reconnected,   ///< started again on ports that had gone away and come back
};
[[nodiscard]] const device::EventSpec& eventSpec(EventCode code);
[[nodiscard]] inline bool is(const device::Event& e, EventCode code) {
  return e.code == static_cast<std::uint16_t>(code);
}

struct BirdCounters {
  int address = 0;
  std::uint64_t records = 0;
  /// Records the bird should have sent but the host did not get, estimated
  /// from stream gaps (device::StreamLossMeter) and unanswered POINT requests.
  std::uint64_t recordsLost = 0;
  std::optional<Instant> lastRecord;
};

/// The shared counters (all birds) and what only the Flock session counts.
struct ProtocolCounters : device::Counters {
  std::uint64_t truncatedRecords = 0;
  std::uint64_t badTrailers = 0;
  std::uint64_t recordsIgnored = 0;   ///< arrived while draining or not running
  std::uint64_t initialisations = 0;  ///< completed (first start included)
  std::uint64_t stepFailures = 0;
  std::uint64_t hardwareResets = 0;
  std::uint64_t softwareResets = 0;
  std::uint64_t deviceErrors = 0;  ///< non-zero §7 codes read
  std::uint64_t pointRequests = 0;
  std::uint64_t pointTimeouts = 0;
};

/// What the session learned from the flock at its last initialisation.
struct FlockInfo {
  std::string model;  ///< param 15, trailing spaces removed
  int firmwareMajor = 0;
  int firmwareMinor = 0;
  std::uint32_t crystalMHz = 0;
  std::uint16_t rateCount = 0;  ///< param 6
  double measurementRateHz = 0.0;
  Duration recordPeriod{};                 ///< measurement period x report rate
  std::vector<std::uint8_t> systemStatus;  ///< param 36 after auto-configuration
};

class Session final : public device::Session {
 public:
  using SampleHandler = std::function<void(const Sample&)>;

  /// Standalone or a one-port flock. The ports must outlive the session.
  Session(Executor& executor, link::HostEnd& port, SessionConfig config);
  /// One port per unit, in address order (the ERC's first when there is one).
  Session(Executor& executor, std::vector<link::HostEnd*> ports, SessionConfig config);
  ~Session() override;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void onSample(SampleHandler handler);
  void onEvent(EventHandler handler) override;

  /// Resets the flock, initialises it for the configuration and starts the
  /// data mode. Returns an error only for a configuration the ports cannot
  /// carry; device problems are events, and the session keeps retrying.
  Status start() override;
  /// Stops streaming or polling and puts the flock to sleep (`?` then `G`).
  Status stop() override;
  /// Resets and initialises again now (as the watchdog does).
  void restart(std::string reason);

  /// Requests while running pause the data, do their work, and resume;
  /// made earlier, they run once the session is running.
  void checkErrors();
  void setReportRate(int divisor);
  void setHemisphere(Hemisphere hemisphere);
  void setMeasurementRate(double hz);
  void queryMeasurementRate();

  [[nodiscard]] device::State state() const override;
  [[nodiscard]] std::string_view stateText() const override;
  [[nodiscard]] device::Counters counters() const override;
  [[nodiscard]] SessionState protocolState() const;
  [[nodiscard]] ProtocolCounters protocolCounters() const;
  [[nodiscard]] const SessionConfig& config() const;
  [[nodiscard]] std::vector<BirdCounters> birdCounters() const;
  [[nodiscard]] const FlockInfo& info() const;
  /// FBB addresses of the sensor birds, ascending.
  [[nodiscard]] std::vector<int> sensorAddresses() const;
  /// Position full scale for this configuration (§5.1).
  [[nodiscard]] double positionFullScaleIn() const;

  /// The longest a watchdog recovery takes with these settings, from the
  /// last good record to the first record after re-initialisation, when
  /// the device answers (docs/flock_of_birds.md, "Recovery bounds").
  [[nodiscard]] Duration recoveryBound() const;
  /// The longest a corrupted record stream takes to resynchronise: the
  /// damaged record and the next one of that bird.
  [[nodiscard]] Duration resyncBound() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace director::fob
