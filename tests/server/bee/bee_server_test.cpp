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
  /// Connected; reading at once unless `reading` is false (then read()).
  explicit Client(io::RealtimeRunner& runner, std::uint16_t port, bool reading = true,
                  int sendBuffer = 0, int receiveBuffer = 0)
      : runner_(runner), socket(runner.context()) {
    boost::system::error_code error;
    socket.open(tcp::v4());
    if (sendBuffer > 0) socket.set_option(boost::asio::socket_base::send_buffer_size(sendBuffer));
    if (receiveBuffer > 0)
      socket.set_option(boost::asio::socket_base::receive_buffer_size(receiveBuffer));
    socket.connect(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port), error);
    EXPECT_FALSE(error) << error.message();
    if (reading) read();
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
  explicit Served(BeeServerConfig config = {}) {
    Status status;
    config.port = 0;
    server = BeeServer::listen(runner, service, config, status);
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

TEST(BeeServer, ALineOfExactlyTheLimitIsAcceptedAndOneByteMoreIsNot) {
  Served s;
  Client c(s.runner, s.server->port());
  // "stop" and blanks up to exactly kMaxLine bytes before the newline.
  c.send("stop" + std::string(kMaxLine - 4, ' ') + "\n");
  EXPECT_EQ(c.line(), "ok");
  c.send("stop" + std::string(kMaxLine - 4, ' ') + "\r\n");  // CR LF: the CR is not counted
  EXPECT_EQ(c.line(), "ok");
  c.send("stop" + std::string(kMaxLine - 3, ' ') + "\n");
  const auto l = c.line();
  ASSERT_TRUE(l);
  EXPECT_EQ(*l, "error line too long (more than 1048576 bytes)");
  ASSERT_TRUE(s.runner.runUntil([&] { return c.closed; }, 5s));
}

TEST(BeeServer, BinaryInALineIsEscapedInTheReplyAndAReplyIsShort) {
  Served s;
  Client c(s.runner, s.server->port());
  c.send(std::string("\x1b[2Jfly\x00\x07\xff 1\n", 13));
  auto l = c.line();
  ASSERT_TRUE(l);
  EXPECT_EQ(l->rfind("error unknown command '\\x1B[2Jfly\\x00\\x07\\xFF'", 0), 0u) << *l;
  for (const char ch : *l) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << static_cast<int>(ch);
  c.send(std::string(100'000, '\x01') + "\n");
  l = c.line();
  ASSERT_TRUE(l);
  EXPECT_LE(l->size(), std::string("error ").size() + kMaxReason);
  EXPECT_EQ(l->substr(l->size() - 3), "...");
}

// A client that writes commands and never reads: the server keeps every
// reply, stops reading it once its replies back up (so the client's own
// writes stall), and catches up when it reads: nothing is lost.
TEST(BeeServer, AClientThatWritesWithoutReadingIsHeldBackAndLosesNoReply) {
  Served s;
  constexpr std::size_t kLines = 300'000;  // 600 KB in, about 20 MB of replies
  Client c(s.runner, s.server->port(), false, 16 * 1024);
  const std::string burst = [] {
    std::string b;
    for (std::size_t i = 0; i < kLines; ++i) b += "x\n";
    return b;
  }();
  bool written = false;
  boost::asio::async_write(c.socket, boost::asio::buffer(burst),
                           [&](const boost::system::error_code& e, std::size_t) {
                             EXPECT_FALSE(e) << e.message();
                             written = true;
                           });
  s.runner.runUntil([] { return false; }, 500ms);
  EXPECT_FALSE(written) << "the server read 600 KB from a client that reads nothing";
  c.read();
  ASSERT_TRUE(s.runner.runUntil([&] { return c.lines.size() >= kLines || c.closed; }, 60s))
      << c.lines.size();
  EXPECT_TRUE(written);
  EXPECT_EQ(c.lines.size(), kLines);
  EXPECT_EQ(c.lines.front().rfind("error unknown command 'x'", 0), 0u) << c.lines.front();
  EXPECT_EQ(c.lines.back(), c.lines.front());
  EXPECT_FALSE(c.closed);
}

TEST(BeeServer, SilentConnectionsCannotKeepAClientOut) {
  BeeServerConfig config;
  config.maxNewcomers = 4;
  Served s(config);
  std::vector<std::unique_ptr<Client>> silent;
  for (int i = 0; i < 40; ++i)
    silent.push_back(std::make_unique<Client>(s.runner, s.server->port()));
  Client real(s.runner, s.server->port());
  real.send("stop\n");
  EXPECT_EQ(real.line(), "ok");
  EXPECT_GE(s.server->stats().evicted, 36u);
  EXPECT_LE(s.server->stats().newcomers, 4u);
  // Each evicted one was told why.
  ASSERT_TRUE(s.runner.runUntil([&] { return silent.front()->closed; }, 5s));
  ASSERT_FALSE(silent.front()->lines.empty());
  EXPECT_EQ(silent.front()->lines.front().rfind("error closed before its first line", 0), 0u)
      << silent.front()->lines.front();
}

TEST(BeeServer, ANewcomerThatSendsNoWholeLineIsClosedAfterTheTimeout) {
  BeeServerConfig config;
  config.firstLineTimeout = 200ms;
  Served s(config);
  Client half(s.runner, s.server->port());
  half.send("fly 30 0.5");  // no newline
  ASSERT_TRUE(s.runner.runUntil([&] { return half.closed; }, 5s));
  ASSERT_EQ(half.lines.size(), 1u);
  EXPECT_EQ(half.lines.front(),
            "error no whole line within " + formatDuration(200ms) + " of its first byte");
}

// A client may connect long before its first command (`director live`'s bee
// link connects at start and speaks at the first word): saying nothing
// holds no memory, so it is not timed out.
TEST(BeeServer, ANewcomerThatSaysNothingYetIsNotTimedOut) {
  BeeServerConfig config;
  config.firstLineTimeout = 200ms;
  Served s(config);
  Client quiet(s.runner, s.server->port());
  // Three timeouts pass (the timer would have fired); the connection stays.
  EXPECT_FALSE(s.runner.runUntil([&] { return quiet.closed; }, 600ms));
  quiet.send("stop\n");
  EXPECT_EQ(quiet.line(), "ok");
  EXPECT_FALSE(quiet.closed);
}

TEST(BeeServer, BeyondItsClientsTheServerSaysItIsFull) {
  BeeServerConfig config;
  config.maxClients = 2;
  Served s(config);
  Client a(s.runner, s.server->port());
  Client b(s.runner, s.server->port());
  a.send("stop\n");
  b.send("stop\n");
  EXPECT_EQ(a.line(), "ok");
  EXPECT_EQ(b.line(), "ok");
  Client c(s.runner, s.server->port());
  c.send("stop\n");
  EXPECT_EQ(c.line(), "error server full: it serves at most 2 clients");
  ASSERT_TRUE(s.runner.runUntil([&] { return c.closed; }, 5s));
  a.send("quit\n");
  EXPECT_EQ(a.line(), "ok");
  ASSERT_TRUE(s.runner.runUntil([&] { return a.closed; }, 5s));
  Client d(s.runner, s.server->port());
  d.send("stop\n");
  EXPECT_EQ(d.line(), "ok");
}

// Frames to a client that stops reading are bounded by bytes (what the
// server and the kernel hold) and the oldest are replaced: when it reads
// again it is soon shown the bee as it is now.
TEST(BeeServer, AClientThatStopsReadingFramesGetsFreshOnesWhenItResumes) {
  Served s;
  // A small receive buffer: what the client's own kernel holds is its own
  // backlog, which no server can take back (docs/limits.md).
  Client viewer(s.runner, s.server->port(), false, 0, 4096);
  viewer.send("frames on\n");
  s.runner.runUntil([] { return false; }, 2s);  // 120 frames, more than 64 KiB of them
  EXPECT_GT(s.server->framesDropped(), 0u);
  viewer.read();
  ASSERT_EQ(viewer.line(), "ok");
  // What waited (at most the budget) is read at once; then frames are live:
  // a frame of the current cycle (give or take the line's delay) comes
  // after no more than what 64 KiB and the kernel's buffers hold.
  std::uint64_t lastCycle = 0;
  std::size_t stale = 0;
  for (;;) {
    const auto l = viewer.line();
    ASSERT_TRUE(l);
    const auto cycle = nlohmann::json::parse(*l)["cycle"].get<std::uint64_t>();
    EXPECT_GT(cycle, lastCycle);
    lastCycle = cycle;
    const auto now = static_cast<std::uint64_t>(s.service.animator().cycles());
    if (now - cycle <= 3) break;
    ++stale;
    ASSERT_LT(stale, 100u) << "still " << now - cycle << " cycles behind";
  }
  // At most 64 KiB waiting at the server (its kernel's share counted) and
  // the client's own 8 KiB receive buffer, of frames of about 1.1 KiB.
  EXPECT_LT(stale, 80u);
}

TEST(BeeServer, RefusesABadAddress) {
  io::RealtimeRunner runner;
  BeeService service(runner);
  Status status;
  BeeServerConfig config;
  config.port = 0;
  config.host = "not-an-ip";
  EXPECT_EQ(BeeServer::listen(runner, service, config, status), nullptr);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  config.host = "0.0.0.0";  // every interface: only when asked for
  EXPECT_EQ(BeeServer::listen(runner, service, config, status), nullptr);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("--allow-remote"), std::string::npos) << status.reason();
  config.allowRemote = true;
  EXPECT_NE(BeeServer::listen(runner, service, config, status), nullptr) << status.toString();
  config.host = "localhost";
  config.allowRemote = false;
  const auto local = BeeServer::listen(runner, service, config, status);
  ASSERT_NE(local, nullptr) << status.toString();
  EXPECT_EQ(local->address().rfind("127.0.0.1:", 0), 0u) << local->address();
}

}  // namespace
}  // namespace director::beeserver
