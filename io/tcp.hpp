// SPDX-License-Identifier: MIT
/// @file
/// @brief Raw TCP links, as ser2net and socat expose serial ports.
///
/// `TcpHostEnd` is a driver's end on a TCP client socket (e.g. a ser2net
/// port in raw mode wired to a real device). `TcpDeviceLink` is an
/// emulator's end on a TCP server: it serves one host at a time; a later
/// client waits in the listen backlog and is accepted once the first one
/// disconnects. Device writes are paced at the device baud (DeviceLink).
///
/// Raw TCP carries bytes only: there is no RFC 2217 here, so the host's line
/// settings cannot be set or seen (setLineSettings() is Unsupported,
/// hostLineSettings() is nullopt, the line is taken to match), and there
/// are no modem lines (setRts/setDtr are Unsupported, modemControl() and
/// modemStatus() are nullopt). TCP_NODELAY is set on every connection so
/// small records are not held back by Nagle's algorithm.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "io/device_link.hpp"
#include "io/stream_host_end.hpp"

namespace director::io {

namespace detail {
/// Resolves host and connects `socket` (blocking), with TCP_NODELAY so
/// small records are not held back. `where` names the peer in reasons.
Status connectTcp(RealtimeRunner& runner, boost::asio::ip::tcp::socket& socket,
                  const std::string& host, std::uint16_t port);
/// "host:port", an IPv6 host in brackets.
[[nodiscard]] std::string hostPortText(const std::string& host, std::uint16_t port);
}  // namespace detail

class TcpHostEnd final : public detail::StreamHostEnd<boost::asio::ip::tcp::socket> {
 public:
  /// Connects to host:port (blocking until connected or refused). `settings`
  /// is what lineSettings() reports (the far end's, as configured there).
  static std::unique_ptr<TcpHostEnd> connect(RealtimeRunner& runner, const std::string& host,
                                             std::uint16_t port, const link::LineSettings& settings,
                                             Status& status, const HostLinkOptions& options = {});

  [[nodiscard]] std::string name() const override { return "tcp:" + name_; }
  [[nodiscard]] link::Capabilities capabilities() const override { return {false, false, "tcp"}; }
  Status setLineSettings(const link::LineSettings& settings) override;
  [[nodiscard]] link::LineSettings lineSettings() const override { return settings_; }
  Status setRts(bool asserted) override;
  Status setDtr(bool asserted) override;
  [[nodiscard]] link::ModemControl modemControl() const override { return {}; }
  [[nodiscard]] std::optional<link::ModemStatus> modemStatus() const override {
    return std::nullopt;
  }
  /// Discards bytes waiting in this end and in the socket's receive queue.
  Status flushInput() override;

 private:
  TcpHostEnd(RealtimeRunner& runner, std::string name, const link::LineSettings& settings,
             const HostLinkOptions& options);
  [[nodiscard]] std::string peerClosedReason(const std::string& error) const override;

  link::LineSettings settings_;
};

/// An emulator's TCP server. RFC 2217's server (io/rfc2217.hpp) is this
/// server with a protocol on the connection: the hooks below.
class TcpDeviceLink : public DeviceLink {
 public:
  /// Listens on host:port (port 0: any free port; path() tells which).
  static std::unique_ptr<TcpDeviceLink> listen(RealtimeRunner& runner, const std::string& host,
                                               std::uint16_t port,
                                               const link::LineSettings& settings,
                                               const DeviceLinkOptions& options, Status& status);
  ~TcpDeviceLink() override;

  /// "host:port" as bound.
  [[nodiscard]] std::string path() const override;
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string name() const override { return "tcp:" + path(); }
  [[nodiscard]] link::Capabilities capabilities() const override { return {false, false, "tcp"}; }
  /// Raw TCP cannot tell: nullopt, and the line is taken to match.
  [[nodiscard]] std::optional<link::LineSettings> hostLineSettings() const override {
    return std::nullopt;
  }
  void close() override;

 protected:
  TcpDeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                const DeviceLinkOptions& options, boost::asio::ip::tcp::acceptor acceptor);
  /// Binds and listens; nullopt with the reason in `status` on failure.
  static std::optional<boost::asio::ip::tcp::acceptor> bindAcceptor(RealtimeRunner& runner,
                                                                    const std::string& host,
                                                                    std::uint16_t port,
                                                                    Status& status);
  /// Starts accepting; a subclass calls it once constructed.
  void accept();

  /// A host connected (before hostArrived()).
  virtual void connectionOpened() {}
  /// Bytes read from the connection; raw TCP hands them to the device.
  virtual void connectionBytes(std::span<const std::uint8_t> bytes) { fromHost(bytes); }
  /// The host went away (after hostLeft()).
  virtual void connectionClosed() {}
  /// Writes bytes to the connection as they are.
  void sendRaw(std::span<const std::uint8_t> bytes);
  /// Forgets what waits to be written to the connection; returns how many.
  std::size_t discardUnsent() { return writer_.discard(); }
  [[nodiscard]] const std::string& peer() const { return peer_; }

  void sendToHost(std::span<const std::uint8_t> bytes) override { sendRaw(bytes); }

 private:
  void closeTransport() override;
  void startRead();
  void dropConnection();

  std::string host_;
  std::uint16_t port_ = 0;
  std::string peer_;
  std::array<std::uint8_t, 4096> readBuffer_{};
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::ip::tcp::socket socket_;
  detail::AsyncWriter<boost::asio::ip::tcp::socket> writer_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io
