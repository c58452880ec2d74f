// SPDX-License-Identifier: MIT
/// @file
/// @brief One direction of an OS link as the device end sees it: bytes
///        timed as a UART would put them on the line, faults applied, a
///        baud or framing mismatch garbled, delivered when due.
///
/// The real-time twin of a SimWire channel. Each byte handed to send()
/// starts at max(now, end of the previous byte) and arrives at its stop-bit
/// instant; back-to-back bytes are timed from the start of their burst with
/// LineSettings::charactersEnd(), so rounding never accumulates (byte k of a
/// burst arrives at burstStart + (k + 1) character times). Faults come from
/// core/link/faults.hpp exactly as on SimWire. When transmitter and receiver
/// settings differ, characters go through core/link/uart.hpp's bit-level
/// model and the receiver gets what a UART would. A timer on the executor
/// hands every byte whose instant has come to `Deliver` in one batch.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "core/executor.hpp"
#include "core/link/faults.hpp"
#include "core/link/sim_wire.hpp"
#include "core/link/uart.hpp"

namespace director::io::detail {

class PacedChannel {
 public:
  /// Bytes now due, the instant the last of them completed on the line, and
  /// how many of them had a framing or parity error.
  using Deliver = std::function<void(std::span<const std::uint8_t>, Instant lastAt,
                                     std::uint64_t framingErrors)>;
  /// A HangUp fault fired; called in its own task at the instant it fires.
  using HangupFault = std::function<void(std::string reason)>;

  PacedChannel(Executor& executor, link::Direction direction, Deliver deliver, HangupFault hangup);

  /// The transmitter's and receiver's settings; garbles iff they differ.
  /// Characters inside the bit-level model when it changes are lost, as on
  /// a UART reprogrammed mid-character.
  void setSettings(const link::LineSettings& transmitter, const link::LineSettings& receiver);

  /// Puts bytes on the line (one write() or one read's worth). Returns the
  /// number of bytes discarded because a hang-up fault fired inside them.
  std::size_t send(std::span<const std::uint8_t> bytes);

  /// When the last byte sent so far is completely on the line.
  [[nodiscard]] Instant idleAt() const { return txFreeAt_; }
  /// Bytes sent that have not yet been delivered (on the line or before it).
  [[nodiscard]] std::size_t backlog() const { return inFlight_.size(); }
  /// Calls `handler` (once) when the backlog has come down to `lowWater`.
  void whenBacklogAtMost(std::size_t lowWater, std::function<void()> handler);
  /// Delivers every byte whose instant has come (before a hang-up: bytes
  /// that finish arriving at that very instant still arrive).
  void deliverDue() { pump(); }
  /// Drops everything in flight (the peer went away); returns how many
  /// bytes were lost.
  std::size_t reset();

  [[nodiscard]] link::FaultInjector& faults() { return faults_; }
  [[nodiscard]] const link::FaultInjector& faults() const { return faults_; }
  [[nodiscard]] const link::LineStats& stats() const { return stats_; }

 private:
  struct Arrival {
    Instant at;
    std::uint8_t value;
    bool framingError;
  };
  void transmit(std::uint8_t value, Instant start);
  void occupy(Instant start);
  void pump();

  Executor& executor_;
  link::FaultInjector faults_;
  Deliver deliver_;
  HangupFault hangup_;
  link::LineSettings tx_;
  link::LineSettings rx_;
  std::optional<link::UartLineModel> garbler_;
  link::LineStats stats_;
  Instant txFreeAt_{Instant::min()};
  Instant burstStart_{};
  std::int64_t burstCount_ = 0;
  std::uint64_t nextWriteId_ = 1;
  std::deque<Arrival> inFlight_;
  std::size_t lowWater_ = 0;
  std::function<void()> drained_;
  Timer timer_;
  Timer hangupTimer_;
  std::vector<std::uint8_t> batch_;
};

}  // namespace director::io::detail
