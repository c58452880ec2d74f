// SPDX-License-Identifier: MIT
/// @file
/// @brief Names and helpers of the shared session vocabulary (vocabulary.hpp).
#include "core/device/vocabulary.hpp"

namespace director::device {

std::string_view stateName(State s) {
  switch (s) {
    case State::Idle: return "idle";
    case State::Starting: return "starting";
    case State::Running: return "running";
    case State::Recovering: return "recovering";
    case State::Stopped: return "stopped";
    case State::Failed: return "failed";
  }
  return "?";
}

std::string_view severityName(Severity s) {
  switch (s) {
    case Severity::Debug: return "debug";
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "?";
}

std::string_view eventKindName(EventKind k) {
  switch (k) {
    case EventKind::State: return "state";
    case EventKind::Info: return "info";
    case EventKind::Reset: return "reset";
    case EventKind::Watchdog: return "watchdog";
    case EventKind::Error: return "error";
    case EventKind::Warning: return "warning";
    case EventKind::Stale: return "stale";
    case EventKind::Fresh: return "fresh";
    case EventKind::Disconnected: return "disconnected";
    case EventKind::Reconnected: return "reconnected";
  }
  return "?";
}

std::string Event::describe() const {
  std::string out(name);
  if (!text.empty()) out += (out.empty() ? "" : ": ") + text;
  return out;
}

Event makeEvent(const EventSpec& spec, Instant at, std::string text, int unit) {
  Event e;
  e.kind = spec.kind;
  e.severity = spec.severity;
  e.at = at;
  e.unit = unit;
  e.text = std::move(text);
  e.code = spec.code;
  e.name = spec.name;
  return e;
}

Counters Counters::since(const Counters& earlier) const {
  auto minus = [](std::uint64_t a, std::uint64_t b) { return a > b ? a - b : 0; };
  Counters d;
  d.records = minus(records, earlier.records);
  d.recordsLost = minus(recordsLost, earlier.recordsLost);
  d.bytesReceived = minus(bytesReceived, earlier.bytesReceived);
  d.bytesDiscarded = minus(bytesDiscarded, earlier.bytesDiscarded);
  d.resyncs = minus(resyncs, earlier.resyncs);
  d.reinitialisations = minus(reinitialisations, earlier.reinitialisations);
  d.watchdogExpiries = minus(watchdogExpiries, earlier.watchdogExpiries);
  d.reconnections = minus(reconnections, earlier.reconnections);
  return d;
}

}  // namespace director::device
