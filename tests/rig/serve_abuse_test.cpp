// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 4 under abuse: `director serve --rig scenarios/rig-thesis.yaml --emulate` as a child
///        process (every device emulated on a pty, in the server's own process and thread), a
///        steady 100 Hz stream client, and meanwhile eight clients flooding POLLs (four never read
///        what comes back) and a hundred clients that connect and drop. Every device keeps its rate
///        (the server's own status lines) and the steady client misses nothing.
#include <gtest/gtest.h>
#include <signal.h>

#include <map>
#include <string>
#include <vector>

#include "io/runner.hpp"
#include "server/bms_client.hpp"
#include "tests/support/bms_abuse.hpp"
#include "tests/support/director_process.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using Director = testing::DirectorProcess;

using testing::parseServeStatus;
using testing::ServeStatus;

struct Served {
  Served()
      : serve({"--log-level", "warn", "serve", "--rig",
               std::string(DIRECTOR_SOURCE_DIR) + "/scenarios/rig-thesis.yaml", "--emulate",
               "--listen", "127.0.0.1:0", "--status", "0.5"}) {
    const auto first = serve.readLine(10s);
    if (!first || first->rfind("listening 127.0.0.1:", 0) != 0) return;
    port = static_cast<std::uint16_t>(std::stoi(first->substr(first->rfind(':') + 1)));
    // Every device streaming (the flock's start-up takes about 2 s).
    std::map<std::string, bool> up;
    for (int i = 0; i < 200 && up.size() < 4; ++i) {
      const auto line = serve.readLine(10s);
      if (!line) return;
      if (const auto s = parseServeStatus(*line); s && s->rateHz > 0) up[s->device] = true;
    }
    ready = up.size() == 4;
  }
  /// The status lines printed so far and within the next `window`.
  std::vector<ServeStatus> statusLines(std::chrono::milliseconds window) {
    std::vector<ServeStatus> out;
    const auto end = std::chrono::steady_clock::now() + window;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      const auto line = serve.readLine(std::max(left, std::chrono::milliseconds(0)));
      if (!line) break;
      if (const auto s = parseServeStatus(*line)) out.push_back(*s);
    }
    return out;
  }

  Director serve;
  std::uint16_t port = 0;
  bool ready = false;
};

/// A library client at 100 Hz, everything it receives counted.
struct Steady {
  Steady(io::RealtimeRunner& runner, std::uint16_t port) {
    server::ClientOptions options;
    options.connect = "127.0.0.1:" + std::to_string(port);
    options.config = {body::kMaskAll, 100'000, bms::Mode::Stream};
    Status status;
    client =
        server::BodyModelClient::open(runner, options,
                                      {[this](const bms::Welcome&) { welcomed = true; },
                                       {},
                                       [this](const bms::BodySample& s) { samples.push_back(s); },
                                       [this](const Status& s) { ended = s; }},
                                      status);
  }
  std::unique_ptr<server::BodyModelClient> client;
  std::vector<bms::BodySample> samples;
  std::optional<Status> ended;
  bool welcomed = false;
};

void abuseFor(Served& s, Duration length, bool checkRates) {
  io::RealtimeRunner runner;
  Steady steady(runner, s.port);
  ASSERT_TRUE(runner.runUntil([&] { return !steady.samples.empty() || steady.ended; }, 5s));
  ASSERT_FALSE(steady.ended) << steady.ended->reason();
  const auto before = s.statusLines(10ms);
  std::map<std::string, std::uint64_t> resetsBefore;
  for (const auto& d : before) resetsBefore[d.device] = d.resets;

  testing::Abuse abuse(s.port);
  for (int i = 0; i < 8; ++i) abuse.flood(i % 2 == 0);
  abuse.churn(100.0 / toSeconds(length));
  const Instant start = runner.now();
  const std::size_t firstSample = steady.samples.size();
  runner.runUntil([] { return false; }, length);
  const Duration elapsed = runner.now() - start;
  abuse.stop();
  const auto during = s.statusLines(600ms);

  EXPECT_FALSE(steady.ended) << (steady.ended ? steady.ended->reason() : "");
  EXPECT_GE(abuse.counts.connections.load(), 80U);
  EXPECT_GT(abuse.counts.pollsSent.load(), 10'000U);
  if (!checkRates) return;
  // The steady client: 100 records a second, none dropped by the server.
  const double expected = toSeconds(elapsed) * 100;
  EXPECT_GE(static_cast<double>(steady.samples.size() - firstSample), 0.95 * expected);
  EXPECT_EQ(steady.client->session().stats().recordsMissed, 0U);
  std::size_t staleRecords = 0;
  for (std::size_t i = firstSample; i < steady.samples.size(); ++i)
    staleRecords += steady.samples[i].record.stale != 0 ? 1 : 0;
  EXPECT_EQ(staleRecords, 0U);
  // Every device kept its rate in every status window of the abuse, and
  // none had to be reset (a starved driver's watchdog would fire).
  const std::map<std::string, double> nominal = {
      {"flock", 100}, {"glove-left", 85}, {"glove-right", 85}, {"eye", 60}};
  std::map<std::string, int> windows;
  for (const auto& d : during) {
    ASSERT_TRUE(nominal.count(d.device)) << d.device;
    EXPECT_GE(d.rateHz, 0.9 * nominal.at(d.device)) << d.device;
    EXPECT_EQ(d.resets, resetsBefore[d.device]) << d.device;
    ++windows[d.device];
  }
  EXPECT_EQ(windows.size(), 4U);
}

TEST(ServeAbuse, DevicesAndAStreamClientKeepTheirRatesUnderFloodsAndChurn) {
  Served s;
  ASSERT_TRUE(s.ready);
  abuseFor(s, 4s, true);
  EXPECT_EQ(s.serve.stop(SIGINT), 0);
}

// The same abuse, briefly and without judging rates: for the sanitizer
// suite, which leaves the case above out (its timing means nothing there).
TEST(ServeAbuse, TheServerSurvivesFloodsAndChurn) {
  Served s;
  ASSERT_TRUE(s.ready);
  abuseFor(s, 1500ms, false);
  EXPECT_EQ(s.serve.stop(SIGINT), 0);
}

}  // namespace
}  // namespace director::rig
