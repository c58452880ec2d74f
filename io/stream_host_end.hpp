// SPDX-License-Identifier: MIT
/// @file
/// @brief What every OS host end does the same way, whatever its stream
///        (a serial port, a TCP socket): ordered asynchronous writes, a
///        read loop stamping each read with now(), setReceiving() with a
///        bounded buffer, and EOF/EIO as a Hangup.
#pragma once

#include <array>
#include <cerrno>
#include <memory>
#include <string>

#include "core/link/link.hpp"
#include "io/async_writer.hpp"
#include "io/receive_gate.hpp"
#include "io/runner.hpp"

namespace director::io {

struct HostLinkOptions {
  /// Bytes that wait while setReceiving(false) (an OS tty buffer); beyond
  /// that they are dropped and counted.
  std::size_t receiveBuffer = 4096;
};

namespace detail {

template <typename Stream>
class StreamHostEnd : public link::HostEnd {
 public:
  ~StreamHostEnd() override {
    boost::system::error_code ignored;
    stream_.close(ignored);
  }

  void write(std::span<const std::uint8_t> bytes) override {
    counters_.bytesWritten += bytes.size();
    if (!open_) {
      counters_.bytesDiscardedNoPeer += bytes.size();
      return;
    }
    // An estimate: the OS UART paces the bytes at lineSettings(); a pty or
    // socket delivers them at once.
    const Instant now = runner_.now();
    if (txFreeAt_ < now) {
      burstStart_ = now;
      burstCount_ = 0;
    }
    burstCount_ += static_cast<std::int64_t>(bytes.size());
    txFreeAt_ = lineSettings().charactersEnd(burstStart_, burstCount_);
    writer_.send(bytes);
  }
  [[nodiscard]] Instant transmitIdleAt() const override { return txFreeAt_; }
  void onReceive(link::ReceiveHandler handler) override { gate_.onReceive(std::move(handler)); }
  void onHangup(link::HangupHandler handler) override { hangupHandler_ = std::move(handler); }
  void setReceiving(bool receiving) override { gate_.setReceiving(receiving); }
  void close() override {
    if (!open_) return;
    open_ = false;
    boost::system::error_code ignored;
    stream_.close(ignored);
  }
  [[nodiscard]] bool isOpen() const override { return open_; }
  [[nodiscard]] link::EndCounters counters() const override { return counters_; }

 protected:
  StreamHostEnd(RealtimeRunner& runner, std::string name, const HostLinkOptions& options)
      : runner_(runner),
        name_(std::move(name)),
        gate_(runner, options.receiveBuffer, counters_),
        stream_(runner.context()),
        writer_(stream_, [this](const boost::system::error_code& error) {
          hangUp("write to " + name_ + " failed: " + error.message());
        }) {}

  /// The reason given when a read hits EOF or EIO.
  [[nodiscard]] virtual std::string peerClosedReason(const std::string& error) const = 0;

  void startRead() {
    stream_.async_read_some(
        boost::asio::buffer(readBuffer_),
        [this, alive = std::weak_ptr<int>(alive_)](const boost::system::error_code& error,
                                                   std::size_t n) {
          if (alive.expired() || error == boost::asio::error::operation_aborted || !open_) return;
          if (n > 0)
            gate_.accept(std::span<const std::uint8_t>(readBuffer_.data(), n), runner_.now());
          if (!error) {
            startRead();
          } else if (error == boost::asio::error::eof || error.value() == EIO ||
                     error == boost::asio::error::connection_reset) {
            hangUp(peerClosedReason(error.message()));
          } else {
            hangUp("read from " + name_ + " failed: " + error.message());
          }
        });
  }

  void hangUp(const std::string& reason) {
    if (!open_) return;
    open_ = false;
    boost::system::error_code ignored;
    stream_.close(ignored);
    const link::Hangup event{runner_.now(), reason};
    runner_.post([this, event, alive = std::weak_ptr<int>(alive_)] {
      if (!alive.expired() && hangupHandler_) hangupHandler_(event);
    });
  }

  RealtimeRunner& runner_;
  std::string name_;
  bool open_ = true;
  link::EndCounters counters_;
  detail::ReceiveGate gate_;
  link::HangupHandler hangupHandler_;
  Instant txFreeAt_{};
  Instant burstStart_{};
  std::int64_t burstCount_ = 0;
  std::array<std::uint8_t, 4096> readBuffer_{};
  Stream stream_;
  detail::AsyncWriter<Stream> writer_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace detail
}  // namespace director::io
