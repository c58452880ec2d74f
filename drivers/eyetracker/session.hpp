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

#include "core/executor.hpp"
#include "core/link/link.hpp"
#include "core/status.hpp"
#include "drivers/eyetracker/asl.hpp"
#include "drivers/eyetracker/iscan.hpp"
#include "drivers/eyetracker/sample.hpp"

namespace director::eye {

struct EyeSessionConfig {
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
  /// ASL: a frame-number step larger than this is a discontinuity (the
  /// tracker restarted, or a corrupt record slipped through), not a count
  /// of missed frames. One minute at 60 Hz.
  std::uint32_t maxFrameGap = 3600;
  IscanDecoderOptions iscan;
  AslDecoderOptions asl;
};

enum class EyeEventKind : std::uint8_t {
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
  HungUp,              ///< the link went down
};

[[nodiscard]] std::string_view eyeEventKindName(EyeEventKind kind);

struct EyeEvent {
  EyeEventKind kind = EyeEventKind::Started;
  Instant at{};
  std::string detail;
  std::uint64_t count = 0;
  Duration duration{};
};

struct EyeSessionCounters {
  DecoderCounters decoder;  ///< bytes received, records, resyncs, bytes discarded, ...
  std::uint64_t samples = 0;
  std::uint64_t lossOfTrackSamples = 0;
  std::uint64_t trackLosses = 0;  ///< TrackLost events
  std::uint64_t watchdogFires = 0;
  std::uint64_t startsSent = 0;
  std::uint64_t stopsSent = 0;
  std::uint64_t markersSent = 0;
  std::uint64_t framesMissed = 0;  ///< ASL
  std::uint64_t frameDiscontinuities = 0;
};

class EyeSession {
 public:
  using SampleHandler = std::function<void(const EyeSample&)>;
  using EventHandler = std::function<void(const EyeEvent&)>;

  /// Takes over `host`'s receive and hang-up handlers until destroyed.
  EyeSession(Executor& executor, link::HostEnd& host, EyeSessionConfig config = {});
  ~EyeSession();
  EyeSession(const EyeSession&) = delete;
  EyeSession& operator=(const EyeSession&) = delete;

  /// Checks a configuration without building a session.
  [[nodiscard]] static Status validate(const EyeSessionConfig& config);

  void onSample(SampleHandler handler) { sampleHandler_ = std::move(handler); }
  void onEvent(EventHandler handler) { eventHandler_ = std::move(handler); }

  /// Sets the host line, then (ISCAN) purges if configured and sends the
  /// start byte; arms the watchdog. Closed if the link is down.
  Status start();
  /// ISCAN: sends the stop byte. Disarms the watchdog. Bytes still on the
  /// line are decoded and delivered.
  Status stop();
  /// ISCAN: sends a sync marker 0..127 (§2.2, logged by the tracker as
  /// SerIn0). Unsupported for ASL.
  Status sendMarker(std::uint8_t value);

  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] bool locked() const;
  /// False between a TrackLost and the next TrackRegained.
  [[nodiscard]] bool tracking() const { return tracking_; }
  [[nodiscard]] std::optional<Instant> lastRecordAt() const { return lastRecordAt_; }
  [[nodiscard]] EyeSessionCounters counters() const;
  [[nodiscard]] const EyeSessionConfig& config() const { return config_; }
  [[nodiscard]] link::LineSettings lineSettings() const;

 private:
  void receive(bytes::ByteSpan bytes, Instant at);
  void deliver(EyeSample sample, Instant firstByte, Instant lastByte);
  void noteFrameNumber(std::uint16_t frame);
  void noteDecoderState(std::uint64_t locks, std::uint64_t resyncs);
  void armWatchdog(Instant deadline);
  void watchdogCheck();
  void emitEvent(EyeEventKind kind, std::string detail, std::uint64_t count = 0,
                 Duration duration = {});
  Status writeByte(std::uint8_t value);

  Executor& executor_;
  link::HostEnd& host_;
  EyeSessionConfig config_;
  IscanDecoder iscan_;
  AslDecoder asl_;
  std::vector<IscanFrame> iscanFrames_;
  std::vector<AslFrame> aslFrames_;
  SampleHandler sampleHandler_;
  EventHandler eventHandler_;
  Timer watchdog_;
  EyeSessionCounters counters_;
  bool started_ = false;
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
