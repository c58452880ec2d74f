// SPDX-License-Identifier: MIT
/// @file
/// @brief The words every driver session reports in: one coarse state, one
///        counters struct and one event type with the same meaning for every
///        device, and one start/stop contract.
///
/// Each driver keeps its protocol detail (the glove's twelve states, the
/// flock's step failures, the eye's lock events) behind this vocabulary:
/// its own state has a name (`Session::stateText()`), its own counters
/// stay with its own type, and its own event codes live in one table per
/// driver (`EventSpec`) that also decides, once, each event's kind and
/// severity. The device layer, the scenario runner, `director serve` and
/// `director <device> read` read only this vocabulary
/// (docs/conventions.md § Adding a device).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "core/time.hpp"

namespace director::device {

/// What a session is doing, in the same words for every device.
enum class State : std::uint8_t {
  Idle,        ///< not started
  Starting,    ///< opening, resetting, identifying, configuring
  Running,     ///< records flowing (streaming or polled)
  Recovering,  ///< after a watchdog, a failed step or a device restart: initialising again
  Stopped,     ///< stop() was called (the device is quiet and configured)
  Failed,      ///< the link went away or the device was refused; start() tries again
};
[[nodiscard]] std::string_view stateName(State s);

/// How much a user should care, decided once per event code by the driver
/// that reports it; loggers map it to their levels.
enum class Severity : std::uint8_t {
  Debug,    ///< state changes and chatter
  Info,     ///< normal progress: identified, configured, recovered, locked
  Warning,  ///< something went wrong and the session copes (watchdog, lost lock, unplugged)
  Error,    ///< something the session cannot fix alone (device error, refused device)
};
[[nodiscard]] std::string_view severityName(Severity s);

/// What happened, in the categories every consumer acts on.
enum class EventKind : std::uint8_t {
  State,     ///< the session's state changed (text: the driver's state name)
  Info,      ///< identification, measured rate, lock acquired, track regained, ...
  Reset,     ///< the driver reset or re-initialises the device, or the device restarted
  Watchdog,  ///< no record in time
  Error,     ///< the device reported an error, or a step or attempt failed
  Warning,   ///< something odd that does not stop the device
  Stale,     ///< (device layer) the device's parts went stale
  Fresh,     ///< (device layer) data again after Stale, or the first data
  /// The link went away (an adapter unplugged, a connection dropped): the
  /// session keeps its configuration and counters and waits to be started
  /// again once the link is back (rig/live reopens it).
  Disconnected,
  /// Started again on a link that had gone away: the ordinary
  /// initialisation follows; counted in Counters::reconnections.
  Reconnected,
};
[[nodiscard]] std::string_view eventKindName(EventKind k);

/// One row of a driver's event table: its own code and name, and the kind
/// and severity every consumer sees. Each driver has exactly one such
/// table, indexed by its event-code enum.
struct EventSpec {
  std::uint16_t code = 0;
  std::string_view name;  ///< "glove-unplugged", "watchdog", "lock-lost"
  EventKind kind = EventKind::Info;
  Severity severity = Severity::Info;
};

/// One event of one session.
struct Event {
  /// The device's name in the rig ("glove-left"), set by the device layer;
  /// empty as a session reports it.
  std::string device;
  EventKind kind = EventKind::Info;
  Severity severity = Severity::Info;
  Instant at{};
  /// The unit it concerns (a bird's FBB address), or -1 for the whole device.
  int unit = -1;
  std::string text;  ///< readable detail, without the name ("no record for 250 ms")
  /// The driver's own event code (its enum value) and name, from its table.
  std::uint16_t code = 0;
  std::string_view name;
  std::uint64_t count = 0;  ///< how many: records missed, watchdog fires so far, a §7 error code
  Duration duration{};      ///< how long: a loss of track, a quiet spell

  /// "name: text" (just the name when there is no text).
  [[nodiscard]] std::string describe() const;
};

/// Builds an event from a table row.
[[nodiscard]] Event makeEvent(const EventSpec& spec, Instant at, std::string text, int unit = -1);

/// The figures every session keeps, with one meaning for every device.
struct Counters {
  std::uint64_t records = 0;      ///< records decoded and delivered as samples (all units)
  /// Records the device sent, or should have sent, that the host did not
  /// get: by sequence number where records carry one (ASL frame numbers),
  /// else by time on the record grid (docs/conventions.md § Counters),
  /// plus polls left unanswered.
  std::uint64_t recordsLost = 0;
  std::uint64_t bytesReceived = 0;
  std::uint64_t bytesDiscarded = 0;  ///< dropped while resynchronising or draining
  std::uint64_t resyncs = 0;         ///< the decoder lost the framing and found it again
  /// Resets and initialisations after the first start (watchdog, failed
  /// step, device restart).
  std::uint64_t reinitialisations = 0;
  std::uint64_t watchdogExpiries = 0;  ///< no record within the watchdog timeout
  /// Starts on a link that had gone away and come back (an adapter
  /// unplugged and plugged in again): each is also a Reconnected event.
  std::uint64_t reconnections = 0;

  /// Field by field difference (for figures over a span); saturates at 0.
  [[nodiscard]] Counters since(const Counters& earlier) const;
};

/// What every session does the same way when its link goes away and comes
/// back: a hang-up marks the link lost; the next start() counts the
/// reconnection (and says so, with the session's own Reconnected event).
class LinkLoss {
 public:
  void hungUp() { lost_ = true; }
  [[nodiscard]] bool lost() const { return lost_; }
  /// At start(): true, counted in `counters`, if the link had gone away.
  bool reconnecting(Counters& counters) {
    if (!lost_) return false;
    lost_ = false;
    ++counters.reconnections;
    return true;
  }

 private:
  bool lost_ = false;
};

/// The start/stop contract every driver session keeps. Samples are the
/// device's own type (handed out by each session's own onSample()).
class Session {
 public:
  using EventHandler = std::function<void(const Event&)>;

  virtual ~Session() = default;

  /// Sets the host line and begins the device's initialisation. An error
  /// only for something the caller must change (a configuration the links
  /// cannot carry, a closed link); device trouble is reported as events
  /// and retried by the session.
  virtual Status start() = 0;
  /// Stops the records and leaves the device quiet. An error only when the
  /// link refused the bytes that stop it.
  virtual Status stop() = 0;

  [[nodiscard]] virtual State state() const = 0;
  /// The driver's own name for its state ("streaming", "waiting-for-glove").
  [[nodiscard]] virtual std::string_view stateText() const = 0;
  [[nodiscard]] virtual Counters counters() const = 0;
  /// Every event, as it happens.
  virtual void onEvent(EventHandler handler) = 0;
};

}  // namespace director::device
