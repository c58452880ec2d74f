// SPDX-License-Identifier: MIT
/// @file
/// @brief Writes bytes to an Asio stream in order, one operation at a time,
///        never blocking the caller. Used by every OS link.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "io/asio.hpp"

namespace director::io::detail {

template <typename Stream>
class AsyncWriter {
 public:
  using ErrorHandler = std::function<void(const boost::system::error_code&)>;

  AsyncWriter(Stream& stream, ErrorHandler onError)
      : stream_(stream), onError_(std::move(onError)) {}

  /// Queues bytes behind anything not yet written. Beyond `limit` bytes
  /// waiting (setLimit) the rest is not queued: returns how many were
  /// left out.
  std::size_t send(std::span<const std::uint8_t> bytes) {
    const std::size_t waiting = backlog();
    const std::size_t room = waiting >= limit_ ? 0 : limit_ - waiting;
    const std::size_t taken = std::min(room, bytes.size());
    queued_.insert(queued_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(taken));
    if (!busy_) start();
    return bytes.size() - taken;
  }
  /// Queues all of `bytes` if they fit within the limit, else none (a
  /// protocol's stream must not be cut inside a message). False if not.
  bool sendWhole(std::span<const std::uint8_t> bytes) {
    if (bytes.size() > limit_ || backlog() > limit_ - bytes.size()) return false;
    return send(bytes) == 0;
  }
  /// The most bytes waiting at once (default: no limit).
  void setLimit(std::size_t bytes) { limit_ = bytes; }
  /// Bytes accepted but not yet taken by the OS.
  [[nodiscard]] std::size_t backlog() const { return queued_.size() + inFlight_.size(); }
  /// Forgets queued bytes (the peer went away); returns how many.
  std::size_t discard() {
    const std::size_t n = queued_.size();
    queued_.clear();
    return n;
  }

 private:
  void start() {
    if (queued_.empty()) return;
    inFlight_.swap(queued_);
    queued_.clear();
    busy_ = true;
    boost::asio::async_write(stream_, boost::asio::buffer(inFlight_),
                             [this, alive = std::weak_ptr<int>(alive_)](
                                 const boost::system::error_code& error, std::size_t) {
                               if (alive.expired()) return;
                               busy_ = false;
                               inFlight_.clear();
                               if (error) {
                                 queued_.clear();
                                 if (error != boost::asio::error::operation_aborted && onError_)
                                   onError_(error);
                                 return;
                               }
                               start();
                             });
  }

  Stream& stream_;
  ErrorHandler onError_;
  std::vector<std::uint8_t> queued_;
  std::vector<std::uint8_t> inFlight_;
  std::size_t limit_ = static_cast<std::size_t>(-1);
  bool busy_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io::detail
