// SPDX-License-Identifier: MIT
/// @file
/// @brief What every OS host end does the same way, whatever its stream
///        (a serial port, a TCP socket): ordered asynchronous writes, a
///        read loop stamping each read with now(), setReceiving() with a
///        bounded buffer, and EOF/EIO as a Hangup.
#pragma once

#include <array>
#include <cerrno>
#include <chrono>
#include <functional>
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
  /// What the link wants the user to know but that does not stop it: an
  /// adapter left at a 16 ms latency timer, an RFC 2217 server that keeps
  /// RTS to itself. Called in a task of the runner, never inside a call on
  /// the end. Unset: the warning is dropped.
  std::function<void(const std::string&)> onWarning;
  /// RFC 2217: how long to wait for the server to answer a request. A
  /// request left unanswered is taken as refused (ser2net does not answer a
  /// value its port cannot take).
  std::chrono::nanoseconds rfc2217ReplyTimeout = std::chrono::seconds(1);
  /// Where sysfs is (the adapter's latency timer, usb: link specs); tests
  /// point it at a fixture tree.
  std::string sysfsRoot = "/sys";
  /// Where device nodes are (usb: link specs name /dev/ttyUSB<n> under it).
  std::string devRoot = "/dev";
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
    transmit(bytes);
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
        onWarning_(options.onWarning),
        gate_(runner, options.receiveBuffer, counters_),
        stream_(runner.context()),
        writer_(stream_, [this](const boost::system::error_code& error) {
          hangUp("write to " + name_ + " failed: " + error.message());
        }) {}

  /// The reason given when a read hits EOF or EIO.
  [[nodiscard]] virtual std::string peerClosedReason(const std::string& error) const = 0;
  /// Hands written bytes to the stream (a protocol end encodes them first).
  virtual void transmit(std::span<const std::uint8_t> bytes) { writer_.send(bytes); }
  /// Tells the user something through HostLinkOptions::onWarning, in a task
  /// of its own.
  void warn(std::string text) {
    if (!onWarning_) return;
    runner_.post([warning = onWarning_, text = std::move(text)] { warning(text); });
  }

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
  std::function<void(const std::string&)> onWarning_;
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
