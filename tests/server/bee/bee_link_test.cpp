// SPDX-License-Identifier: MIT
/// @file
/// @brief The TCP BeeLink against a `director bee --listen` process, as `director live --bee
///        tcp:HOST:PORT` uses it: replies come back as statuses, lines without a reply are not
///        sent, `frames` is refused, the master controller drives the remote bee through it (its
///        frames, read by BeeFrameFeed, show the program running), `quit` and a restarted bee are
///        reconnected, and a bee that does not answer is a timeout, never a hang.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/director/controller.hpp"
#include "io/asio.hpp"
#include "server/bee/bee_link.hpp"
#include "tests/support/director_process.hpp"

namespace director::beeserver {
namespace {

using namespace std::chrono_literals;
using boost::asio::ip::tcp;

struct BeeProcess {
  BeeProcess() : process({"bee", "--listen", "127.0.0.1:0"}) {
    const auto line = process.readLine(10s);
    EXPECT_TRUE(line && line->rfind("listening 127.0.0.1:", 0) == 0) << line.value_or("(none)");
    if (line) port = static_cast<std::uint16_t>(std::stoi(line->substr(line->rfind(':') + 1)));
  }
  testing::DirectorProcess process;
  std::uint16_t port = 0;
};

TEST(TcpBeeLink, RepliesAreStatusesAndLinesWithoutAReplyAreNotSent) {
  BeeProcess bee;
  Status status;
  auto link = TcpBeeLink::connect("127.0.0.1", bee.port, status);
  ASSERT_TRUE(link) << status.toString();
  EXPECT_EQ(link->address(), "127.0.0.1:" + std::to_string(bee.port));
  EXPECT_TRUE(link->send("fly 30 0.5 0.5 0.5 0.5"));
  const Status bad = link->send("fly 30 1.5 0.5 0.5");
  EXPECT_EQ(bad.code(), Errc::InvalidArgument);
  EXPECT_EQ(bad.reason(), "fly: bounce_ht '1.5' must be a normalised value from 0 to 1");
  EXPECT_TRUE(link->send(""));
  EXPECT_TRUE(link->send("# a comment"));
  EXPECT_EQ(link->send("frames on").code(), Errc::Unsupported);
  EXPECT_EQ(link->send("stop\nfly 1 0 0 0").code(), Errc::InvalidArgument);
  EXPECT_TRUE(link->send("stop"));
  EXPECT_EQ(link->linesSent(), 3U);  // blank, comment, frames and two-line text never went out
  EXPECT_GT(link->lastRoundTrip(), Duration::zero());
  EXPECT_LT(link->lastRoundTrip(), 1s);
}

TEST(TcpBeeLink, TheControllerDrivesTheBeeInAnotherProcess) {
  BeeProcess bee;
  io::RealtimeRunner runner;
  BeeFrameFeed frames(runner, "127.0.0.1", bee.port);
  std::vector<Status> feedErrors;
  frames.start({}, [&](const Status& s) { feedErrors.push_back(s); });
  ASSERT_TRUE(runner.runUntil([&] { return frames.frames() > 0; }, 5s)) << "no frames";
  Status status;
  auto link = TcpBeeLink::connect("127.0.0.1", bee.port, status);
  ASSERT_TRUE(link) << status.toString();
  control::ControllerConfig config;
  config.startInBeeMode = true;
  control::MasterController mc(runner, *link, config);
  control::Utterance fly;
  fly.words = {{"fly", runner.now(), runner.now()}};
  fly.start = fly.end = runner.now();
  mc.onUtterance(fly);
  ASSERT_EQ(mc.decisions().size(), 1U);
  EXPECT_EQ(mc.decisions()[0].sent, std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5"});
  EXPECT_EQ(mc.decisions()[0].replies, std::vector<std::string>{"ok"});
  // The remote bee's frames show it flying, wings moving.
  double lo = 1e9, hi = -1e9;
  const bool flying = runner.runUntil(
      [&] {
        const auto j = nlohmann::json::parse(frames.latest(), nullptr, false);
        if (j.is_discarded()) return false;
        for (const auto& c : j["creatures"]) {
          if (c["name"] != "bee" || c["activity"].empty() || c["activity"][0] != "fly#1") continue;
          for (const auto& s : c["segments"]) {
            if (s["name"] != "left.wing") continue;
            lo = std::min(lo, s["dofs"]["flap"].get<double>());
            hi = std::max(hi, s["dofs"]["flap"].get<double>());
          }
        }
        return hi - lo > 20.0;
      },
      5s);
  EXPECT_TRUE(flying) << "wing range " << lo << " .. " << hi << "; last frame "
                      << frames.latest().substr(0, 200);
  EXPECT_TRUE(feedErrors.empty());
  frames.stop();
}

TEST(TcpBeeLink, QuitAndARestartedBeeAreReconnected) {
  auto bee = std::make_unique<BeeProcess>();
  Status status;
  auto link = TcpBeeLink::connect("127.0.0.1", bee->port, status);
  ASSERT_TRUE(link) << status.toString();
  EXPECT_TRUE(link->send("quit"));
  EXPECT_FALSE(link->connected());
  EXPECT_TRUE(link->send("fly 30 0.5 0.5 0.5 0.5"));  // connects again
  EXPECT_EQ(link->reconnects(), 1U);
  // The bee goes away: an error with the reason, at once.
  const std::uint16_t port = bee->port;
  EXPECT_EQ(bee->process.stop(SIGTERM), 0);
  bee.reset();
  const auto before = std::chrono::steady_clock::now();
  const Status gone = link->send("stop");
  EXPECT_FALSE(gone);
  EXPECT_TRUE(gone.code() == Errc::Closed || gone.code() == Errc::IoError) << gone.toString();
  const Status refused = link->send("stop");
  EXPECT_EQ(refused.code(), Errc::IoError) << refused.toString();
  EXPECT_NE(refused.reason().find("director bee --listen 127.0.0.1:" + std::to_string(port)),
            std::string::npos)
      << refused.reason();
  EXPECT_LT(std::chrono::steady_clock::now() - before, 2s);
  EXPECT_FALSE(TcpBeeLink::connect("127.0.0.1", port, status));
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_FALSE(TcpBeeLink::connect("bee.example", port, status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
}

TEST(TcpBeeLink, ABeeThatDoesNotAnswerIsATimeout) {
  // A listener that accepts and never replies.
  boost::asio::io_context context;
  tcp::acceptor acceptor(context, tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  Status status;
  TcpBeeLinkOptions options;
  options.replyTimeout = 300ms;
  auto link = TcpBeeLink::connect("127.0.0.1", acceptor.local_endpoint().port(), status, options);
  ASSERT_TRUE(link) << status.toString();  // the kernel completes the handshake
  const auto before = std::chrono::steady_clock::now();
  const Status s = link->send("fly 30 0.5 0.5 0.5 0.5");
  const auto took = std::chrono::steady_clock::now() - before;
  EXPECT_EQ(s.code(), Errc::Timeout) << s.toString();
  EXPECT_GE(took, 300ms);
  EXPECT_LT(took, 2s);
  EXPECT_FALSE(link->connected());
}

}  // namespace
}  // namespace director::beeserver
