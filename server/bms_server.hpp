// SPDX-License-Identifier: MIT
/// @file
/// @brief The Body Model Server on TCP: many clients at once, each with its
///        own mask, rate and mode (docs/bms-protocol.md).
///
/// All protocol logic is bms::ServerSession's; this class only accepts
/// connections, moves bytes and enforces the limits that need sockets
/// (maximum clients, how long an ERROR may take to leave). It runs on the
/// RealtimeRunner's io_context, on one thread, and takes its frames from a
/// bms::FrameSource: the live body model (`director serve`) or a recording
/// (`director play`). It binds to loopback unless told otherwise.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/bms/frame_source.hpp"
#include "core/bms/session.hpp"
#include "core/status.hpp"
#include "io/runner.hpp"

namespace director::server {

inline constexpr std::uint16_t kDefaultPort = 7700;

struct ServerConfig {
  std::string address = "127.0.0.1";  ///< loopback unless told otherwise
  std::uint16_t port = kDefaultPort;  ///< 0: any free port (see port())
  std::size_t maxClients = 32;
  bms::SessionLimits session;  ///< maximum rate, queue length, HELLO timeout
  /// How long a closing session's last messages (its ERROR) may take to
  /// leave before the connection is closed regardless.
  Duration closeLinger = std::chrono::seconds(1);
  /// SO_SNDBUF for client sockets; 0 keeps the OS default. With the queue
  /// it bounds what a client that stops reading can make the server hold.
  int sendBufferBytes = 0;
  std::size_t writeBatch = 16;  ///< messages per socket write
};

/// One connected client, for status displays.
struct ClientInfo {
  std::uint32_t id = 0;
  std::string peer;  ///< "127.0.0.1:53122"
  bms::ServerSession::State state = bms::ServerSession::State::AwaitingHello;
  bms::SessionConfig config;
  bms::SessionStats stats;
  std::size_t queuedRecords = 0;  ///< DATA records waiting for the socket now
};

struct ServerStats {
  std::uint64_t accepted = 0;     ///< connections accepted (including refused ones)
  std::uint64_t refusedFull = 0;  ///< closed with server-full
  std::uint64_t closed = 0;       ///< connections finished
  std::uint64_t recordsMade = 0;  ///< DATA records generated (all sessions, ever)
  std::uint64_t recordsDropped = 0;
  std::size_t clients = 0;  ///< connections open now
};

/// What the server tells its owner (the program logs these).
struct ServerEvent {
  enum class Kind { Connected, Configured, Closed };
  Kind kind = Kind::Connected;
  std::uint32_t session = 0;
  std::string peer;
  /// Configured: "LA,RA,TOR at 50.000 Hz, stream". Closed: the reason and
  /// the session's record counts.
  std::string detail;
};

class BodyModelServer {
 public:
  BodyModelServer(io::RealtimeRunner& runner, bms::FrameSource& source, ServerConfig config);
  ~BodyModelServer();
  BodyModelServer(const BodyModelServer&) = delete;
  BodyModelServer& operator=(const BodyModelServer&) = delete;

  /// Binds and starts accepting. InvalidArgument for an address that is not
  /// an IP address, IoError if the port cannot be bound.
  Status start();
  /// Sends shutting-down with `reason` to every client, stops accepting,
  /// and calls `done` once every connection is closed (within closeLinger).
  void shutdown(std::string reason, std::function<void()> done = {});

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string endpoint() const;  ///< "127.0.0.1:7700" as bound
  [[nodiscard]] std::vector<ClientInfo> clients() const;
  [[nodiscard]] ServerStats stats() const;
  /// True when no client has a message queued or being written.
  [[nodiscard]] bool drained() const;
  /// Called (from a posted task) whenever the server becomes drained after
  /// writing; `director play --speed max` paces itself by it.
  void setDrainedHandler(std::function<void()> handler) { drainedHandler_ = std::move(handler); }
  void setEventHandler(std::function<void(const ServerEvent&)> handler) {
    eventHandler_ = std::move(handler);
  }

 private:
  class Connection;
  friend class Connection;

  void accept();
  void onAccepted(boost::asio::ip::tcp::socket socket);
  void connectionClosed(std::uint32_t id, const std::string& peer, const std::string& reason,
                        const bms::SessionStats& stats);
  void emit(ServerEvent event);
  void checkDrained();

  io::RealtimeRunner& runner_;
  bms::FrameSource& source_;
  ServerConfig config_;
  boost::asio::ip::tcp::acceptor acceptor_;
  Timer retryAccept_;
  std::uint16_t port_ = 0;
  std::uint32_t nextId_ = 1;
  std::map<std::uint32_t, std::shared_ptr<Connection>> connections_;
  std::size_t refusing_ = 0;  ///< connections being closed with server-full
  ServerStats totals_;
  bool stopping_ = false;
  std::function<void()> shutdownDone_;
  std::function<void()> drainedHandler_;
  std::function<void(const ServerEvent&)> eventHandler_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

/// The steady instant at which the local civil clock last read 00:00:00
/// (protocol § 6): read the wall clock and time zone once, at server start.
[[nodiscard]] Instant localMidnight(Instant steadyNow);

/// "LA,RA,TOR at 50.000 Hz, stream".
[[nodiscard]] std::string describe(const bms::SessionConfig& config);

}  // namespace director::server
