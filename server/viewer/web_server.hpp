// SPDX-License-Identifier: MIT
/// @file
/// @brief The web viewer's HTTP and WebSocket server (Boost.Beast) on the
///        real-time runner: serves the page's files itself and carries
///        text messages both ways on one WebSocket path.
///
/// - **Files.** GET and HEAD of files under `root` (the page and the
///   libraries the build copied beside it; "/" is index.html). Paths with
///   "..", backslashes, percent escapes or hidden names are refused; only
///   known file types are served, each with its MIME type, no caching, and
///   a Content-Security-Policy that lets the page load and connect to
///   nothing but this server.
/// - **Loopback by default** (another address only with `allowRemote`, as
///   every listener: io::listenAddress), and while bound to a loopback address the
///   Host header must name a loopback host (a page elsewhere cannot reach
///   the server by DNS rebinding); a WebSocket handshake with an Origin
///   must come from this server's own origin (a page elsewhere cannot
///   drive it). Scripts without an Origin header are welcome.
/// - **Backpressure.** Each connection has one write in flight, an ordered
///   queue (bounded in messages and bytes: beyond, the oldest queued
///   message is dropped and counted) and a few *latest* slots: a message
///   put in a slot replaces the one still waiting there (counted as
///   replaced), so a slow reader gets the newest frame, never a backlog.
///   Memory per connection is bounded by the queue's bounds plus one
///   message per slot and the one being written. Ordered messages go
///   first, then the slots in index order. The socket's send buffer is kept
///   small (socketSendBuffer), so what a slow reader has not read yet is a
///   few frames, not seconds of them.
/// - **Bad input** (an HTTP request that is too large or malformed, a
///   WebSocket message over the limit) closes that connection only, with
///   the reason in the counters; the server goes on.
///
/// Every handler runs on the runner's thread; call every member from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "core/status.hpp"
#include "io/runner.hpp"

namespace director::viewer {

using ConnectionId = std::uint64_t;
/// A message shared by every connection it is sent to.
using Message = std::shared_ptr<const std::string>;
[[nodiscard]] inline Message makeMessage(std::string text) {
  return std::make_shared<const std::string>(std::move(text));
}

/// Latest slots per connection.
inline constexpr std::size_t kLatestSlots = 4;

struct WebServerConfig {
  std::string address = "127.0.0.1";   ///< loopback unless told otherwise
  bool allowRemote = false;            ///< a non-loopback address is refused unless set
  std::uint16_t port = 0;              ///< 0: any free port (see port())
  std::filesystem::path root;          ///< the files to serve
  std::string streamPath = "/stream";  ///< the WebSocket's path
  std::size_t maxConnections = 32;     ///< WebSocket connections; more are refused (503)
  std::size_t maxQueuedMessages = 1024;
  std::size_t maxQueuedBytes = 8u << 20;
  std::size_t maxRequestBytes = 64u << 10;  ///< an HTTP request, or one WebSocket message
  /// SO_SNDBUF of each WebSocket (Linux doubles it): small, so that a slow
  /// reader backs up into the latest slots within a few frames instead of
  /// seconds of frames waiting in the kernel. 0: the system's default.
  std::size_t socketSendBuffer = 64u << 10;
};

struct WebServerStats {
  std::uint64_t httpRequests = 0;
  std::uint64_t httpRefused = 0;          ///< answered 4xx/5xx
  std::uint64_t connectionsAccepted = 0;  ///< WebSocket handshakes that succeeded
  std::uint64_t connectionsRefused = 0;
  std::size_t connectionsOpen = 0;
  std::uint64_t messagesReceived = 0;
  std::uint64_t messagesSent = 0;
  std::uint64_t bytesSent = 0;
  std::uint64_t latestReplaced = 0;  ///< slot messages a newer one replaced before they went out
  std::uint64_t queuedDropped = 0;   ///< ordered messages dropped at the queue's bounds
};

/// Each completed WebSocket write: which connection, which message, when
/// the write finished (the runner's clock). For benchmarks.
using WriteObserver = std::function<void(ConnectionId, const Message&, Instant written)>;

class WebServer {
 public:
  WebServer(io::RealtimeRunner& runner, WebServerConfig config);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Binds and starts accepting. IoError with the reason when the address
  /// cannot be bound, InvalidArgument for a bad address or a root that is
  /// not a directory with an index.html.
  Status start();
  /// Stops accepting and closes every connection.
  void stop();

  [[nodiscard]] std::uint16_t port() const;
  /// "http://127.0.0.1:8700/" once started.
  [[nodiscard]] std::string url() const;
  [[nodiscard]] const WebServerConfig& config() const { return config_; }

  void setOpenHandler(std::function<void(ConnectionId)> handler);
  void setMessageHandler(std::function<void(ConnectionId, std::string_view)> handler);
  void setCloseHandler(std::function<void(ConnectionId)> handler);
  void setWriteObserver(WriteObserver observer);

  /// In order, after what is queued (bounded, see the file comment).
  void send(ConnectionId connection, Message message);
  void broadcast(const Message& message);
  /// Into a latest slot (0..kLatestSlots-1): replaces what waits there.
  void sendLatest(ConnectionId connection, std::size_t slot, Message message);
  void broadcastLatest(std::size_t slot, const Message& message);

  [[nodiscard]] WebServerStats stats() const;

  struct Shared;

 private:
  io::RealtimeRunner& runner_;
  WebServerConfig config_;
  std::shared_ptr<Shared> shared_;
};

/// The MIME type for a file name's extension, empty if it is not served.
[[nodiscard]] std::string_view mimeTypeOf(std::string_view path);
/// The file under `root` a request target names, or nullopt when the
/// target is refused ("/" → index.html; the query string is ignored).
[[nodiscard]] std::optional<std::filesystem::path> resolveTarget(const std::filesystem::path& root,
                                                                 std::string_view target);
/// True for "localhost", "127.x.x.x", "[::1]" with or without ":port".
[[nodiscard]] bool isLoopbackHost(std::string_view host);

}  // namespace director::viewer
