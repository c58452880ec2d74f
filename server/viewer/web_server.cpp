// SPDX-License-Identifier: MIT
/// @file
/// @brief The Beast HTTP and WebSocket server: the page's static files with their types, the stream
///        path upgraded, one write in flight per connection with an ordered bounded queue and
///        latest-wins slots (web_server.hpp).
#include "server/viewer/web_server.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>

#include "io/asio.hpp"  // first: Boost 1.74 Asio needs <utility> under C++20 (io/asio.hpp)
#include "io/tcp.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace director::viewer {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

namespace {

constexpr auto kHttpTimeout = std::chrono::seconds(30);
constexpr std::size_t kHeaderLimit = 16u << 10;
/// The page may load and connect to nothing but this server.
constexpr std::string_view kContentSecurityPolicy =
    "default-src 'self'; script-src 'self'; connect-src 'self'; img-src 'self' data:; "
    "style-src 'self' 'unsafe-inline'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

std::string_view sv(beast::string_view s) {
  return {s.data(), s.size()};
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool isLoopbackAddress(const std::string& address) {
  boost::system::error_code error;
  const auto a = boost::asio::ip::make_address(address, error);
  return !error && io::isLoopback(a);
}

}  // namespace

std::string_view mimeTypeOf(std::string_view path) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 10> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".map", "application/json"},
  }};
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  const std::string_view ext = path.substr(dot);
  for (const auto& [e, type] : kTypes) {
    if (iequals(e, ext)) return type;
  }
  return {};
}

std::optional<std::filesystem::path> resolveTarget(const std::filesystem::path& root,
                                                   std::string_view target) {
  target = target.substr(0, std::min(target.find('?'), target.find('#')));
  if (target.empty() || target.front() != '/') return std::nullopt;
  for (const char c : target) {
    if (c == '\\' || c == '%' || static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      return std::nullopt;
  }
  std::string relative(target.substr(1));
  if (relative.empty() || relative.back() == '/') relative += "index.html";
  // Every segment must be a plain name: no "", ".", ".." or hidden files.
  std::size_t begin = 0;
  while (begin <= relative.size()) {
    const std::size_t end = std::min(relative.find('/', begin), relative.size());
    const std::string_view segment(relative.data() + begin, end - begin);
    if (segment.empty() || segment.front() == '.') return std::nullopt;
    begin = end + 1;
  }
  if (mimeTypeOf(relative).empty()) return std::nullopt;
  return root / relative;
}

bool isLoopbackHost(std::string_view host) {
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string_view::npos) return false;
    const std::string_view rest = name.substr(close + 1);
    if (!rest.empty() && rest.front() != ':') return false;
    name = name.substr(1, close - 1);
  } else if (const auto colon = name.rfind(':'); colon != std::string_view::npos) {
    name = name.substr(0, colon);
  }
  if (iequals(name, "localhost")) return true;
  return isLoopbackAddress(std::string(name));
}

namespace {

class WsSession;
class HttpSession;

}  // namespace

struct WebServer::Shared {
  Shared(io::RealtimeRunner& r, WebServerConfig c)
      : runner(r),
        config(std::move(c)),
        acceptor(r.context()),
        checkHost(isLoopbackAddress(config.address) || config.address == "localhost") {}

  io::RealtimeRunner& runner;
  WebServerConfig config;
  tcp::acceptor acceptor;
  bool checkHost;
  std::map<ConnectionId, std::shared_ptr<WsSession>> sessions;
  std::vector<std::weak_ptr<HttpSession>> http;
  std::function<void(ConnectionId)> onOpen;
  std::function<void(ConnectionId, std::string_view)> onMessage;
  std::function<void(ConnectionId)> onClose;
  WriteObserver observer;
  WebServerStats stats;
  ConnectionId next = 1;
  bool stopped = false;

  void opened(ConnectionId id);
  void closed(ConnectionId id);
};

namespace {

/// One WebSocket connection: one write in flight, an ordered queue and the
/// latest slots (web_server.hpp § Backpressure).
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, std::weak_ptr<WebServer::Shared> shared, ConnectionId id,
            const WebServerConfig& config)
      : ws_(std::move(socket)),
        shared_(std::move(shared)),
        id_(id),
        maxMessages_(config.maxQueuedMessages),
        maxBytes_(config.maxQueuedBytes),
        maxRead_(config.maxRequestBytes) {}

  void run(http::request<http::string_body> request) {
    request_ = std::move(request);
    // The WebSocket stream keeps its own timeouts (handshake, idle pings).
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "director"); }));
    ws_.read_message_max(maxRead_);
    ws_.async_accept(
        request_, [self = shared_from_this()](beast::error_code error) { self->onAccept(error); });
  }

  void send(Message m) {
    if (!open_) return;
    queuedBytes_ += m->size();
    queue_.push_back(std::move(m));
    while (queue_.size() > maxMessages_ || (queuedBytes_ > maxBytes_ && queue_.size() > 1)) {
      queuedBytes_ -= queue_.front()->size();
      queue_.pop_front();
      if (auto s = shared_.lock()) ++s->stats.queuedDropped;
    }
    pump();
  }

  void sendLatest(std::size_t slot, Message m) {
    if (!open_ || slot >= kLatestSlots) return;
    if (latest_[slot]) {
      if (auto s = shared_.lock()) ++s->stats.latestReplaced;
    }
    latest_[slot] = std::move(m);
    pump();
  }

  void close() {
    open_ = false;
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  void onAccept(beast::error_code error) {
    auto s = shared_.lock();
    if (!s) return;
    if (error) {
      ++s->stats.connectionsRefused;
      s->closed(id_);
      return;
    }
    open_ = true;
    ++s->stats.connectionsAccepted;
    read();
    s->opened(id_);
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->onRead(error);
    });
  }

  void onRead(beast::error_code error) {
    auto s = shared_.lock();
    if (!s) return;
    if (error) {
      finish(*s);
      return;
    }
    ++s->stats.messagesReceived;
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    if (s->onMessage) s->onMessage(id_, text);
    if (open_) read();
  }

  void pump() {
    if (writing_ || !open_) return;
    if (!queue_.empty()) {
      current_ = std::move(queue_.front());
      queue_.pop_front();
      queuedBytes_ -= current_->size();
    } else {
      const auto next = std::find_if(latest_.begin(), latest_.end(),
                                     [](const Message& m) { return m != nullptr; });
      if (next == latest_.end()) return;
      current_ = std::move(*next);
      next->reset();
    }
    writing_ = true;
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(*current_),
                    [self = shared_from_this()](beast::error_code error, std::size_t n) {
                      self->onWrite(error, n);
                    });
  }

  void onWrite(beast::error_code error, std::size_t n) {
    writing_ = false;
    auto s = shared_.lock();
    if (!s) return;
    if (error) {
      finish(*s);
      return;
    }
    ++s->stats.messagesSent;
    s->stats.bytesSent += n;
    if (s->observer) s->observer(id_, current_, s->runner.now());
    current_.reset();
    pump();
  }

  void finish(WebServer::Shared& s) {
    if (finished_) return;
    finished_ = true;
    open_ = false;
    queue_.clear();
    for (auto& m : latest_) m.reset();
    s.closed(id_);  // may drop the last reference held by the server
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::weak_ptr<WebServer::Shared> shared_;
  ConnectionId id_;
  std::size_t maxMessages_, maxBytes_, maxRead_;
  http::request<http::string_body> request_;
  beast::flat_buffer in_;
  std::deque<Message> queue_;
  std::size_t queuedBytes_ = 0;
  std::array<Message, kLatestSlots> latest_{};
  Message current_;
  bool open_ = false;
  bool writing_ = false;
  bool finished_ = false;
};

/// One HTTP connection: files, or the upgrade to the WebSocket.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::weak_ptr<WebServer::Shared> shared)
      : stream_(std::move(socket)), shared_(std::move(shared)) {}

  void run() { read(); }
  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

 private:
  void read() {
    auto s = shared_.lock();
    if (!s) return;
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    parser_->body_limit(s->config.maxRequestBytes);
    stream_.expires_after(kHttpTimeout);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code error, std::size_t) { self->onRead(error); });
  }

  void onRead(beast::error_code error) {
    auto s = shared_.lock();
    if (!s) return;
    if (error == http::error::end_of_stream || error == beast::error::timeout ||
        error == boost::asio::error::operation_aborted || error == boost::asio::error::eof ||
        error == boost::asio::error::connection_reset) {
      close();
      return;
    }
    if (error) {  // malformed or too large: answer once, then close
      ++s->stats.httpRequests;
      const bool tooLarge = error == http::error::body_limit || error == http::error::header_limit;
      respond(*s, tooLarge ? http::status::payload_too_large : http::status::bad_request,
              tooLarge ? "request too large\n" : "malformed request: " + error.message() + "\n", 11,
              false);
      return;
    }
    http::request<http::string_body> req = parser_->release();
    ++s->stats.httpRequests;
    const unsigned version = req.version();
    if (s->checkHost && !isLoopbackHost(sv(req[http::field::host]))) {
      respond(*s, http::status::forbidden,
              "the viewer serves only loopback host names (localhost, 127.0.0.1)\n", version,
              false);
      return;
    }
    const std::string_view target = sv(req.target());
    if (target.substr(0, target.find('?')) == s->config.streamPath) {
      upgrade(*s, std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      respond(*s, http::status::method_not_allowed, "only GET and HEAD\n", version,
              req.keep_alive(), "GET, HEAD");
      return;
    }
    const auto path = resolveTarget(s->config.root, target);
    std::string body;
    if (path && readFile(*path, body)) {
      auto res = std::make_shared<http::response<http::string_body>>(http::status::ok, version);
      decorate(*res);
      res->set(http::field::content_type, std::string(mimeTypeOf(path->string())));
      res->keep_alive(req.keep_alive());
      if (req.method() == http::verb::head) {
        res->content_length(body.size());
      } else {
        res->body() = std::move(body);
        res->prepare_payload();
      }
      write(std::move(res));
      return;
    }
    respond(*s, http::status::not_found, "not found\n", version, req.keep_alive());
  }

  void upgrade(WebServer::Shared& s, http::request<http::string_body> req) {
    const unsigned version = req.version();
    if (!websocket::is_upgrade(req)) {
      respond(s, http::status::upgrade_required, "this path is the viewer's WebSocket\n", version,
              false);
      return;
    }
    const auto origin = req[http::field::origin];
    if (!origin.empty() &&
        !iequals(sv(origin), "http://" + std::string(sv(req[http::field::host])))) {
      respond(s, http::status::forbidden, "WebSocket from another origin refused\n", version,
              false);
      return;
    }
    if (s.sessions.size() >= s.config.maxConnections) {
      ++s.stats.connectionsRefused;
      respond(s, http::status::service_unavailable,
              "too many viewer connections (" + std::to_string(s.config.maxConnections) + ")\n",
              version, false);
      return;
    }
    const ConnectionId id = s.next++;
    if (s.config.socketSendBuffer > 0) {
      beast::error_code ignored;
      stream_.socket().set_option(
          boost::asio::socket_base::send_buffer_size(static_cast<int>(s.config.socketSendBuffer)),
          ignored);
    }
    auto session = std::make_shared<WsSession>(stream_.release_socket(), shared_, id, s.config);
    s.sessions.emplace(id, session);
    session->run(std::move(req));
  }

  static bool readFile(const std::filesystem::path& path, std::string& out) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
  }

  template <class Response>
  static void decorate(Response& res) {
    res.set(http::field::server, "director");
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.set("Content-Security-Policy", std::string(kContentSecurityPolicy));
  }

  void respond(WebServer::Shared& s, http::status status, std::string text, unsigned version,
               bool keepAlive, std::string_view allow = {}) {
    ++s.stats.httpRefused;
    auto res = std::make_shared<http::response<http::string_body>>(status, version);
    decorate(*res);
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    if (!allow.empty()) res->set(http::field::allow, std::string(allow));
    res->keep_alive(keepAlive);
    res->body() = std::move(text);
    res->prepare_payload();
    write(std::move(res));
  }

  void write(std::shared_ptr<http::response<http::string_body>> res) {
    stream_.expires_after(kHttpTimeout);
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code error, std::size_t) {
                        if (error || res->need_eof()) {
                          self->close();
                          return;
                        }
                        self->read();
                      });
  }

  beast::tcp_stream stream_;
  std::weak_ptr<WebServer::Shared> shared_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void WebServer::Shared::opened(ConnectionId id) {
  if (onOpen) onOpen(id);
}

void WebServer::Shared::closed(ConnectionId id) {
  const auto it = sessions.find(id);
  if (it == sessions.end()) return;
  const std::shared_ptr<WsSession> keep = it->second;  // alive until its handler returns
  sessions.erase(it);
  if (onClose) onClose(id);
}

namespace {

void acceptLoop(const std::shared_ptr<WebServer::Shared>& shared) {
  shared->acceptor.async_accept([weak = std::weak_ptr<WebServer::Shared>(shared)](
                                    beast::error_code error, tcp::socket socket) {
    auto s = weak.lock();
    if (!s || s->stopped || !s->acceptor.is_open()) return;
    if (!error) {
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      auto session = std::make_shared<HttpSession>(std::move(socket), weak);
      std::erase_if(s->http, [](const std::weak_ptr<HttpSession>& w) { return w.expired(); });
      s->http.push_back(session);
      session->run();
    }
    acceptLoop(s);
  });
}

}  // namespace

WebServer::WebServer(io::RealtimeRunner& runner, WebServerConfig config)
    : runner_(runner),
      config_(std::move(config)),
      shared_(std::make_shared<Shared>(runner_, config_)) {}

WebServer::~WebServer() {
  stop();
}

Status WebServer::start() {
  std::error_code fsError;
  if (!std::filesystem::is_regular_file(config_.root / "index.html", fsError)) {
    return {Errc::InvalidArgument,
            "viewer: no index.html in '" + config_.root.string() +
                "' (the page files: build/web after a build, or --web-root DIR)"};
  }
  if (shared_->acceptor.is_open() || shared_->stopped)
    return {Errc::Busy, "viewer: start() once per server"};
  // The one listening rule (io::listenAddress, docs/limits.md "Exposure").
  if (Status s = io::listenOn(shared_->acceptor, config_.address, config_.port,
                              config_.allowRemote,
                              "the viewer page (the body data and the bee's frames; typed "
                              "utterances drive the controller)");
      !s) {
    return {s.code(), "viewer: " + s.reason()};
  }
  acceptLoop(shared_);
  return Status::ok();
}

void WebServer::stop() {
  if (shared_->stopped) return;
  shared_->stopped = true;
  beast::error_code ignored;
  shared_->acceptor.close(ignored);
  const auto sessions = shared_->sessions;  // close() may re-enter closed()
  for (const auto& [id, session] : sessions) session->close();
  shared_->sessions.clear();
  for (const auto& w : shared_->http) {
    if (const auto h = w.lock()) h->close();
  }
  shared_->http.clear();
}

std::uint16_t WebServer::port() const {
  beast::error_code error;
  const auto ep = shared_->acceptor.local_endpoint(error);
  return error ? 0 : ep.port();
}

std::string WebServer::url() const {
  beast::error_code error;
  const auto ep = shared_->acceptor.local_endpoint(error);
  if (error) return {};
  const std::string host =
      ep.address().is_v6() ? "[" + ep.address().to_string() + "]" : ep.address().to_string();
  return "http://" + host + ":" + std::to_string(ep.port()) + "/";
}

void WebServer::setOpenHandler(std::function<void(ConnectionId)> handler) {
  shared_->onOpen = std::move(handler);
}
void WebServer::setMessageHandler(std::function<void(ConnectionId, std::string_view)> handler) {
  shared_->onMessage = std::move(handler);
}
void WebServer::setCloseHandler(std::function<void(ConnectionId)> handler) {
  shared_->onClose = std::move(handler);
}
void WebServer::setWriteObserver(WriteObserver observer) {
  shared_->observer = std::move(observer);
}

void WebServer::send(ConnectionId connection, Message message) {
  if (const auto it = shared_->sessions.find(connection); it != shared_->sessions.end())
    it->second->send(std::move(message));
}

void WebServer::broadcast(const Message& message) {
  for (const auto& [id, session] : shared_->sessions) session->send(message);
}

void WebServer::sendLatest(ConnectionId connection, std::size_t slot, Message message) {
  if (const auto it = shared_->sessions.find(connection); it != shared_->sessions.end())
    it->second->sendLatest(slot, std::move(message));
}

void WebServer::broadcastLatest(std::size_t slot, const Message& message) {
  for (const auto& [id, session] : shared_->sessions) session->sendLatest(slot, message);
}

WebServerStats WebServer::stats() const {
  WebServerStats s = shared_->stats;
  s.connectionsOpen = shared_->sessions.size();
  return s;
}

}  // namespace director::viewer
