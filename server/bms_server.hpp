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
///
/// Fair service on one thread (docs/limits.md): the devices, the body model
/// and every client share the runner's thread, so no client may hold it.
/// Each connection handles at most `messagesPerTurn` messages per turn and
/// then yields (the rest waits in its decoder, at most one read), and a
/// client whose queue is full and whose socket takes nothing is not read
/// at all until it reads. One thread keeps the model, the sessions and
/// the frame source lock-free; a network thread would need them all to be
/// shared (and a flood would still cost the same CPU).
///
/// Two budgets of connections: at most `maxClients` sessions past HELLO,
/// and at most `maxHandshaking` connections waiting for their HELLO. When
/// the second is full the oldest waiting connection is closed to make room
/// (handshake-timeout), so sockets that connect and say nothing cannot
/// keep a real client out: a client sends HELLO as soon as it connects.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/bms/frame_source.hpp"
#include "core/bms/session.hpp"
#include "core/status.hpp"
#include "io/runner.hpp"

namespace director::server {

inline constexpr std::uint16_t kDefaultPort = 7700;

struct ServerConfig {
  std::string address = "127.0.0.1";  ///< loopback (or "localhost") unless told otherwise
  std::uint16_t port = kDefaultPort;  ///< 0: any free port (see port())
  /// A non-loopback address is refused unless set (io::listenAddress).
  bool allowRemote = false;
  std::size_t maxClients = 32;      ///< sessions past HELLO
  std::size_t maxHandshaking = 16;  ///< connections waiting for HELLO (oldest closed beyond)
  bms::SessionLimits session;       ///< maximum rate, queue length, HELLO timeout
  /// How long a closing session's last messages (its ERROR) may take to
  /// leave before the connection is closed regardless.
  Duration closeLinger = std::chrono::seconds(1);
  /// SO_SNDBUF for client sockets (Linux doubles it for its bookkeeping);
  /// 0 keeps the OS default, which grows to megabytes. With the queue it
  /// bounds what a client that stops reading can make the server hold, and
  /// how stale the records are that it reads when it resumes: beyond it the
  /// queue drops the oldest (protocol § 8).
  int sendBufferBytes = 16 * 1024;
  std::size_t writeBatch = 16;       ///< messages per socket write
  std::size_t messagesPerTurn = 16;  ///< client messages handled per connection per turn
  /// A client whose socket has taken nothing for this long is a slow
  /// reader: drained() (and so `director play --speed max`) stops waiting
  /// for it, and its queue drops the oldest records instead.
  Duration slowReaderAfter = std::chrono::milliseconds(100);
};

/// One connected client, for status displays.
struct ClientInfo {
  std::uint32_t id = 0;
  std::string peer;  ///< "127.0.0.1:53122"
  bms::ServerSession::State state = bms::ServerSession::State::AwaitingHello;
  bms::SessionConfig config;
  bms::SessionStats stats;
  std::size_t queuedRecords = 0;  ///< DATA records waiting for the socket now
  std::size_t queuedBytes = 0;    ///< bytes of every message waiting, and of the write in flight
  std::size_t kernelBytes = 0;    ///< bytes in the kernel's send queue (SIOCOUTQ)
};

struct ServerStats {
  std::uint64_t accepted = 0;     ///< connections accepted (including refused ones)
  std::uint64_t refusedFull = 0;  ///< closed with server-full
  std::uint64_t evicted = 0;      ///< closed while waiting for HELLO to make room for a newer one
  std::uint64_t closed = 0;       ///< connections finished
  std::uint64_t recordsMade = 0;  ///< DATA records generated (all sessions, ever)
  std::uint64_t recordsDropped = 0;
  std::size_t clients = 0;      ///< connections open now (past HELLO or waiting for it)
  std::size_t handshaking = 0;  ///< of which waiting for HELLO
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
  /// an IP address or "localhost", or that is not loopback without
  /// allowRemote; IoError if the port cannot be bound.
  Status start();
  /// Sends shutting-down with `reason` to every client, stops accepting,
  /// and calls `done` once every connection is closed (within closeLinger).
  void shutdown(std::string reason, std::function<void()> done = {});

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string endpoint() const;  ///< "127.0.0.1:7700" as bound
  [[nodiscard]] std::vector<ClientInfo> clients() const;
  [[nodiscard]] ServerStats stats() const;
  /// True when no client has a message queued or being written, leaving
  /// out slow readers (a write in flight for slowReaderAfter or longer).
  [[nodiscard]] bool drained() const;
  /// Called (from a posted task) whenever the server becomes drained after
  /// writing, or a client becomes a slow reader; `director play --speed
  /// max` paces itself by it.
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
  /// At HELLO of connection `id`: a server-full reason, or nullopt.
  [[nodiscard]] std::optional<std::string> admit(std::uint32_t id) const;
  void makeRoomForHandshake();

  io::RealtimeRunner& runner_;
  bms::FrameSource& source_;
  ServerConfig config_;
  boost::asio::ip::tcp::acceptor acceptor_;
  Timer retryAccept_;
  Timer slowReaderCheck_;  ///< drained() changes when a write has waited slowReaderAfter
  std::uint16_t port_ = 0;
  std::string bound_;  ///< "127.0.0.1:7700" as bound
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
