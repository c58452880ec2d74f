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
#include <string_view>

#include "io/device_link.hpp"
#include "io/stream_host_end.hpp"

namespace director::io {

// --- listening --------------------------------------------------------------

/// True for an address only this machine can reach: 127.0.0.0/8, ::1 and
/// IPv4-mapped 127.x.
[[nodiscard]] bool isLoopback(const boost::asio::ip::address& address);

/// The address a server binds for `host`: an IP address, or "localhost"
/// (127.0.0.1). Every listener of Director (the BMS server, the bee, the
/// emulators' TCP links) takes its address from here, so they refuse and
/// accept the same things (docs/limits.md, "Exposure"): a non-loopback
/// address is refused unless `allowRemote` (the `--allow-remote` flag),
/// since a remote client can then read or drive what `what` names.
/// nullopt with InvalidArgument in `status` otherwise.
[[nodiscard]] std::optional<boost::asio::ip::address> listenAddress(const std::string& host,
                                                                    bool allowRemote,
                                                                    std::string_view what,
                                                                    Status& status);

/// Opens, binds and listens `acceptor` on listenAddress(host) and `port`
/// (0: any free port). `receiveBufferBytes` > 0 sets SO_RCVBUF before
/// listen(), so every accepted connection's window is sized by it from the
/// start. InvalidArgument for a refused address, IoError (with the OS's
/// reason) if the port cannot be bound.
Status listenOn(boost::asio::ip::tcp::acceptor& acceptor, const std::string& host,
                std::uint16_t port, bool allowRemote, std::string_view what,
                int receiveBufferBytes = 0);

/// Bytes a TCP socket's kernel send queue holds (SIOCOUTQ: written by us,
/// not yet acknowledged by the peer); 0 if the kernel does not say.
[[nodiscard]] std::size_t kernelSendQueue(boost::asio::ip::tcp::socket& socket);

// --- connecting -------------------------------------------------------------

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
  /// Binds and listens on host:port by listenOn() (an empty host is
  /// 127.0.0.1; a non-loopback one needs options.allowRemote); nullopt with
  /// the reason in `status` on failure.
  static std::optional<boost::asio::ip::tcp::acceptor> bindAcceptor(
      RealtimeRunner& runner, const std::string& host, std::uint16_t port,
      const DeviceLinkOptions& options, Status& status);
  /// Starts accepting; a subclass calls it once constructed.
  void accept();

  /// A host connected (before hostArrived()).
  virtual void connectionOpened() {}
  /// Bytes read from the connection; raw TCP hands them to the device.
  virtual void connectionBytes(std::span<const std::uint8_t> bytes) { fromHost(bytes); }
  /// The host went away (after hostLeft()).
  virtual void connectionClosed() {}
  /// Writes bytes to the connection as they are, all or none: none while
  /// the host leaves more than DeviceLinkOptions::hostReceiveBuffer unread
  /// (a Telnet stream cut inside a command would lose its framing). False
  /// if they were not queued.
  bool sendRaw(std::span<const std::uint8_t> bytes);
  /// Forgets what waits to be written to the connection; returns how many.
  std::size_t discardUnsent() { return writer_.discard(); }
  [[nodiscard]] const std::string& peer() const { return peer_; }

  /// Raw TCP: what fits within hostReceiveBuffer is queued, the rest of a
  /// host that does not read is counted as discarded.
  void sendToHost(std::span<const std::uint8_t> bytes) override;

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
