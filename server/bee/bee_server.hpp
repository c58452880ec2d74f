// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee's line protocol over TCP on the real-time runner:
///        many clients, each line answered in order, with every buffer
///        bounded (docs/limits.md).
///
/// A line may hold up to kMaxLine bytes (1 MiB: room for a long `data`
/// line) before its "\n"; a longer one is answered "error line too long"
/// and the connection is closed, since the rest of that line cannot be told
/// from the next.
///
/// What one client can make the server hold is bounded, counting what the
/// kernel's send queue holds (SIOCOUTQ) and keeping that queue small
/// (SO_SNDBUF):
/// - replies are never dropped: once replyBacklogBytes of them wait, the
///   client's later lines are not read until it reads its replies (TCP
///   then stops the sender), so a client that writes without reading
///   cannot make the server queue without end;
/// - frames ("frames on") beyond frameBacklogBytes waiting replace the
///   oldest waiting frames, counted: a client that reads too slowly gets
///   the newest frames, never stale ones and never fewer replies.
///
/// Two budgets of connections: at most maxClients clients that have sent a
/// line, and at most maxNewcomers connections that have not yet sent a
/// whole line; beyond the second the oldest newcomer is closed, and a
/// newcomer that does not finish its first line within firstLineTimeout of
/// its first byte is closed, so sockets that connect and say nothing (or
/// half a line) cannot keep others out or hold memory. A newcomer that has
/// sent nothing is not timed out (it holds a slot of the newcomers' budget
/// and no memory): a client may connect well before its first command.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/status.hpp"
#include "io/runner.hpp"
#include "server/bee/bee_service.hpp"

namespace director::beeserver {

inline constexpr std::size_t kMaxLine = 1 << 20;

struct BeeServerConfig {
  std::string host = "127.0.0.1";  ///< an IP address or "localhost"
  std::uint16_t port = 4100;       ///< 0: any free port (see port())
  bool allowRemote = false;        ///< a non-loopback host is refused unless set
  std::size_t maxClients = 32;     ///< clients that have sent a line
  std::size_t maxNewcomers = 8;    ///< connections without a whole line yet
  Duration firstLineTimeout = std::chrono::seconds(5);
  std::size_t maxLine = kMaxLine;
  std::size_t replyBacklogBytes = 64 * 1024;  ///< replies waiting before reading stops
  std::size_t frameBacklogBytes = 64 * 1024;  ///< all output waiting before frames are replaced
  int sendBufferBytes = 16 * 1024;            ///< SO_SNDBUF (Linux doubles it)
  int receiveBufferBytes = 64 * 1024;         ///< SO_RCVBUF
  std::size_t linesPerTurn = 32;              ///< lines handled per connection per turn
};

struct BeeServerStats {
  std::uint64_t accepted = 0;
  std::uint64_t refusedFull = 0;  ///< told "server full"
  std::uint64_t evicted = 0;      ///< newcomers closed to make room, or silent too long
  std::uint64_t framesDropped = 0;
  std::size_t clients = 0;    ///< connections open now
  std::size_t newcomers = 0;  ///< of which have sent no whole line yet
};

class BeeServer {
 public:
  /// Listens on config.host:config.port. InvalidArgument for a host that
  /// is not an IP address or "localhost" or is not loopback without
  /// allowRemote; IoError if the port cannot be bound.
  static std::unique_ptr<BeeServer> listen(io::RealtimeRunner& runner, BeeService& service,
                                           const BeeServerConfig& config, Status& status);
  ~BeeServer();
  BeeServer(const BeeServer&) = delete;
  BeeServer& operator=(const BeeServer&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] std::string address() const;  ///< "127.0.0.1:4100"
  [[nodiscard]] std::size_t clients() const;
  [[nodiscard]] std::uint64_t framesDropped() const;
  [[nodiscard]] BeeServerStats stats() const;
  /// Stops accepting and closes every connection.
  void close();

  struct Impl;

 private:
  explicit BeeServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace director::beeserver
