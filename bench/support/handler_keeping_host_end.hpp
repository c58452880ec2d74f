// SPDX-License-Identifier: MIT
/// @file
/// @brief A host end that forwards everything to a real one but keeps the
///        session's receive handler, so a benchmark can hand the session
///        bytes directly (the cost of one session step without the link).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>

#include "core/link/link.hpp"

namespace director::bench {

class HandlerKeepingHostEnd final : public link::HostEnd {
 public:
  explicit HandlerKeepingHostEnd(link::HostEnd& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  link::Capabilities capabilities() const override { return inner_.capabilities(); }
  void write(std::span<const std::uint8_t> b) override { inner_.write(b); }
  Instant transmitIdleAt() const override { return inner_.transmitIdleAt(); }
  void onReceive(link::ReceiveHandler h) override {
    handler = std::move(h);
    inner_.onReceive([this](std::span<const std::uint8_t> b, Instant at) { handler(b, at); });
  }
  void onHangup(link::HangupHandler h) override { inner_.onHangup(std::move(h)); }
  void setReceiving(bool r) override { inner_.setReceiving(r); }
  void close() override { inner_.close(); }
  bool isOpen() const override { return inner_.isOpen(); }
  link::EndCounters counters() const override { return inner_.counters(); }
  Status setLineSettings(const link::LineSettings& s) override { return inner_.setLineSettings(s); }
  link::LineSettings lineSettings() const override { return inner_.lineSettings(); }
  Status setRts(bool a) override { return inner_.setRts(a); }
  Status setDtr(bool a) override { return inner_.setDtr(a); }
  link::ModemControl modemControl() const override { return inner_.modemControl(); }
  std::optional<link::ModemStatus> modemStatus() const override { return inner_.modemStatus(); }
  Status flushInput() override { return inner_.flushInput(); }

  /// The session's receive handler: call it with bytes and their instant.
  link::ReceiveHandler handler;

 private:
  link::HostEnd& inner_;
};

}  // namespace director::bench
