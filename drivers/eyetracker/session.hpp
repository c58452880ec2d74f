// SPDX-License-Identifier: MIT
/// @file
/// @brief The host side of an eye tracker: a sans-I/O session on an
///        Executor and a link::HostEnd.
///
/// It sets the line, starts and stops the tracker's output (ISCAN, §2.5),
/// sends sync markers, decodes the stream with resynchronisation (§2.7,
/// §3.5), turns records into EyeSamples with timing, and watches the
/// stream: loss of track (§2.6), lock lost and regained, ASL frame-number
/// gaps (§6 pitfall 13), a wrong channel layout (§6 pitfall 2), and a
/// watchdog that re-sends start when no record came for a while.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/device/stream_loss.hpp"
#include "core/device/vocabulary.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/status.hpp"
#include "drivers/eyetracker/asl.hpp"
#include "drivers/eyetracker/iscan.hpp"
#include "drivers/eyetracker/sample.hpp"

namespace director::eye {

struct SessionConfig {
  EyeProtocol protocol = EyeProtocol::Iscan;
  /// ISCAN: the channels the tracker is set to send (DQW parameter banks;
  /// no serial command selects them, §2.5), in channel order.
  IscanLayout layout;
  /// ISCAN start/stop bytes (§2.5, §6 pitfall 1).
  IscanCommandBytes commands = kIscanCommandsDqw;
  /// The host UART; nullopt = the protocol default (defaultLineSettings).
  std::optional<link::LineSettings> line;
  /// No record for this long while started -> the watchdog fires: it
  /// re-sends start (ISCAN; ASL has no commands, §3.1, so it only reports)
  /// and fires again after each further timeout. Zero disables it.
  Duration watchdogTimeout = 500ms;
  /// §6 pitfall 9 (PTB): before starting, send stop and purge what the
  /// host has buffered, so stale bytes from an earlier run do not come
  /// first. ISCAN only.
  bool purgeBeforeStart = true;
  /// The tracker's field rate, when known (the rig file says it): ISCAN
  /// records carry no frame number, so records lost are estimated by time
  /// on this grid (device::StreamLossMeter); nullopt counts none.
  std::optional<double> rateHz;
  /// ASL: a frame-number step larger than this is a discontinuity (the
  /// tracker restarted, or a corrupt record slipped through), not a count
  /// of missed frames. One minute at 60 Hz.
  std::uint32_t maxFrameGap = 3600;
  IscanDecoderOptions iscan;
  AslDecoderOptions asl;
};

/// What the session reports (device::Event::code); kinds and severities
/// are decided once, in eventSpec()'s table.
enum class EventCode : std::uint16_t {
  Started,             ///< start() sent the start command (ISCAN) / began listening (ASL)
  Stopped,             ///< stop()
  Locked,              ///< the decoder found the framing (first time or after a resync)
  LockLost,            ///< a header was not where the framing said; hunting again
  TrackLost,           ///< the first loss-of-track sample after tracked ones (or at start)
  TrackRegained,       ///< the first tracked sample after a loss; `duration` = loss length
  WatchdogFired,       ///< no record for watchdogTimeout; `count` = fires so far
  FramesMissed,        ///< ASL frame numbers skipped `count` frames
  FrameDiscontinuity,  ///< ASL frame number jumped by more than maxFrameGap
  LayoutMismatch,      ///< ISCAN headers recur at a spacing that is not the layout's
  LinkWarning,         ///< the link refused something the session could do without
  HungUp,              ///< the link went down; the session waits to be started again
  Reconnected,         ///< started again on a link that had gone away and come back
};
[[nodiscard]] const device::EventSpec& eventSpec(EventCode code);
[[nodiscard]] inline bool is(const device::Event& e, EventCode code) {
  return e.code == static_cast<std::uint16_t>(code);
}

/// The shared counters and what only the eye-tracker session counts.
struct ProtocolCounters : device::Counters {
  DecoderCounters decoder;  ///< bytes fed, records, resyncs, bytes discarded, ...
  std::uint64_t lossOfTrackSamples = 0;
  std::uint64_t trackLosses = 0;  ///< TrackLost events
  std::uint64_t startsSent = 0;
  std::uint64_t stopsSent = 0;
  std::uint64_t markersSent = 0;
  std::uint64_t framesMissed = 0;  ///< ASL
  std::uint64_t frameDiscontinuities = 0;
};

class Session final : public device::Session {
 public:
  using SampleHandler = std::function<void(const EyeSample&)>;

  /// Takes over `host`'s receive and hang-up handlers until destroyed.
  Session(Executor& executor, link::HostEnd& host, SessionConfig config = {});
  ~Session() override;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Checks a configuration without building a session.
  [[nodiscard]] static Status validate(const SessionConfig& config);

  void onSample(SampleHandler handler) { sampleHandler_ = std::move(handler); }
  void onEvent(EventHandler handler) override { eventHandler_ = std::move(handler); }

  /// Sets the host line, then (ISCAN) purges if configured and sends the
  /// start byte; arms the watchdog. Closed if the link is down.
  Status start() override;
  /// ISCAN: sends the stop byte. Disarms the watchdog. Bytes still on the
  /// line are decoded and delivered.
  Status stop() override;
  /// ISCAN: sends a sync marker 0..127 (§2.2, logged by the tracker as
  /// SerIn0). Unsupported for ASL.
  Status sendMarker(std::uint8_t value);

  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] bool locked() const;
  /// False between a TrackLost and the next TrackRegained.
  [[nodiscard]] bool tracking() const { return tracking_; }
  [[nodiscard]] std::optional<Instant> lastRecordAt() const { return lastRecordAt_; }
  /// Idle before start(), Starting until the decoder locks, Running while
  /// locked, Recovering while hunting after a lost lock, Stopped, Failed
  /// once the link hung up.
  [[nodiscard]] device::State state() const override;
  /// "streaming" (locked), "hunting" (started, no lock) or "stopped".
  [[nodiscard]] std::string_view stateText() const override;
  [[nodiscard]] device::Counters counters() const override { return protocolCounters(); }
  [[nodiscard]] ProtocolCounters protocolCounters() const;
  [[nodiscard]] const SessionConfig& config() const { return config_; }
  [[nodiscard]] link::LineSettings lineSettings() const;

 private:
  void receive(bytes::ByteSpan bytes, Instant at);
  void deliver(EyeSample sample, Instant firstByte, Instant lastByte);
  void noteFrameNumber(std::uint16_t frame);
  void noteDecoderState(std::uint64_t locks, std::uint64_t resyncs);
  void armWatchdog(Instant deadline);
  void watchdogCheck();
  void emitEvent(EventCode code, std::string text, std::uint64_t count = 0,
                 Duration duration = {});
  Status writeByte(std::uint8_t value);

  Executor& executor_;
  link::HostEnd& host_;
  SessionConfig config_;
  IscanDecoder iscan_;
  AslDecoder asl_;
  std::vector<IscanFrame> iscanFrames_;
  std::vector<AslFrame> aslFrames_;
  SampleHandler sampleHandler_;
  EventHandler eventHandler_;
  Timer watchdog_;
  ProtocolCounters counters_;
  device::LinkLoss linkLoss_;
  device::StreamLossMeter loss_;  ///< ISCAN with a known rate: records lost by time
  bool started_ = false;
  bool hungUp_ = false;
  bool tracking_ = true;
  bool anySample_ = false;
  std::optional<Instant> trackLostAt_;
  std::optional<Instant> lastRecordAt_;
  Instant startedAt_{};
  std::optional<std::uint16_t> lastFrame_;
  std::uint64_t seenLocks_ = 0;
  std::uint64_t seenResyncs_ = 0;
  std::optional<std::size_t> reportedChannelCount_;
};

}  // namespace director::eye
