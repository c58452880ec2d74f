// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee over TCP on the real-time runner: a round trip, a malformed line answered with
///        an error while the server carries on, frames on request, quit closing only that
///        connection. Waits on events with deadlines.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/asio.hpp"
#include "server/bee/bee_server.hpp"

namespace director::beeserver {
namespace {

using boost::asio::ip::tcp;
using namespace std::chrono_literals;

struct Client {
  explicit Client(io::RealtimeRunner& runner, std::uint16_t port)
      : runner_(runner), socket(runner.context()) {
    boost::system::error_code error;
    socket.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port), error);
    EXPECT_FALSE(error) << error.message();
    read();
  }
  void send(const std::string& text) {
    auto buf = std::make_shared<std::string>(text);
    boost::asio::async_write(socket, boost::asio::buffer(*buf), [buf](auto, auto) {});
  }
  /// The next line, waiting up to 5 s of wall time.
  std::optional<std::string> line() {
    runner_.runUntil([this] { return !lines.empty() || closed; }, 5s);
    if (lines.empty()) return std::nullopt;
    std::string l = lines.front();
    lines.pop_front();
    return l;
  }
  void read() {
    boost::asio::async_read_until(
        socket, buffer, '\n', [this](const boost::system::error_code& e, std::size_t n) {
          if (e) {
            closed = true;
            return;
          }
          std::string l(
              boost::asio::buffers_begin(buffer.data()),
              boost::asio::buffers_begin(buffer.data()) + static_cast<std::ptrdiff_t>(n) - 1);
          buffer.consume(n);
          lines.push_back(std::move(l));
          read();
        });
  }
  io::RealtimeRunner& runner_;
  tcp::socket socket;
  boost::asio::streambuf buffer;
  std::deque<std::string> lines;
  bool closed = false;
};

struct Served {
  io::RealtimeRunner runner;
  BeeService service{runner};
  std::unique_ptr<BeeServer> server;
  Served() {
    Status status;
    server = BeeServer::listen(runner, service, "127.0.0.1", 0, status);
    EXPECT_TRUE(status) << status.toString();
    service.start(runner.now());
  }
};

TEST(BeeServer, RoundTripAndAMalformedLineDoesNotStopIt) {
  Served s;
  ASSERT_NE(s.server->port(), 0);
  Client c(s.runner, s.server->port());
  c.send("fly 30 0.5 0.5 0.5 0.5\n");
  EXPECT_EQ(c.line(), "ok");
  c.send("fly 30 0.5\n");
  EXPECT_EQ(
      c.line(),
      "error fly: expected 'fly REPEAT bounce_ht freq flap_range [speed]' (1 parameter given)");
  c.send("wiggle\n\n# comment\nbounce 30 0.5 0.5 0.5 0.5\r\n");
  const auto e = c.line();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->rfind("error unknown command 'wiggle'", 0), 0u) << *e;
  EXPECT_EQ(c.line(), "ok");  // blank and comment lines get no reply
  // The bee runs both (the fly keeps its wings, the bounce took bounce
  // and speed); nothing else came unasked.
  const auto programs = s.service.bee().programs();
  ASSERT_EQ(programs.size(), 2u);
  EXPECT_EQ(programs[1].command.verb, creatures::BeeVerb::Bounce);
  s.runner.runUntil([] { return false; }, 100ms);  // 6 animation cycles pass
  EXPECT_TRUE(c.lines.empty());
  EXPECT_EQ(s.service.rejected(), 2u);
}

TEST(BeeServer, StreamsFramesOnlyWhenAskedAndQuitClosesThatClient) {
  Served s;
  Client watcher(s.runner, s.server->port());
  Client other(s.runner, s.server->port());
  watcher.send("frames on\n");
  EXPECT_EQ(watcher.line(), "ok");
  other.send("fly 30 0.5 0.5 0.5 0.5\n");
  EXPECT_EQ(other.line(), "ok");
  // Frames arrive, as JSON, and show the bee flying.
  bool flying = false;
  for (int i = 0; i < 200 && !flying; ++i) {
    const auto l = watcher.line();
    ASSERT_TRUE(l);
    const auto j = nlohmann::json::parse(*l);
    ASSERT_EQ(j["creatures"][0]["name"], "bee");
    flying = !j["creatures"][0]["activity"].empty();
  }
  EXPECT_TRUE(flying);
  watcher.send("frames off\n");
  // Skip frames in flight until the ok.
  std::optional<std::string> l;
  do l = watcher.line();
  while (l && *l != "ok");
  ASSERT_EQ(l, "ok");
  s.runner.runUntil([] { return false; }, 100ms);
  EXPECT_TRUE(watcher.lines.empty());
  EXPECT_TRUE(other.lines.empty());
  // quit: ok, then that connection closes; the other stays served.
  other.send("quit\n");
  EXPECT_EQ(other.line(), "ok");
  ASSERT_TRUE(s.runner.runUntil([&] { return other.closed; }, 5s));
  watcher.send("fly 1 0.5 0.5 0.5\n");
  EXPECT_EQ(watcher.line(), "ok");
  Client later(s.runner, s.server->port());
  later.send("stop\n");
  EXPECT_EQ(later.line(), "ok");
  EXPECT_EQ(s.server->clients(), 2u);
}

TEST(BeeServer, AnOverlongLineIsRefusedAndItsConnectionClosed) {
  Served s;
  Client c(s.runner, s.server->port());
  c.send("data left.wrist.pitch 60" + std::string(kMaxLine + 10, ' ') + "1\n");
  const auto l = c.line();
  ASSERT_TRUE(l);
  EXPECT_EQ(l->rfind("error line too long", 0), 0u);
  ASSERT_TRUE(s.runner.runUntil([&] { return c.closed; }, 5s));
}

TEST(BeeServer, RefusesABadAddress) {
  io::RealtimeRunner runner;
  BeeService service(runner);
  Status status;
  EXPECT_EQ(BeeServer::listen(runner, service, "not-an-ip", 0, status), nullptr);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
}

}  // namespace
}  // namespace director::beeserver
