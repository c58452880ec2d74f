// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements tap.hpp: A host end that records everything passing through it.
#include "core/capture/tap.hpp"

#include <utility>

namespace director::capture {

TapHostEnd::TapHostEnd(link::HostEnd& inner, const Clock& clock, Sink& sink)
    : inner_(inner), clock_(clock), sink_(sink) {}

void TapHostEnd::write(std::span<const std::uint8_t> bytes) {
  sink_.record(Event{clock_.now(), EventKind::Bytes, link::Direction::HostToDevice,
                     bytes::Bytes(bytes.begin(), bytes.end())});
  inner_.write(bytes);
}

void TapHostEnd::onReceive(link::ReceiveHandler handler) {
  inner_.onReceive([this, handler = std::move(handler)](std::span<const std::uint8_t> bytes,
                                                        Instant at) {
    sink_.record(Event{at, EventKind::Bytes, link::Direction::DeviceToHost,
                       bytes::Bytes(bytes.begin(), bytes.end())});
    if (handler) handler(bytes, at);
  });
}

void TapHostEnd::onHangup(link::HangupHandler handler) {
  inner_.onHangup([this, handler = std::move(handler)](const link::Hangup& hangup) {
    note(EventKind::Hangup, hangup.reason);
    if (handler) handler(hangup);
  });
}

Status TapHostEnd::setLineSettings(const link::LineSettings& settings) {
  Status result = inner_.setLineSettings(settings);
  note(EventKind::LineSettings, result ? settings.toString() : settings.toString() + " (" + result.toString() + ")");
  return result;
}

Status TapHostEnd::setRts(bool asserted) {
  Status result = inner_.setRts(asserted);
  noteModem(result);
  return result;
}

Status TapHostEnd::setDtr(bool asserted) {
  Status result = inner_.setDtr(asserted);
  noteModem(result);
  return result;
}

void TapHostEnd::note(EventKind kind, std::string text) {
  sink_.record(Event{clock_.now(), kind, link::Direction::HostToDevice,
                     bytes::Bytes(text.begin(), text.end())});
}

void TapHostEnd::noteModem(const Status& result) {
  const link::ModemControl m = inner_.modemControl();
  std::string text = std::string("RTS=") + (m.rts ? "1" : "0") + " DTR=" + (m.dtr ? "1" : "0");
  if (!result) text += " (" + result.toString() + ")";
  note(EventKind::ModemControl, std::move(text));
}

}  // namespace director::capture
