// SPDX-License-Identifier: MIT
/// @file
/// @brief setReceiving() for the OS links: received bytes go to the handler
///        while receiving, wait in a bounded buffer while not, and what does
///        not fit is dropped and counted.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <vector>

#include "core/executor.hpp"
#include "core/link/link.hpp"

namespace director::io::detail {

class ReceiveGate {
 public:
  ReceiveGate(Executor& executor, std::size_t capacity, link::EndCounters& counters)
      : executor_(executor), capacity_(capacity), counters_(counters) {}

  void onReceive(link::ReceiveHandler handler) { handler_ = std::move(handler); }

  /// Bytes that arrived at `at`: delivered now or buffered.
  void accept(std::span<const std::uint8_t> bytes, Instant at) {
    if (receiving_) {
      counters_.bytesReceived += bytes.size();
      if (handler_) handler_(bytes, at);
      return;
    }
    for (std::uint8_t b : bytes) {
      if (buffer_.size() < capacity_) {
        buffer_.push_back(b);
      } else {
        ++counters_.bytesDroppedOverflow;
      }
    }
  }

  /// Turning receiving back on delivers what waits, in a later task.
  void setReceiving(bool receiving) {
    receiving_ = receiving;
    if (!receiving || buffer_.empty()) return;
    executor_.post([this, alive = std::weak_ptr<int>(alive_)] {
      if (alive.expired() || !receiving_ || buffer_.empty()) return;
      std::vector<std::uint8_t> chunk(buffer_.begin(), buffer_.end());
      buffer_.clear();
      accept(chunk, executor_.now());
    });
  }

  /// Forgets what waits (flushInput).
  void clear() { buffer_.clear(); }

 private:
  Executor& executor_;
  std::size_t capacity_;
  link::EndCounters& counters_;
  bool receiving_ = true;
  std::deque<std::uint8_t> buffer_;
  link::ReceiveHandler handler_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io::detail
