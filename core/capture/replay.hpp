// SPDX-License-Identifier: MIT
/// @file
/// @brief A device played back from a byte capture: what the device sent, on its original
///        timing, on any device end (SimWire, pty, TCP), so a driver can be regression-tested
///        against a capture of real hardware, as gpsd replays its logs (docs/capture-format.md §
///        Replay).
///
/// The capture is cut into turns: a turn is one run of host-to-device bytes (the trigger) and
/// the device-to-host bytes that followed it until the host spoke again; bytes the device sent
/// before the host ever spoke form turn 0, with no trigger. Each turn's bytes keep their
/// offsets from the end of the trigger (turn 0: from the capture's first event).
///
/// - Timed: every device-to-host byte leaves at its captured offset from start(), whatever
///   the host sends (a free-running device, or a host whose writes need no answer).
/// - Answer: turn 0 plays from start(); when the bytes the host sends end with the trigger of
///   the next turn (or of a later one: a host may skip a step), that turn's bytes play from
///   that instant, and what was left of the turn before is dropped (the host stopped a
///   stream). Host bytes that match no later trigger are answered with nothing and counted.
///
/// Bytes leave at the capture's instant minus their time on the line at the device end's
/// settings (the capture stamps a received run with its last byte's arrival), so on a SimWire
/// the host receives them when the capture says it did. Pure: time comes from the executor.
#pragma once

#include <cstdint>
#include <vector>

#include "core/capture/capture.hpp"
#include "core/executor.hpp"
#include "core/link/link.hpp"

namespace director::capture {

enum class ReplayMode : std::uint8_t { Timed, Answer };

struct ReplayCounters {
  std::uint64_t turnsPlayed = 0;     ///< turns whose bytes started (turn 0 included)
  std::uint64_t turnsSkipped = 0;    ///< turns passed over by a host that matched a later one
  std::uint64_t bytesSent = 0;       ///< device-to-host bytes written
  std::uint64_t bytesDropped = 0;    ///< bytes of a turn cut short by the host's next command
  std::uint64_t hostBytes = 0;       ///< bytes the host sent
  std::uint64_t hostUnmatched = 0;   ///< host bytes that matched no trigger when discarded
};

class CaptureReplay {
 public:
  struct Turn {
    bytes::Bytes trigger;  ///< empty for turn 0
    /// Bytes of the trigger's last write: the capture stamps a write when
    /// the host made it, a replay hears its last byte that many character
    /// times later.
    std::size_t lastWrite = 0;
    /// (offset from the trigger's end, bytes) in order.
    std::vector<std::pair<Duration, bytes::Bytes>> output;
  };

  /// `capture` must outlive nothing: its turns are copied. The end is not
  /// touched until start().
  CaptureReplay(Executor& executor, link::DeviceEnd& end, const Capture& capture, ReplayMode mode);
  ~CaptureReplay();
  CaptureReplay(const CaptureReplay&) = delete;
  CaptureReplay& operator=(const CaptureReplay&) = delete;

  /// Starts playing: turn 0 (Timed: everything) from now.
  void start();
  /// Called once when the last captured byte has been written (Timed), or
  /// when the last turn's bytes are out (Answer).
  void onFinished(std::function<void()> handler) { finished_ = std::move(handler); }

  [[nodiscard]] const std::vector<Turn>& turns() const { return turns_; }
  [[nodiscard]] const ReplayCounters& counters() const { return counters_; }
  [[nodiscard]] bool finished() const { return done_; }

  /// The turns of a capture (its Bytes events; line events are ignored).
  [[nodiscard]] static std::vector<Turn> turnsOf(const Capture& capture);

 private:
  void onHostBytes(std::span<const std::uint8_t> bytes, Instant at);
  void play(std::size_t turn, Instant anchor);
  void writeNext();
  void checkFinished();

  Executor& executor_;
  link::DeviceEnd& end_;
  ReplayMode mode_;
  std::vector<Turn> turns_;
  std::size_t nextTurn_ = 1;  ///< the next turn whose trigger the host may send
  // The turn being played and its next output.
  std::size_t playing_ = 0;
  std::size_t nextOutput_ = 0;
  Instant anchor_{};
  bytes::Bytes hostBuffer_;
  std::size_t longestTrigger_ = 0;
  Timer timer_;
  ReplayCounters counters_;
  std::function<void()> finished_;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace director::capture
