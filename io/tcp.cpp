// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements tcp.hpp: Raw TCP links, as ser2net and socat expose serial ports.
#include "io/tcp.hpp"

#include <linux/sockios.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <utility>

namespace director::io {
namespace {

namespace ip = boost::asio::ip;

std::string endpointText(const ip::tcp::endpoint& e) {
  const std::string address = e.address().to_string();
  return (e.address().is_v6() ? "[" + address + "]" : address) + ":" + std::to_string(e.port());
}

Status noLineSettings(const std::string& what) {
  return {Errc::Unsupported,
          what +
              " cannot be set over raw TCP (no RFC 2217): configure the serial side of the "
              "TCP bridge (ser2net, socat) instead"};
}

}  // namespace

// --- listening --------------------------------------------------------------

bool isLoopback(const ip::address& address) {
  if (address.is_v4()) return address.to_v4().is_loopback();
  const ip::address_v6 v6 = address.to_v6();
  if (v6.is_v4_mapped()) return ip::make_address_v4(ip::v4_mapped, v6).is_loopback();
  return v6.is_loopback();
}

std::optional<ip::address> listenAddress(const std::string& host, bool allowRemote,
                                         std::string_view what, Status& status) {
  boost::system::error_code error;
  const ip::address address =
      host == "localhost" ? ip::address(ip::address_v4::loopback()) : ip::make_address(host, error);
  if (error) {
    status = {Errc::InvalidArgument,
              "'" + host +
                  "' is not an address to listen on: use 127.0.0.1 or localhost (this machine "
                  "only), or an IP address of this machine with --allow-remote"};
    return std::nullopt;
  }
  if (!isLoopback(address) && !allowRemote) {
    status = {Errc::InvalidArgument,
              "'" + host + "' is not a loopback address: listening there makes " +
                  std::string(what) +
                  " reachable from other machines, with no authentication; pass --allow-remote "
                  "if that is what you want (docs/limits.md, \"Exposure\")"};
    return std::nullopt;
  }
  status = Status::ok();
  return address;
}

Status listenOn(ip::tcp::acceptor& acceptor, const std::string& host, std::uint16_t port,
                bool allowRemote, std::string_view what, int receiveBufferBytes) {
  Status status;
  const auto address = listenAddress(host, allowRemote, what, status);
  if (!address) return status;
  boost::system::error_code error;
  const ip::tcp::endpoint endpoint(*address, port);
  acceptor.open(endpoint.protocol(), error);
  if (!error) acceptor.set_option(ip::tcp::acceptor::reuse_address(true), error);
  if (!error && receiveBufferBytes > 0) {
    acceptor.set_option(boost::asio::socket_base::receive_buffer_size(receiveBufferBytes), error);
  }
  if (!error) acceptor.bind(endpoint, error);
  if (!error) acceptor.listen(boost::asio::socket_base::max_listen_connections, error);
  if (error) {
    boost::system::error_code ignored;
    acceptor.close(ignored);
    return {Errc::IoError, "cannot listen on " + endpointText(endpoint) + ": " + error.message()};
  }
  return Status::ok();
}

std::size_t kernelSendQueue(ip::tcp::socket& socket) {
  int queued = 0;
  if (!socket.is_open() || ::ioctl(socket.native_handle(), SIOCOUTQ, &queued) != 0 || queued < 0)
    return 0;
  return static_cast<std::size_t>(queued);
}

// --- connecting -------------------------------------------------------------

namespace detail {

std::string hostPortText(const std::string& host, std::uint16_t port) {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Status connectTcp(RealtimeRunner& runner, ip::tcp::socket& socket, const std::string& host,
                  std::uint16_t port) {
  boost::system::error_code error;
  ip::tcp::resolver resolver(runner.context());
  const auto endpoints = resolver.resolve(host, std::to_string(port), error);
  if (error) return {Errc::IoError, "cannot resolve " + host + ": " + error.message()};
  boost::asio::connect(socket, endpoints, error);
  if (error) {
    return {Errc::IoError,
            "cannot connect to " + hostPortText(host, port) + ": " + error.message()};
  }
  socket.set_option(ip::tcp::no_delay(true), error);
  return Status::ok();
}

}  // namespace detail

// --- host end -------------------------------------------------------------

TcpHostEnd::TcpHostEnd(RealtimeRunner& runner, std::string name, const link::LineSettings& settings,
                       const HostLinkOptions& options)
    : StreamHostEnd(runner, std::move(name), options), settings_(settings) {}

std::unique_ptr<TcpHostEnd> TcpHostEnd::connect(RealtimeRunner& runner, const std::string& host,
                                                std::uint16_t port,
                                                const link::LineSettings& settings, Status& status,
                                                const HostLinkOptions& options) {
  std::unique_ptr<TcpHostEnd> end(
      new TcpHostEnd(runner, detail::hostPortText(host, port), settings, options));
  status = detail::connectTcp(runner, end->stream_, host, port);
  if (!status) return nullptr;
  end->startRead();
  status = Status::ok();
  return end;
}

std::string TcpHostEnd::peerClosedReason(const std::string& error) const {
  return "the server at " + name_ + " closed the connection (" + error + ")";
}

Status TcpHostEnd::setLineSettings(const link::LineSettings& settings) {
  return noLineSettings("line settings " + settings.toString());
}

Status TcpHostEnd::setRts(bool) {
  return noLineSettings("RTS");
}
Status TcpHostEnd::setDtr(bool) {
  return noLineSettings("DTR");
}

Status TcpHostEnd::flushInput() {
  gate_.clear();
  if (!open_) return {Errc::Closed, name() + " is closed"};
  boost::system::error_code error;
  std::size_t waiting = stream_.available(error);
  while (!error && waiting > 0) {
    const std::size_t n = stream_.read_some(
        boost::asio::buffer(readBuffer_.data(), std::min(waiting, readBuffer_.size())), error);
    waiting -= std::min(waiting, n);
  }
  return Status::ok();
}

// --- device end -----------------------------------------------------------

std::optional<ip::tcp::acceptor> TcpDeviceLink::bindAcceptor(RealtimeRunner& runner,
                                                             const std::string& host,
                                                             std::uint16_t port,
                                                             const DeviceLinkOptions& options,
                                                             Status& status) {
  ip::tcp::acceptor acceptor(runner.context());
  status = listenOn(acceptor, host.empty() ? "127.0.0.1" : host, port, options.allowRemote,
                    "the emulated device (whoever connects drives it)");
  if (!status) return std::nullopt;
  return acceptor;
}

std::unique_ptr<TcpDeviceLink> TcpDeviceLink::listen(RealtimeRunner& runner,
                                                     const std::string& host, std::uint16_t port,
                                                     const link::LineSettings& settings,
                                                     const DeviceLinkOptions& options,
                                                     Status& status) {
  auto acceptor = bindAcceptor(runner, host, port, options, status);
  if (!acceptor) return nullptr;
  std::unique_ptr<TcpDeviceLink> link(
      new TcpDeviceLink(runner, settings, options, std::move(*acceptor)));
  link->accept();
  return link;
}

TcpDeviceLink::TcpDeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                             const DeviceLinkOptions& options, ip::tcp::acceptor acceptor)
    : DeviceLink(runner, settings, options),
      acceptor_(std::move(acceptor)),
      socket_(runner.context()),
      writer_(socket_, [](const boost::system::error_code&) {
        // A failed write means the host left; the read side reports it.
      }) {
  writer_.setLimit(options.hostReceiveBuffer);
  const ip::tcp::endpoint local = acceptor_.local_endpoint();
  host_ = local.address().to_string();
  port_ = local.port();
}

TcpDeviceLink::~TcpDeviceLink() {
  boost::system::error_code ignored;
  socket_.close(ignored);
  acceptor_.close(ignored);
}

std::string TcpDeviceLink::path() const {
  return host_ + ":" + std::to_string(port_);
}

void TcpDeviceLink::accept() {
  acceptor_.async_accept(
      socket_, [this, alive = std::weak_ptr<int>(alive_)](const boost::system::error_code& error) {
        if (alive.expired() || error == boost::asio::error::operation_aborted || !isOpen()) return;
        if (error) {
          accept();  // e.g. the client reset before we accepted it
          return;
        }
        boost::system::error_code ignored;
        socket_.set_option(ip::tcp::no_delay(true), ignored);
        const auto remote = socket_.remote_endpoint(ignored);
        peer_ = ignored ? std::string("a client") : endpointText(remote);
        connectionOpened();
        hostArrived();
        startRead();
      });
}

void TcpDeviceLink::startRead() {
  socket_.async_read_some(
      boost::asio::buffer(readBuffer_), [this, alive = std::weak_ptr<int>(alive_)](
                                            const boost::system::error_code& error, std::size_t n) {
        if (alive.expired() || error == boost::asio::error::operation_aborted) return;
        if (n > 0) connectionBytes(std::span<const std::uint8_t>(readBuffer_.data(), n));
        if (!error) {
          whenHostMaySend([this, alive] {
            if (!alive.expired() && socket_.is_open()) startRead();
          });
          return;
        }
        const std::string reason =
            "host " + peer_ + " disconnected from " + path() + " (" + error.message() + ")";
        dropConnection();
        hostLeft(reason);
        connectionClosed();
        if (isOpen()) {
          accept();
        } else {
          closeTransport();
        }
      });
}

void TcpDeviceLink::dropConnection() {
  boost::system::error_code ignored;
  writer_.discard();
  socket_.close(ignored);
}

void TcpDeviceLink::sendToHost(std::span<const std::uint8_t> bytes) {
  if (socket_.is_open()) countDiscarded(writer_.send(bytes));
}

bool TcpDeviceLink::sendRaw(std::span<const std::uint8_t> bytes) {
  return socket_.is_open() && writer_.sendWhole(bytes);
}

void TcpDeviceLink::closeTransport() {
  dropConnection();
  boost::system::error_code ignored;
  acceptor_.close(ignored);
}

void TcpDeviceLink::close() {
  closeTransport();
  markClosed();
}

}  // namespace director::io
