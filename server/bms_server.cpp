// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bms_server.hpp: The Body Model Server on TCP.
#include "server/bms_server.hpp"

#include <array>
#include <cstdio>
#include <ctime>

#include "core/bms/values.hpp"
#include "io/tcp.hpp"

namespace director::server {

namespace ip = boost::asio::ip;
using boost::system::error_code;

namespace {

std::string endpointText(const ip::tcp::endpoint& e) {
  return e.address().to_string() + ":" + std::to_string(e.port());
}

std::string recordCounts(const bms::SessionStats& s) {
  return std::to_string(s.recordsMade) + " records made, " + std::to_string(s.recordsDropped) +
         " dropped for a slow reader";
}

}  // namespace

std::string describe(const bms::SessionConfig& config) {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.3f Hz", bms::toHz(config.rateMilliHz));
  std::string text = bms::partList(config.mask);
  if (config.mode == bms::Mode::Stream) text += std::string(" at ") + rate;
  text += ", ";
  text += bms::modeName(config.mode);
  return text;
}

Instant localMidnight(Instant steadyNow) {
  using namespace std::chrono;
  const auto wall = system_clock::now();
  const std::time_t seconds = system_clock::to_time_t(wall);
  std::tm local{};
  localtime_r(&seconds, &local);
  const auto fraction = duration_cast<Duration>(wall.time_since_epoch()) % std::chrono::seconds(1);
  const Duration sinceMidnight =
      hours(local.tm_hour) + minutes(local.tm_min) + std::chrono::seconds(local.tm_sec) +
      (fraction.count() < 0 ? fraction + std::chrono::seconds(1) : fraction);
  return steadyNow - sinceMidnight;
}

/// One client connection: a socket and the session that speaks for it.
/// Owned by the server's map; asynchronous handlers hold it alive until they
/// have run. detach() (server destroyed) drops the session at once, so a
/// connection never outlives the frame source it listens to.
class BodyModelServer::Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(BodyModelServer& server, ip::tcp::socket socket, std::uint32_t id, bool refusing)
      : server_(&server),
        runner_(server.runner_),
        socket_(std::move(socket)),
        id_(id),
        refusing_(refusing),
        linger_(server.runner_) {
    error_code ignored;
    const auto remote = socket_.remote_endpoint(ignored);
    peer_ = ignored ? "unknown peer" : endpointText(remote);
  }

  /// Starts the session; a refused connection only gets its ERROR.
  void start(std::optional<std::string> refusal) {
    session_ = std::make_unique<bms::ServerSession>(
        runner_, server_->source_, server_->config_.session, id_, [this] { kick(); });
    session_->setAdmission([this]() -> std::optional<std::string> {
      return server_ ? server_->admit(id_) : std::nullopt;
    });
    if (refusal) {
      session_->close(bms::ErrorCode::ServerFull, *refusal);
      return;
    }
    read();
  }

  /// Ends the session with `code` (e.g. shutting-down); it flushes and closes.
  void closeSession(bms::ErrorCode code, const std::string& reason) {
    if (session_ && open_) session_->close(code, reason);
  }

  void detach() {
    server_ = nullptr;
    open_ = false;
    linger_.cancel();
    session_.reset();
    error_code ignored;
    socket_.close(ignored);
  }

  [[nodiscard]] bool idle() const { return !writing_ && (!session_ || !session_->hasOutput()); }
  /// Has output to deliver and is not a slow reader (a write in flight for
  /// slowReaderAfter or longer): drained() waits for it.
  [[nodiscard]] bool holdsBack(Instant now) const {
    if (idle()) return false;
    return !writing_ || now < stallsAt();
  }
  /// When the write in flight makes this a slow reader.
  [[nodiscard]] Instant stallsAt() const {
    return writeStartedAt_ + server_->config_.slowReaderAfter;
  }
  [[nodiscard]] bool writing() const { return writing_; }
  [[nodiscard]] bool refusing() const { return refusing_; }
  [[nodiscard]] bool handshaking() const {
    return !refusing_ && open_ && session_ &&
           session_->state() == bms::ServerSession::State::AwaitingHello;
  }
  [[nodiscard]] bool active() const {
    return !refusing_ && open_ && session_ &&
           session_->state() == bms::ServerSession::State::Active;
  }
  [[nodiscard]] ClientInfo info() {
    ClientInfo info;
    info.id = id_;
    info.peer = peer_;
    if (session_) {
      info.state = session_->state();
      info.config = session_->config();
      info.stats = session_->stats();
      info.queuedRecords = session_->queuedRecords();
      info.queuedBytes = session_->queuedBytes() + inFlightBytes_;
    }
    info.kernelBytes = io::kernelSendQueue(socket_);
    return info;
  }

 private:
  void read() {
    if (reading_ || !open_) return;
    reading_ = true;
    socket_.async_read_some(boost::asio::buffer(readBuffer_),
                            [self = shared_from_this()](const error_code& error, std::size_t n) {
                              self->onRead(error, n);
                            });
  }

  void onRead(const error_code& error, std::size_t n) {
    reading_ = false;
    if (!open_ || !session_) return;
    if (error) {
      finish(error == boost::asio::error::eof ? "client closed the connection"
                                              : "read failed: " + error.message());
      return;
    }
    session_->feed(bytes::ByteSpan(readBuffer_.data(), n));
    serve();
  }

  /// The client's bytes, a budget at a time: after messagesPerTurn messages
  /// the rest waits for a posted turn, so other connections and the devices
  /// run in between. A client whose queue is full and whose socket is busy
  /// is not served (nor read) until a write completes.
  void serve() {
    serveQueued_ = false;
    if (!open_ || !session_ || session_->closing()) return;
    if (backpressured()) {
      paused_ = true;
      return;
    }
    const bool more = session_->serve(server_ ? server_->config_.messagesPerTurn : 1);
    if (!session_) return;  // detached meanwhile
    if (session_->stats().configurations != configurations_) {
      configurations_ = session_->stats().configurations;
      if (server_) {
        server_->emit({ServerEvent::Kind::Configured, id_, peer_, describe(session_->config())});
      }
    }
    if (session_->closing()) return;  // § 4.4: after ERROR the server reads nothing more
    if (more) {
      serveQueued_ = true;
      boost::asio::post(runner_.context(), [self = shared_from_this()] { self->serve(); });
      return;
    }
    read();
  }

  [[nodiscard]] bool backpressured() const { return writing_ && session_->queueFull(); }

  /// Called by the session whenever it has output or starts closing, and
  /// after every write: keeps exactly one write in flight.
  void kick() {
    if (!open_ || !session_) return;
    if (session_->closing() && !linger_.armed()) {
      linger_.armAfter(server_->config_.closeLinger,
                       [this] { finish(lastWords() + " (not read in time)"); });
    }
    if (writing_) return;
    if (session_->hasOutput()) {
      inFlight_ = session_->takeOutput(runner_.now(), server_->config_.writeBatch);
      buffers_.clear();
      inFlightBytes_ = 0;
      for (const auto& m : inFlight_) {
        buffers_.emplace_back(boost::asio::buffer(m));
        inFlightBytes_ += m.size();
      }
      writing_ = true;
      writeStartedAt_ = runner_.now();
      boost::asio::async_write(socket_, buffers_,
                               [self = shared_from_this()](const error_code& error, std::size_t) {
                                 self->onWritten(error);
                               });
    } else if (session_->closing()) {
      // The ERROR is out: close, outside the session's call stack.
      boost::asio::post(runner_.context(),
                        [self = shared_from_this()] { self->finish(self->lastWords()); });
    }
  }

  void onWritten(const error_code& error) {
    writing_ = false;
    inFlight_.clear();
    inFlightBytes_ = 0;
    if (!open_) return;
    if (error) {
      finish("write failed: " + error.message());
      return;
    }
    kick();
    if (paused_ && session_ && !backpressured() && !serveQueued_) {
      paused_ = false;
      serve();
    }
    if (server_) server_->checkDrained();
  }

  [[nodiscard]] std::string lastWords() const {
    const auto& reason = session_ ? session_->closeReason() : std::nullopt;
    if (!reason) return "closed";
    return std::string(bms::errorCodeName(reason->code)) + ": " + reason->reason;
  }

  void finish(const std::string& why) {
    if (!open_) return;
    const auto self = shared_from_this();  // the server's map may hold the last reference
    open_ = false;
    linger_.cancel();
    error_code ignored;
    socket_.shutdown(ip::tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    bms::SessionStats stats;
    if (session_) {
      if (!session_->closing()) session_->close(bms::ErrorCode::ShuttingDown, why);  // unsubscribes
      stats = session_->stats();
    }
    if (server_) server_->connectionClosed(id_, peer_, why, stats);
  }

  BodyModelServer* server_;
  io::RealtimeRunner& runner_;
  ip::tcp::socket socket_;
  std::uint32_t id_;
  bool refusing_;
  std::string peer_;
  std::unique_ptr<bms::ServerSession> session_;
  std::array<std::uint8_t, 4096> readBuffer_{};
  std::vector<bytes::Bytes> inFlight_;
  std::vector<boost::asio::const_buffer> buffers_;
  std::size_t inFlightBytes_ = 0;
  Instant writeStartedAt_{};
  bool writing_ = false;
  bool reading_ = false;
  bool paused_ = false;       ///< not served or read until a write completes
  bool serveQueued_ = false;  ///< a posted serve() turn is pending
  bool open_ = true;
  std::uint64_t configurations_ = 0;
  Timer linger_;
};

BodyModelServer::BodyModelServer(io::RealtimeRunner& runner, bms::FrameSource& source,
                                 ServerConfig config)
    : runner_(runner),
      source_(source),
      config_(std::move(config)),
      acceptor_(runner.context()),
      retryAccept_(runner),
      slowReaderCheck_(runner) {
  config_.writeBatch = std::max<std::size_t>(config_.writeBatch, 1);
  config_.messagesPerTurn = std::max<std::size_t>(config_.messagesPerTurn, 1);
  config_.maxHandshaking = std::max<std::size_t>(config_.maxHandshaking, 1);
}

BodyModelServer::~BodyModelServer() {
  alive_.reset();
  error_code ignored;
  acceptor_.close(ignored);
  for (auto& [id, connection] : connections_) connection->detach();
  connections_.clear();
}

Status BodyModelServer::start() {
  if (Status s = io::listenOn(acceptor_, config_.address, config_.port, config_.allowRemote,
                              "the Body Model Server (whoever connects reads the body data)");
      !s)
    return s;
  error_code error;
  const auto local = acceptor_.local_endpoint(error);
  port_ = local.port();
  bound_ = endpointText(local);
  accept();
  return Status::ok();
}

std::string BodyModelServer::endpoint() const {
  return bound_.empty() ? config_.address + ":" + std::to_string(port_) : bound_;
}

void BodyModelServer::accept() {
  acceptor_.async_accept(
      [this, alive = std::weak_ptr<int>(alive_)](const error_code& error, ip::tcp::socket socket) {
        if (alive.expired() || error == boost::asio::error::operation_aborted || stopping_) return;
        if (error) {
          // E.g. out of file descriptors: try again shortly rather than spin.
          retryAccept_.armAfter(std::chrono::milliseconds(100), [this] { accept(); });
          return;
        }
        onAccepted(std::move(socket));
        accept();
      });
}

void BodyModelServer::onAccepted(ip::tcp::socket socket) {
  ++totals_.accepted;
  error_code ignored;
  socket.set_option(ip::tcp::no_delay(true), ignored);
  if (config_.sendBufferBytes > 0) {
    socket.set_option(boost::asio::socket_base::send_buffer_size(config_.sendBufferBytes), ignored);
  }
  std::size_t active = 0;
  for (const auto& [id, connection] : connections_) active += connection->active() ? 1 : 0;
  const bool full = active >= config_.maxClients;
  if (full && refusing_ >= config_.maxClients) {
    ++totals_.refusedFull;  // a flood: no room even to say why
    socket.close(ignored);
    return;
  }
  const std::uint32_t id = nextId_++;
  auto connection = std::make_shared<Connection>(*this, std::move(socket), id, full);
  connections_.emplace(id, connection);
  if (full) {
    ++refusing_;
    ++totals_.refusedFull;
    connection->start("server full: it serves at most " + std::to_string(config_.maxClients) +
                      " clients");
    return;
  }
  makeRoomForHandshake();
  emit({ServerEvent::Kind::Connected, id, connection->info().peer, ""});
  connection->start(std::nullopt);
}

void BodyModelServer::makeRoomForHandshake() {
  // The newest connection is in the map already (not yet started).
  std::size_t waiting = 0;
  std::shared_ptr<Connection> oldest;
  for (const auto& [id, connection] : connections_) {
    if (!connection->handshaking()) continue;
    ++waiting;
    if (!oldest) oldest = connection;  // the map is in id order: the first is the oldest
  }
  if (waiting < config_.maxHandshaking || !oldest) return;
  ++totals_.evicted;
  oldest->closeSession(bms::ErrorCode::HandshakeTimeout,
                       "closed before its HELLO to make room for a newer connection: at most " +
                           std::to_string(config_.maxHandshaking) +
                           " connections may wait for their HELLO at once");
}

std::optional<std::string> BodyModelServer::admit(std::uint32_t id) const {
  std::size_t active = 0;
  for (const auto& [other, connection] : connections_) {
    if (other != id && connection->active()) ++active;
  }
  if (active < config_.maxClients) return std::nullopt;
  return "server full: it serves at most " + std::to_string(config_.maxClients) + " clients";
}

void BodyModelServer::connectionClosed(std::uint32_t id, const std::string& peer,
                                       const std::string& reason, const bms::SessionStats& stats) {
  const auto found = connections_.find(id);
  if (found == connections_.end()) return;
  if (found->second->refusing()) --refusing_;
  connections_.erase(found);
  ++totals_.closed;
  totals_.recordsMade += stats.recordsMade;
  totals_.recordsDropped += stats.recordsDropped;
  emit({ServerEvent::Kind::Closed, id, peer, reason + "; " + recordCounts(stats)});
  if (stopping_ && connections_.empty() && shutdownDone_) {
    boost::asio::post(runner_.context(), std::exchange(shutdownDone_, {}));
  }
  checkDrained();
}

void BodyModelServer::shutdown(std::string reason, std::function<void()> done) {
  stopping_ = true;
  error_code ignored;
  acceptor_.close(ignored);
  retryAccept_.cancel();
  shutdownDone_ = std::move(done);
  if (connections_.empty()) {
    if (shutdownDone_) boost::asio::post(runner_.context(), std::exchange(shutdownDone_, {}));
    return;
  }
  // Copy: closing may finish (and erase) a connection at once.
  const auto open = connections_;
  for (const auto& [id, connection] : open)
    connection->closeSession(bms::ErrorCode::ShuttingDown, reason);
}

std::vector<ClientInfo> BodyModelServer::clients() const {
  std::vector<ClientInfo> out;
  for (const auto& [id, connection] : connections_) {
    if (!connection->refusing()) out.push_back(connection->info());
  }
  return out;
}

ServerStats BodyModelServer::stats() const {
  ServerStats s = totals_;
  s.clients = connections_.size() - refusing_;
  for (const auto& [id, connection] : connections_) {
    const auto info = connection->info();
    s.recordsMade += info.stats.recordsMade;
    s.recordsDropped += info.stats.recordsDropped;
    s.handshaking += connection->handshaking() ? 1 : 0;
  }
  return s;
}

bool BodyModelServer::drained() const {
  const Instant now = runner_.now();
  for (const auto& [id, connection] : connections_) {
    if (connection->holdsBack(now)) return false;
  }
  return true;
}

void BodyModelServer::checkDrained() {
  if (!drainedHandler_) return;
  if (!drained()) {
    // A write still in flight at slowReaderAfter makes its client a slow
    // reader, and drained() may then be true: look again at that instant.
    std::optional<Instant> next;
    const Instant now = runner_.now();
    for (const auto& [id, connection] : connections_) {
      if (connection->writing() && connection->holdsBack(now) &&
          (!next || connection->stallsAt() < *next))
        next = connection->stallsAt();
    }
    if (next) slowReaderCheck_.armAt(*next, [this] { checkDrained(); });
    return;
  }
  boost::asio::post(runner_.context(), [this, alive = std::weak_ptr<int>(alive_)] {
    if (!alive.expired() && drainedHandler_) drainedHandler_();
  });
}

void BodyModelServer::emit(ServerEvent event) {
  if (eventHandler_) eventHandler_(event);
}

}  // namespace director::server
