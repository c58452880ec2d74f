// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bms_client.hpp: The Body Model Client of thesis 4.1.
#include "server/bms_client.hpp"

#include <array>
#include <charconv>
#include <limits>

#include "core/bms/session.hpp"
#include "io/async_writer.hpp"
#include "server/playback.hpp"

namespace director::server {

namespace ip = boost::asio::ip;
using boost::system::error_code;

std::string_view clientModeName(ClientMode mode) {
  switch (mode) {
    case ClientMode::Stream:
      return "stream";
    case ClientMode::Polled:
      return "polled";
    case ClientMode::DataFile:
      return "data-file";
  }
  return "stream";
}

std::optional<std::pair<std::string, std::uint16_t>> parseEndpoint(std::string_view text,
                                                                   std::string* error,
                                                                   bool allowAnyPort) {
  auto fail = [&](std::string why) -> std::optional<std::pair<std::string, std::uint16_t>> {
    if (error) *error = std::move(why);
    return std::nullopt;
  };
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size()) {
    return fail("'" + std::string(text) + "' is not HOST:PORT (e.g. 127.0.0.1:7700)");
  }
  std::string host(text.substr(0, colon));
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  const std::string_view portText = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(portText.data(), portText.data() + portText.size(), port);
  if (ec != std::errc{} || end != portText.data() + portText.size() ||
      (port == 0 && !allowAnyPort) || port > 65535) {
    return fail("'" + std::string(portText) + "' is not a TCP port (" +
                (allowAnyPort ? "0 for any free port, or 1-65535" : "1-65535") + ")");
  }
  return std::make_pair(host, static_cast<std::uint16_t>(port));
}

namespace {

/// Stream and polled modes: a TCP connection to a Body Model Server.
class TcpClient final : public BodyModelClient {
 public:
  static constexpr std::size_t kMaxWaitingPolls = 64;

  TcpClient(io::RealtimeRunner& runner, std::string host, std::uint16_t port,
            const ClientOptions& options, Handlers handlers)
      : runner_(runner),
        host_(std::move(host)),
        port_(port),
        options_(options),
        user_(std::move(handlers)),
        session_(options.config, wrap(user_)),
        socket_(runner.context()),
        resolver_(runner.context()),
        writer_(
            socket_,
            [this](const error_code& e) { lost("writing to the server failed: " + e.message()); }),
        handshakeTimer_(runner),
        idleTimer_(runner) {}

  ~TcpClient() override {
    alive_.reset();
    closeSocket();
  }

  void connect() {
    if (options_.handshakeTimeout > Duration::zero()) {
      handshakeTimer_.armAfter(options_.handshakeTimeout, [this] {
        const std::string limit = formatDuration(options_.handshakeTimeout);
        session_.abort(
            Status(Errc::Timeout,
                   connected_ ? "no WELCOME from " + source() + " within " + limit +
                                    " (connected, but it does not answer HELLO: is it a Body Model "
                                    "Server?)"
                              : "could not connect to " + source() + " within " + limit));
      });
    }
    resolver_.async_resolve(
        host_, std::to_string(port_),
        [this, alive = std::weak_ptr<int>(alive_)](const error_code& error,
                                                   ip::tcp::resolver::results_type results) {
          if (alive.expired() || !open_) return;
          if (error) return lost("cannot resolve " + host_ + ": " + error.message());
          endpoints_.assign(results.begin(), results.end());
          tryConnect(0, error_code{});
        });
  }

  [[nodiscard]] ClientMode mode() const override {
    return session_.requested().mode == bms::Mode::Polled ? ClientMode::Polled : ClientMode::Stream;
  }
  void poll() override {
    // A server that reads nothing (or a connection not up yet) makes POLLs
    // wait here: beyond kMaxWaitingPolls of them, one more asks nothing new.
    if (writer_.backlog() + early_.size() >= kMaxWaitingPolls * bms::kHeaderSize) return;
    send(bms::ClientSession::poll());
  }
  void reconfigure(const bms::SessionConfig& config) override { send(session_.configure(config)); }
  void close() override {
    open_ = false;
    handshakeTimer_.cancel();
    idleTimer_.cancel();
    closeSocket();
  }
  [[nodiscard]] const bms::ClientSession& session() const override { return session_; }
  [[nodiscard]] std::string source() const override { return host_ + ":" + std::to_string(port_); }

 private:
  Handlers wrap(const Handlers& user) {
    Handlers h = user;
    h.welcome = [this](const bms::Welcome& w) {
      handshakeTimer_.cancel();
      if (options_.idleTimeout > Duration::zero()) armIdle();
      if (user_.welcome) user_.welcome(w);
    };
    h.ended = [this](const Status& status) {
      open_ = false;
      handshakeTimer_.cancel();
      idleTimer_.cancel();
      closeSocket();
      if (user_.ended) user_.ended(status);
    };
    return h;
  }

  /// Connects to endpoints_[i], or says why the last one failed. The
  /// receive buffer is set on the socket before it connects, so the TCP
  /// window is sized by it from the first byte.
  void tryConnect(std::size_t i, const error_code& last) {
    if (i >= endpoints_.size()) {
      return lost("cannot connect to " + source() + ": " +
                  (last ? last.message() : std::string("no address")));
    }
    error_code ignored;
    socket_.close(ignored);
    socket_.open(endpoints_[i].endpoint().protocol(), ignored);
    if (options_.receiveBufferBytes > 0) {
      socket_.set_option(boost::asio::socket_base::receive_buffer_size(options_.receiveBufferBytes),
                         ignored);
    }
    socket_.async_connect(endpoints_[i].endpoint(),
                          [this, i, alive = std::weak_ptr<int>(alive_)](const error_code& e) {
                            if (alive.expired() || !open_) return;
                            if (e) return tryConnect(i + 1, e);
                            onConnected();
                          });
  }

  /// The idle deadline moves with every read; the timer only fires at the
  /// last one, so a read costs no re-arming.
  void armIdle() {
    idleTimer_.armAt(lastHeard_ + options_.idleTimeout, [this] {
      if (runner_.now() < lastHeard_ + options_.idleTimeout) return armIdle();
      session_.abort(Status(Errc::Timeout, "nothing from " + source() + " for " +
                                               formatDuration(options_.idleTimeout)));
    });
  }

  void onConnected() {
    error_code ignored;
    socket_.set_option(ip::tcp::no_delay(true), ignored);
    connected_ = true;
    writer_.send(session_.hello());
    if (!early_.empty()) writer_.send(std::exchange(early_, {}));
    read();
  }

  void send(const bytes::Bytes& message) {
    if (!open_) return;
    if (!connected_) {
      early_.insert(early_.end(), message.begin(), message.end());  // before the connection is up
      return;
    }
    writer_.send(message);
  }

  void read() {
    socket_.async_read_some(
        boost::asio::buffer(buffer_),
        [this, alive = std::weak_ptr<int>(alive_)](const error_code& error, std::size_t n) {
          if (alive.expired() || !open_) return;
          if (error) {
            return lost(error == boost::asio::error::eof
                            ? "the server closed the connection"
                            : "reading from the server failed: " + error.message());
          }
          lastHeard_ = runner_.now();
          session_.onBytes(bytes::ByteSpan(buffer_.data(), n), lastHeard_);
          if (open_) read();
        });
  }

  void lost(const std::string& why) { session_.abort(Status(Errc::Closed, why)); }

  void closeSocket() {
    error_code ignored;
    resolver_.cancel();
    socket_.shutdown(ip::tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

  io::RealtimeRunner& runner_;
  std::string host_;
  std::uint16_t port_;
  ClientOptions options_;
  Handlers user_;
  bms::ClientSession session_;
  ip::tcp::socket socket_;
  ip::tcp::resolver resolver_;
  io::detail::AsyncWriter<ip::tcp::socket> writer_;
  Timer handshakeTimer_;
  Timer idleTimer_;
  Instant lastHeard_{};
  std::vector<ip::tcp::resolver::results_type::value_type> endpoints_;
  std::array<std::uint8_t, 16 * 1024> buffer_{};
  bytes::Bytes early_;
  bool open_ = true;
  bool connected_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

/// Data-file mode: the recording behind an in-process server session.
class FileClient final : public BodyModelClient {
 public:
  FileClient(io::RealtimeRunner& runner, std::string path, const bms::SessionConfig& config,
             Handlers handlers)
      : runner_(runner),
        path_(std::move(path)),
        user_(std::move(handlers)),
        session_(config, wrap(user_)) {}

  ~FileClient() override { alive_.reset(); }

  Status open(double speed) {
    Status status;
    playback_ = PlaybackSource::open(runner_, path_, PlaybackOptions{speed, false}, status);
    if (!playback_) return status;
    bms::SessionLimits limits;
    limits.maxRateMilliHz = std::numeric_limits<std::uint32_t>::max();  // no server to protect
    server_ = std::make_unique<bms::ServerSession>(runner_, *playback_, limits, 1,
                                                   [this] { scheduleDrain(); });
    playback_->setReady([this] { return !drainPosted_ && server_ && !server_->hasOutput(); });
    playback_->setEndHandler([this](const std::optional<std::string>& problem) {
      endProblem_ = problem;
      damaged_ = playback_->damaged();
      if (server_) server_->close(bms::ErrorCode::ShuttingDown, "end of recording " + path_);
    });
    server_->onBytes(session_.hello());
    if (server_->closing()) return Status::ok();  // e.g. parts not in the file: `ended` tells
    playback_->start();
    return Status::ok();
  }

  [[nodiscard]] ClientMode mode() const override { return ClientMode::DataFile; }
  void poll() override {
    if (server_ && !closed_) server_->onBytes(bms::ClientSession::poll());
  }
  void reconfigure(const bms::SessionConfig& config) override {
    if (server_ && !closed_) server_->onBytes(session_.configure(config));
  }
  void close() override {
    closed_ = true;
    // Not here: close() may come from inside a handler called by drain().
    boost::asio::post(runner_.context(), [this, alive = std::weak_ptr<int>(alive_)] {
      if (alive.expired()) return;
      server_.reset();
      playback_.reset();
    });
  }
  [[nodiscard]] const bms::ClientSession& session() const override { return session_; }
  [[nodiscard]] std::string source() const override { return path_; }
  [[nodiscard]] bool sourceDamaged() const override { return damaged_; }

 private:
  Handlers wrap(const Handlers& user) {
    Handlers h = user;
    h.ended = [this](const Status& status) {
      if (closed_) return;
      closed_ = true;
      Status shown = status;
      const auto& error = session_.serverError();
      if (error && error->code == bms::ErrorCode::ShuttingDown && playback_ &&
          playback_->finished()) {
        // The file ran out: say so plainly, with any torn tail.
        shown = Status(Errc::Closed, "end of recording " + path_ +
                                         (endProblem_ ? " (" + *endProblem_ + ")" : ""));
      }
      if (user_.ended) user_.ended(shown);
    };
    return h;
  }

  void scheduleDrain() {
    if (drainPosted_) return;
    drainPosted_ = true;
    boost::asio::post(runner_.context(), [this, alive = std::weak_ptr<int>(alive_)] {
      if (!alive.expired()) drain();
    });
  }

  void drain() {
    drainPosted_ = false;
    if (!server_ || closed_) return;
    for (const auto& message :
         server_->takeOutput(runner_.now(), std::numeric_limits<std::size_t>::max())) {
      if (closed_) return;
      session_.onBytes(message, runner_.now());
    }
    if (!closed_ && playback_) playback_->resume();
  }

  io::RealtimeRunner& runner_;
  std::string path_;
  Handlers user_;
  bms::ClientSession session_;
  std::unique_ptr<PlaybackSource> playback_;
  std::unique_ptr<bms::ServerSession> server_;
  std::optional<std::string> endProblem_;
  bool damaged_ = false;
  bool drainPosted_ = false;
  bool closed_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace

std::unique_ptr<BodyModelClient> BodyModelClient::open(io::RealtimeRunner& runner,
                                                       const ClientOptions& options,
                                                       Handlers handlers, Status& status) {
  if (!options.file.empty()) {
    auto client =
        std::make_unique<FileClient>(runner, options.file, options.config, std::move(handlers));
    status = client->open(options.fileSpeed);
    if (!status) return nullptr;
    return client;
  }
  std::string error;
  const auto endpoint = parseEndpoint(options.connect, &error);
  if (!endpoint) {
    status = {Errc::InvalidArgument, error};
    return nullptr;
  }
  auto client = std::make_unique<TcpClient>(runner, endpoint->first, endpoint->second, options,
                                            std::move(handlers));
  client->connect();
  status = Status::ok();
  return client;
}

}  // namespace director::server
