// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer's HTTP and WebSocket server on loopback, with Beast clients on the same
///        runner: the page's files with their types and policy, paths and hosts refused, the hello
///        and a late joiner's catch-up, requests answered (and bad ones refused while the
///        connection goes on), typed utterances to the callback, and a reader that stops reading
///        getting the newest frame, never a backlog. Waits on events with deadlines.
#include <gtest/gtest.h>

#include <deque>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "io/asio.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "server/viewer/viewer_server.hpp"

namespace director::viewer {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;
using Json = nlohmann::json;
using namespace std::chrono_literals;

struct HttpResult {
  bool done = false;
  beast::error_code error;
  http::response<http::string_body> response;
};

/// One request on a fresh connection, answered within 5 s.
HttpResult request(io::RealtimeRunner& runner, std::uint16_t port, http::verb verb,
                   const std::string& target, const std::string& host = "") {
  auto stream = std::make_shared<beast::tcp_stream>(runner.context());
  auto req = std::make_shared<http::request<http::string_body>>(verb, target, 11);
  req->set(http::field::host, host.empty() ? "127.0.0.1:" + std::to_string(port) : host);
  auto buffer = std::make_shared<beast::flat_buffer>();
  auto result = std::make_shared<HttpResult>();
  stream->connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
  http::async_write(*stream, *req, [=](beast::error_code e, std::size_t) {
    if (e) {
      result->error = e;
      result->done = true;
      return;
    }
    // A HEAD response has no body: tell the parser.
    auto parser = std::make_shared<http::response_parser<http::string_body>>();
    parser->skip(req->method() == http::verb::head);
    http::async_read(*stream, *buffer, *parser, [=](beast::error_code e2, std::size_t) {
      result->error = e2;
      result->response = parser->release();
      result->done = true;
    });
  });
  runner.runUntil([&] { return result->done; }, 5s);
  return *result;
}

/// A WebSocket client on the runner that reads every message (unless
/// told not to) into `messages`.
class Client {
 public:
  Client(io::RealtimeRunner& runner, std::uint16_t port, std::string origin = {},
         bool readAll = true)
      : runner_(runner), ws_(runner.context()), reading_(readAll) {
    beast::get_lowest_layer(ws_).connect(
        tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
    if (!origin.empty()) {
      ws_.set_option(websocket::stream_base::decorator(
          [origin](websocket::request_type& r) { r.set(http::field::origin, origin); }));
    }
    bool done = false;
    ws_.async_handshake("127.0.0.1:" + std::to_string(port), "/stream", [&](beast::error_code e) {
      handshake = e;
      done = true;
    });
    runner_.runUntil([&] { return done; }, 5s);
    if (!handshake && reading_) read();
  }
  ~Client() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
    runner_.runUntil([] { return false; }, 10ms);  // let the cancelled handlers run
  }

  void send(const std::string& text) {
    auto m = std::make_shared<std::string>(text);
    outbox_.push_back(m);
    if (outbox_.size() == 1) write();
  }
  /// The next message (waiting up to `timeout`), parsed.
  std::optional<Json> next(std::chrono::milliseconds timeout = 5000ms) {
    runner_.runUntil([&] { return !messages.empty() || closed; }, timeout);
    if (messages.empty()) return std::nullopt;
    Json j = Json::parse(messages.front());
    messages.pop_front();
    return j;
  }
  /// The next message of `type`, skipping others.
  std::optional<Json> nextOf(const std::string& type, std::chrono::milliseconds timeout = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto m = next(std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now()));
      if (!m) return std::nullopt;
      if ((*m)["type"] == type) return m;
    }
    return std::nullopt;
  }
  void startReading() {
    if (reading_) return;
    reading_ = true;
    read();
  }

  beast::error_code handshake;
  std::deque<std::string> messages;
  bool closed = false;

 private:
  void read() {
    ws_.async_read(buffer_, [this](beast::error_code e, std::size_t) {
      if (e) {
        closed = true;
        return;
      }
      messages.push_back(beast::buffers_to_string(buffer_.data()));
      buffer_.consume(buffer_.size());
      read();
    });
  }
  void write() {
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(*outbox_.front()), [this](beast::error_code, std::size_t) {
      outbox_.pop_front();
      if (!outbox_.empty()) write();
    });
  }

  io::RealtimeRunner& runner_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<std::string>> outbox_;
  bool reading_;
};

struct Served {
  explicit Served(ViewerMode mode = ViewerMode::Live, std::size_t maxConnections = 32) {
    ViewerConfig c;
    c.web.root = DIRECTOR_WEB_ROOT;
    c.web.maxConnections = maxConnections;
    c.hello = {mode, "test", 60.0};
    viewer = std::make_unique<ViewerServer>(runner, c);
    const Status s = viewer->start();
    EXPECT_TRUE(s) << s.toString();
  }
  std::uint16_t port() const { return viewer->port(); }
  io::RealtimeRunner runner;
  std::unique_ptr<ViewerServer> viewer;
};

TEST(ViewerServer, ServesThePageAndItsLibrariesWithTheirTypesAndPolicy) {
  Served s;
  EXPECT_EQ(s.viewer->url(), "http://127.0.0.1:" + std::to_string(s.port()) + "/");
  const auto page = request(s.runner, s.port(), http::verb::get, "/");
  ASSERT_TRUE(page.done && !page.error) << page.error.message();
  EXPECT_EQ(page.response.result(), http::status::ok);
  EXPECT_EQ(page.response[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_NE(page.response.body().find("viewer.js"), std::string::npos);
  const std::string csp(page.response["Content-Security-Policy"]);
  EXPECT_NE(csp.find("default-src 'self'"), std::string::npos);
  EXPECT_NE(csp.find("connect-src 'self'"), std::string::npos);
  const auto three = request(s.runner, s.port(), http::verb::get, "/lib/three.module.js?v=1");
  EXPECT_EQ(three.response.result(), http::status::ok);
  EXPECT_EQ(three.response[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_GT(three.response.body().size(), 100000U);
  const auto head = request(s.runner, s.port(), http::verb::head, "/style.css");
  EXPECT_EQ(head.response.result(), http::status::ok);
  EXPECT_EQ(head.response[http::field::content_type], "text/css; charset=utf-8");
  EXPECT_EQ(std::stoul(std::string(head.response[http::field::content_length])),
            std::filesystem::file_size(std::filesystem::path(DIRECTOR_WEB_ROOT) / "style.css"));
  EXPECT_TRUE(head.response.body().empty());
}

TEST(ViewerServer, RefusesPathsMethodsAndHostsItDoesNotServe) {
  Served s;
  for (const char* target :
       {"/../CMakeLists.txt", "/%2e%2e/x.js", "/.hidden.js", "/lib//three.module.js", "/nothing.js",
        "/index", "/lib/", "relative.js"}) {
    EXPECT_EQ(request(s.runner, s.port(), http::verb::get, target).response.result(),
              http::status::not_found)
        << target;
  }
  const auto post = request(s.runner, s.port(), http::verb::post, "/");
  EXPECT_EQ(post.response.result(), http::status::method_not_allowed);
  EXPECT_EQ(post.response[http::field::allow], "GET, HEAD");
  // DNS rebinding: a loopback server answers loopback host names only.
  EXPECT_EQ(request(s.runner, s.port(), http::verb::get, "/", "evil.example:80").response.result(),
            http::status::forbidden);
  EXPECT_EQ(request(s.runner, s.port(), http::verb::get, "/", "localhost").response.result(),
            http::status::ok);
  EXPECT_EQ(request(s.runner, s.port(), http::verb::get, "/stream").response.result(),
            http::status::upgrade_required);
  // The server goes on.
  EXPECT_EQ(request(s.runner, s.port(), http::verb::get, "/viewer.js").response.result(),
            http::status::ok);
  const ViewerStats stats = s.viewer->stats();
  EXPECT_GE(stats.web.httpRefused, 11U);
}

TEST(ViewerServer, PathsTypesAndHostsAsFunctions) {
  const std::filesystem::path root = "/srv/web";
  EXPECT_EQ(resolveTarget(root, "/"), root / "index.html");
  EXPECT_EQ(resolveTarget(root, "/lib/uPlot.esm.js#x"), root / "lib/uPlot.esm.js");
  EXPECT_FALSE(resolveTarget(root, "/a/../b.js"));
  EXPECT_FALSE(resolveTarget(root, "/a\\b.js"));
  EXPECT_FALSE(resolveTarget(root, "/run.sh"));
  EXPECT_EQ(mimeTypeOf("x/LICENSE.txt"), "text/plain; charset=utf-8");
  EXPECT_EQ(mimeTypeOf("dir.js/file"), "");
  EXPECT_TRUE(isLoopbackHost("127.0.0.1:8700"));
  EXPECT_TRUE(isLoopbackHost("localhost"));
  EXPECT_TRUE(isLoopbackHost("[::1]:8700"));
  EXPECT_TRUE(isLoopbackHost("127.5.5.5"));
  EXPECT_FALSE(isLoopbackHost("10.0.0.1:8700"));
  EXPECT_FALSE(isLoopbackHost("localhost.evil.example"));
  EXPECT_FALSE(isLoopbackHost(""));
}

TEST(ViewerServer, HelloFirstThenRequestsAnsweredAndUtterancesToTheCallback) {
  Served s;
  std::vector<std::string> typed;
  s.viewer->setUtteranceHandler([&](const TypedUtterance& t) {
    typed.push_back(t.text);
    return t.text == "no" ? Status{Errc::InvalidArgument, "not now"} : Status::ok();
  });
  Client c(s.runner, s.port());
  ASSERT_FALSE(c.handshake) << c.handshake.message();
  const auto hello = c.next();
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["type"], "hello");
  EXPECT_EQ((*hello)["protocol"], "director-viewer");
  EXPECT_EQ((*hello)["mode"], "live");
  c.send(R"({"type":"utterance","text":"fly like this","id":1})");
  const auto ok = c.nextOf("reply");
  ASSERT_TRUE(ok);
  EXPECT_EQ((*ok)["id"], 1);
  EXPECT_EQ((*ok)["ok"], true);
  EXPECT_EQ(typed, std::vector<std::string>{"fly like this"});
  // A bad message gets its reason and the connection goes on.
  c.send("this is not json");
  const auto bad = c.nextOf("reply");
  ASSERT_TRUE(bad);
  EXPECT_EQ((*bad)["ok"], false);
  EXPECT_EQ((*bad)["reason"], "not JSON");
  c.send(R"({"type":"seek","position":1,"id":2})");
  const auto noPlayer = c.nextOf("reply");
  ASSERT_TRUE(noPlayer);
  EXPECT_EQ((*noPlayer)["reason"], "seek: this viewer has no player (it shows a live system)");
  c.send(R"({"type":"utterance","text":"no","id":3})");
  const auto refused = c.nextOf("reply");
  ASSERT_TRUE(refused);
  EXPECT_EQ((*refused)["reason"], "not now");
  // Without an id, a successful request is not answered.
  c.send(R"({"type":"utterance","text":"fly"})");
  c.send(R"({"type":"utterance","text":"stop","id":4})");
  const auto last = c.nextOf("reply");
  ASSERT_TRUE(last);
  EXPECT_EQ((*last)["id"], 4);
  EXPECT_EQ(typed.size(), 4U);
  EXPECT_EQ(s.viewer->stats().requestsRefused, 3U);
}

TEST(ViewerServer, DataViewTakesNoSpeech) {
  Served s(ViewerMode::DataView);
  Client c(s.runner, s.port());
  c.send(R"({"type":"utterance","text":"fly","id":1})");
  const auto r = c.nextOf("reply");
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)["reason"], "utterance: this viewer takes no speech (dataview)");
}

TEST(ViewerServer, ALateJoinerGetsTheHelloRecentEventsStatusAndLatestFrame) {
  Served s;
  StripEvent e;
  e.kind = StripEvent::Kind::Command;
  e.text = "fly 30 0.5 0.5 0.5 0.5";
  s.viewer->publishEvent(e);
  const DeviceStatusView d{"flock", "running", 100, 100, {}, false};
  s.viewer->publishStatus(kTimeZero, std::span<const DeviceStatusView>(&d, 1));
  FrameInputs f;
  f.at = kTimeZero + 1s;
  s.viewer->publishFrame(f);
  s.viewer->publishFrame(f);
  Client c(s.runner, s.port());
  EXPECT_EQ((*c.next())["type"], "hello");
  const auto event = c.next();
  EXPECT_EQ((*event)["type"], "event");
  EXPECT_EQ((*event)["text"], "fly 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ((*c.next())["type"], "status");
  const auto frame = c.next();
  EXPECT_EQ((*frame)["type"], "frame");
  EXPECT_EQ((*frame)["seq"], 2);
}

TEST(ViewerServer, WebSocketsFromAnotherOriginAndBeyondTheLimitAreRefused) {
  Served s(ViewerMode::Live, 2);
  const std::string self = "http://127.0.0.1:" + std::to_string(s.port());
  Client other(s.runner, s.port(), "http://evil.example");
  EXPECT_TRUE(other.handshake);  // 403
  Client a(s.runner, s.port(), self);
  EXPECT_FALSE(a.handshake) << a.handshake.message();
  Client b(s.runner, s.port());  // a script: no Origin
  EXPECT_FALSE(b.handshake) << b.handshake.message();
  Client c(s.runner, s.port());
  EXPECT_TRUE(c.handshake);  // 503: two is the limit
  EXPECT_EQ(s.viewer->stats().web.connectionsAccepted, 2U);
}

TEST(ViewerServer, AReaderThatStopsReadingGetsTheNewestFrameNotABacklog) {
  Served s;
  Client fast(s.runner, s.port());
  Client slow(s.runner, s.port(), {}, false);
  ASSERT_FALSE(slow.handshake);
  ASSERT_TRUE(fast.nextOf("hello"));
  // 300 frames of 256 KiB: 75 MiB, far more than the socket buffers hold.
  // The fast reader keeps up; the slow one's slot is replaced each time.
  const std::vector<std::string> stage{R"({"pad":")" + std::string(256 * 1024, 'x') + "\"}"};
  std::uint64_t last = 0;
  for (int i = 0; i < 300; ++i) {
    FrameInputs f;
    f.at = kTimeZero + std::chrono::milliseconds(i);
    f.stageJson = stage;
    last = s.viewer->publishFrame(f);
    s.runner.runUntil([] { return false; }, 1ms);
  }
  const ViewerStats stats = s.viewer->stats();
  EXPECT_GT(stats.web.latestReplaced, 200U);
  // Every frame was written at most once per connection, never queued up.
  EXPECT_LE(stats.web.messagesSent, 2U + 300U + 300U);
  // When the slow reader reads again it soon has the newest frame.
  slow.startReading();
  std::optional<Json> frame;
  bool newest = false;  // the predicate consumes messages, so it keeps its answer
  s.runner.runUntil(
      [&] {
        while (!newest && !slow.messages.empty()) {
          frame = Json::parse(slow.messages.front());
          slow.messages.pop_front();
          newest = (*frame)["type"] == "frame" && (*frame)["seq"] == last;
        }
        return newest;
      },
      10s);
  EXPECT_TRUE(newest) << "last frame seen: " << (frame ? frame->dump().substr(0, 80) : "none");
  // The ordered queue is bounded too (8 MiB): events beyond it are dropped
  // (counted).
  Client stalled(s.runner, s.port(), {}, false);
  StripEvent big;
  big.text = std::string(64 * 1024, 'y');
  for (int i = 0; i < 300; ++i) s.viewer->publishEvent(big);
  s.runner.runUntil([] { return false; }, 50ms);
  EXPECT_GT(s.viewer->stats().web.queuedDropped, 0U);
}

}  // namespace
}  // namespace director::viewer
