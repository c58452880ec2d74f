// SPDX-License-Identifier: MIT
/// @file
/// @brief Writes bytes to an Asio stream in order, one operation at a time,
///        never blocking the caller. Used by every OS link.
#pragma once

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

  /// Queues bytes behind anything not yet written.
  void send(std::span<const std::uint8_t> bytes) {
    queued_.insert(queued_.end(), bytes.begin(), bytes.end());
    if (!busy_) start();
  }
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
  bool busy_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io::detail
