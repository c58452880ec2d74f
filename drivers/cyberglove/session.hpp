// SPDX-License-Identifier: MIT
/// @file
/// @brief The host-side CyberGlove session: a sans-I/O state machine that
///        opens, identifies and configures one glove on one port, then
///        streams or polls it, and recovers on its own.
///
/// It runs on an `Executor` and talks to a `link::HostEnd`; it never reads a
/// clock or touches the OS, so the same object runs in virtual time over
/// SimWire and in real time over a serial port or pty. Two gloves means two
/// sessions, each on its own port (the thesis rig).
///
/// Procedure (spec §10; the plan is init_plan.cpp, a device::StepProgram):
/// Ctrl-C and drain; optionally Ctrl-R and wait for `12 0D 0A 00`; `?G`
/// must be 3; read `?S`, `?K`, `?R` (and `?V`, `?i`); set M, N, U, D, F, T
/// explicitly, checking each `X 00`; then `S` (stream) or `G` on a host
/// timer (poll). A watchdog re-initialises when records stop; failed
/// attempts are retried.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/device/step_program.hpp"
#include "core/device/stream_loss.hpp"
#include "core/device/vocabulary.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/timing.hpp"
#include "drivers/cyberglove/codec.hpp"

namespace director::glove {

enum class SessionMode : std::uint8_t { Stream, Poll };

struct SessionConfig {
  std::string name = "glove";  ///< for events and logs, e.g. "glove-left"
  /// When set, a glove reporting the other hand (`?R`) is refused: the two
  /// ports are probably swapped and every sample would go to the wrong hand.
  std::optional<Hand> expectedHand;
  link::LineSettings line = link::serial8N1(115200);  ///< §1: 8N1; 115200 for late CGIUs
  SessionMode mode = SessionMode::Stream;
  /// Records per second: in stream mode it becomes `T` (§6.1, nearest
  /// words: 85 Hz → T 1355 1 = 85.018 Hz); in poll mode the host polls at it.
  /// 85 Hz is the thesis rig's glove rate.
  double rateHz = 85.0;
  bool timestamp = true;   ///< `D`: 5-byte device timestamp in records (§4.3)
  bool statusByte = true;  ///< `U`: status byte (plugged, switch, light) in records (§4.4)
  bool filter = true;      ///< `F`: the CGIU's digital filter (power-up default on, §3.2)
  /// `M`: the sensors wanted (ANDed with the hardware mask `?K`); default all.
  std::optional<std::uint32_t> sensorMask;
  /// `N`: values per record; default the number of sensors in the mask.
  std::optional<std::uint8_t> valuesPerRecord;
  /// Send the period as ASCII `t w1 w2\r` (§6.1: avoids the byte-order
  /// question; SHADOW and TOON do this) instead of binary big-endian `T`.
  bool asciiPeriod = false;
  bool resetOnStart = false;  ///< §10 step 3: Ctrl-R first (not fatal if unanswered)
  bool queryVersion = true;   ///< `?V` and `?i` (optional; failure is not fatal)

  Duration drainTime = 250ms;      ///< §10 step 2: wait after Ctrl-C, then drain
  Duration replyTimeout = 200ms;   ///< per command (VT 0.1 s inter-byte, ASR 1 s)
  Duration textReplyTimeout = 1s;  ///< `?i` needs longer (§9.9)
  Duration resetTimeout = 3s;      ///< §2.1: the reply comes ~1.75 s after Ctrl-R
  /// No record for this long while streaming → re-initialise. Zero picks
  /// max(250 ms, 8 periods).
  Duration watchdog = Duration::zero();
  Duration retryDelay = 500ms;       ///< between failed initialisation attempts
  int pollTimeoutsBeforeReinit = 3;  ///< consecutive unanswered polls
};

enum class SessionState : std::uint8_t {
  Idle,             ///< not started
  Draining,         ///< Ctrl-C sent, waiting, then dropping what arrives
  Resetting,        ///< Ctrl-R sent, waiting for `12 0D 0A 00`
  Identifying,      ///< `?G`, `?S`, `?K`, `?R`, `?V`, `?i`
  WaitingForGlove,  ///< `?G` ≠ 3: glove unplugged; asking again every retryDelay
  Configuring,      ///< M, N, U, D, F, T
  Streaming,
  Polling,
  Stopping,  ///< Ctrl-C sent after streaming; waiting for `03 00`
  Ready,     ///< configured, not sampling (after stop())
  Retrying,  ///< an attempt failed; next one after retryDelay
  Failed,    ///< refused (wrong hand); start() tries again
};

[[nodiscard]] std::string_view sessionStateName(SessionState s);

/// What the glove said about itself (§3.5).
struct GloveInfo {
  std::uint8_t sensors = 0;                      ///< `?S`: 18 or 22
  std::uint32_t hardwareMask = 0;                ///< `?K`
  Hand hand = Hand::Right;                       ///< `?R`
  std::optional<std::uint16_t> firmwareVersion;  ///< `?V` word 1
  std::optional<std::uint16_t> formatVersion;    ///< `?V` word 2
  std::string infoText;                          ///< `?i`
};

/// How the session set the glove up.
struct GloveSetup {
  std::uint32_t sensorMask = 0;  ///< M ∩ K: the sensors records carry (first N of them)
  RecordFormat format;           ///< N, D, U
  SamplePeriod period;           ///< T
  bool filter = true;
};

/// One glove sample.
struct Sample {
  Hand hand = Hand::Right;
  std::uint64_t sequence = 0;  ///< counts samples of this session from 0
  RecordKind kind = RecordKind::Stream;
  std::uint8_t count = 0;
  /// Raw sensor bytes in glove (record) order: ascending bits of `mask`
  /// (§5.1 / §5.2). Only the first `count` are meaningful.
  std::array<std::uint8_t, kMaskBits> raw{};
  std::uint32_t mask = 0;
  std::optional<std::uint32_t> deviceTicks;  ///< §4.3 counter as sent (wraps at 2^32)
  std::optional<Duration> deviceTime;        ///< the counter unwrapped since the session began
  std::optional<GloveStatus> status;         ///< §4.4, when the status byte is on
  ErrorSet errors;                           ///< §4.5 tail: eg, es, ey
  SampleTiming timing;

  [[nodiscard]] std::span<const std::uint8_t> values() const { return {raw.data(), count}; }
  /// The value of one sensor, if this record carries it.
  [[nodiscard]] std::optional<std::uint8_t> value(Sensor s) const;
  /// False when the record says the glove is unplugged (`e g` or status bit 0).
  [[nodiscard]] bool plugged() const {
    return !errors.has(ErrorCode::GloveNotPlugged) && (!status || status->plugged);
  }
};

/// What the session reports (device::Event::code); kinds and severities
/// are decided once, in eventSpec()'s table.
enum class EventCode : std::uint16_t {
  StateChanged,
  Identified,  ///< ?G/?S/?K/?R answered; the text has the summary
  Configured,
  RateAboveAchievable,  ///< §6.2 model: the glove will flag records with es
  GloveUnplugged,       ///< ?G ≠ 3, `e g` in records, or status bit 0 (edge)
  GlovePlugged,         ///< back (edge)
  SamplingTooFast,      ///< `e s` in records (edge)
  SamplingOk,           ///< `e s` gone (edge)
  SyncTooFast,          ///< `e y` in records (edge)
  ReplyTimeout,         ///< a command went unanswered
  CommandRejected,      ///< a set command came back with `e c`
  StopUnacknowledged,   ///< no `03 00` after Ctrl-C (§10 step 8 expects it)
  ResetDone,            ///< `12 0D 0A 00` arrived
  ResetUnanswered,      ///< no reply to Ctrl-R (not fatal, §10 step 3)
  DeviceReset,          ///< an unsolicited `12 0D 0A 00`: the CGIU restarted by itself
  WatchdogExpired,
  Reinitialising,
  HandMismatch,
  AttemptFailed,  ///< an initialisation attempt failed; the text says why
  LinkHungUp,     ///< the port went away; the session is Idle until started again
  Reconnected,    ///< started again on a port that had gone away and come back
};
[[nodiscard]] const device::EventSpec& eventSpec(EventCode code);
[[nodiscard]] inline bool is(const device::Event& e, EventCode code) {
  return e.code == static_cast<std::uint16_t>(code);
}

/// The shared counters and what only the glove session counts.
struct ProtocolCounters : device::Counters {
  std::uint64_t samplesWithErrors = 0;  ///< carried eg / es / ey
  std::uint64_t attempts = 0;           ///< initialisation attempts begun
  std::uint64_t attemptsFailed = 0;
  std::uint64_t replyTimeouts = 0;
  std::uint64_t pollsSent = 0;
  std::uint64_t pollTimeouts = 0;
  std::uint64_t pollsSkipped = 0;  ///< a poll tick found the previous poll unanswered
  std::uint64_t bytesDrained = 0;  ///< dropped on purpose while draining
  std::uint64_t deviceResets = 0;  ///< unsolicited reset banners
};

/// A step of the glove's plan: its replies are the codec's.
using GloveStep = device::Step<Reply>;

class Session final : public device::Session {
 public:
  using SampleHandler = std::function<void(const Sample&)>;

  Session(Executor& executor, link::HostEnd& host, SessionConfig config);
  ~Session() override;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void onSample(SampleHandler h) { sampleHandler_ = std::move(h); }
  void onEvent(EventHandler h) override { eventHandler_ = std::move(h); }

  /// Sets the host line, then initialises and enters the configured mode.
  /// From Ready it only restarts sampling. A line the link refuses is an
  /// event (AttemptFailed), not an error: the attempt goes on.
  Status start() override;
  /// Stops streaming or polling (Ctrl-C, waits for `03 00`), then Ready.
  Status stop() override;
  /// Ctrl-C, Ctrl-R, waits for the restart (§2.1), re-identifies,
  /// reconfigures and resumes the mode that was running (or Ready).
  void reset();

  [[nodiscard]] device::State state() const override;
  [[nodiscard]] std::string_view stateText() const override { return sessionStateName(state_); }
  [[nodiscard]] device::Counters counters() const override { return protocolCounters(); }
  [[nodiscard]] SessionState protocolState() const { return state_; }
  [[nodiscard]] ProtocolCounters protocolCounters() const;
  [[nodiscard]] const GloveInfo& info() const { return info_; }
  [[nodiscard]] const GloveSetup& setup() const { return setup_; }
  [[nodiscard]] const SessionConfig& config() const { return config_; }
  [[nodiscard]] const DecoderCounters& decoderCounters() const { return decoder_.counters(); }
  /// The watchdog in force (config or derived from the rate).
  [[nodiscard]] Duration watchdogTimeout() const;
  /// Is the glove plugged in, as last reported?
  [[nodiscard]] bool gloveUnplugged() const { return unplugged_; }

 private:
  enum class Target : std::uint8_t { Ready, Stream, Poll };

  void setState(SessionState s);
  void emit(EventCode code, std::string text = {});
  void receive(std::span<const std::uint8_t> data, Instant at);
  void handleRecord(const RecordEvent& ev);
  void handleReply(const Reply& reply);

  // The plan (init_plan.cpp).
  void beginAttempt(bool withReset);
  GloveStep exchangeStep(Bytes bytes, Expectation expect, Duration timeout, std::string what,
                         SessionState state);
  GloveStep queryStep(std::uint8_t letter, std::size_t payload, std::string what,
                      std::function<bool(const Reply&)> onPayload);
  GloveStep gloveOkStep();
  GloveStep setStep(Bytes bytes, std::string what);
  std::vector<GloveStep> identifyPlan();
  bool configurePlan(std::vector<GloveStep>& plan);

  void dispatch();
  [[nodiscard]] Duration pollReplyTimeout() const;
  void attemptFailed(const std::string& why);
  void enterTarget();
  void reinitialise(const std::string& why);
  void armWatchdog();
  void pollTick();
  void pollTimedOut();
  void noteErrors(const ErrorSet& errors, std::optional<GloveStatus> status);
  std::optional<Instant> mapDeviceTime(std::uint32_t ticks, Instant lastByte,
                                       std::size_t recordBytes, Duration* deviceTime);

  Executor& executor_;
  link::HostEnd& host_;
  SessionConfig config_;
  HostDecoder decoder_;
  std::vector<DecoderEvent> events_;
  SampleHandler sampleHandler_;
  EventHandler eventHandler_;

  SessionState state_ = SessionState::Idle;
  Target target_ = Target::Stream;
  GloveInfo info_;
  GloveSetup setup_;
  bool configured_ = false;
  bool recovering_ = false;  ///< initialising again after a fault (state(): Recovering)
  bool unplugged_ = false;
  bool tooFast_ = false;
  bool syncTooFast_ = false;

  device::StepProgram<Reply> program_;
  Timer stepTimer_;  ///< the wait for `03 00` after stop()
  Timer watchdog_;
  Timer retryTimer_;
  PeriodicTimer pollTicker_;
  Timer pollTimeout_;
  bool pollOutstanding_ = false;
  int pollMisses_ = 0;

  // §4.3 device clock → host instants: unwrapped ticks and a windowed
  // minimum of (arrival − wire time − device time).
  std::optional<std::uint32_t> lastTicks_;
  std::int64_t unwrappedTicks_ = 0;
  std::deque<std::pair<std::uint64_t, Duration>> offsetWindow_;

  ProtocolCounters counters_;
  device::LinkLoss linkLoss_;
  device::StreamLossMeter loss_;  ///< streaming: records lost by time
  std::uint64_t sequence_ = 0;
};

}  // namespace director::glove
