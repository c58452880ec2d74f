// SPDX-License-Identifier: MIT
/// @file
/// @brief `director live` end to end (ring 4, real time), as a user runs it: the thesis 1.3
///        interaction on the emulated thesis rig gives the default scenario's bee commands, and
///        they arrive at a `director bee` process through the TCP BeeLink; lines typed on
///        standard input drive the in-process bee; SIGINT stops it cleanly (exit 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/director_process.hpp"

namespace director::app {
namespace {

using namespace std::chrono_literals;
using director::testing::DirectorProcess;
using Json = nlohmann::json;

const std::string kScenarios = DIRECTOR_SOURCE_DIR "/scenarios/";

/// The `commands:` assertion of scenarios/default.yaml: the bee commands of
/// thesis 1.3 in order (the bench checks the same list).
std::vector<std::string> defaultScenarioCommands() {
  std::ifstream in(kScenarios + "default.yaml");
  std::vector<std::string> out;
  bool inList = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("- commands:") != std::string::npos) {
      inList = true;
      continue;
    }
    if (!inList) continue;
    const auto dash = line.find("      - ");
    if (dash != 0) break;
    out.push_back(line.substr(8));
  }
  return out;
}

/// Decision lines (JSON objects) until `done` says so or `timeout` passes.
std::vector<Json> readDecisions(DirectorProcess& live, std::chrono::seconds timeout,
                                const std::function<bool(const std::vector<Json>&)>& done) {
  std::vector<Json> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done(out)) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    const auto line = live.readLine(left);
    if (!line) break;
    if (line->empty() || (*line)[0] != '{') continue;
    out.push_back(Json::parse(*line));
  }
  return out;
}

std::vector<std::string> sentLines(const std::vector<Json>& decisions) {
  std::vector<std::string> out;
  for (const Json& d : decisions)
    for (const auto& s : d.value("sent", Json::array())) out.push_back(s.get<std::string>());
  return out;
}

// The end-to-end test: thesis 1.3 live on the emulated thesis rig,
// the controller on a BMS client session over TCP, the bee in a `director
// bee` process. About 32 s of wall clock (the interaction's own length).
TEST(DirectorLive, Thesis13OnTheEmulatedRigSendsTheDefaultScenariosCommandsToADirectorBee) {
  const std::vector<std::string> expected = defaultScenarioCommands();
  ASSERT_EQ(expected.size(), 5U);

  DirectorProcess bee({"bee", "--listen", "127.0.0.1:0", "--log-commands"});
  const auto beeListening = bee.readLine(20s);
  ASSERT_TRUE(beeListening && beeListening->rfind("listening ", 0) == 0)
      << beeListening.value_or("(none)");
  const std::string beeAddress = beeListening->substr(10);

  DirectorProcess live({"live", "--rig", kScenarios + "rig-thesis.yaml", "--emulate", "--motion",
                        kScenarios + "motion/thesis-1.3.yaml", "--transcript",
                        kScenarios + "bee/thesis-1.3.transcript", "--listen", "127.0.0.1:0",
                        "--bee", "tcp:" + beeAddress});
  const auto listening = live.readLine(30s);
  ASSERT_TRUE(listening && listening->rfind("listening ", 0) == 0) << listening.value_or("(none)");

  // Time 0 comes once the rig streams (about 3 s); the last command about
  // 30 s later.
  const std::vector<Json> decisions = readDecisions(live, 75s, [&](const std::vector<Json>& d) {
    return sentLines(d).size() >= expected.size();
  });
  EXPECT_EQ(sentLines(decisions), expected);
  for (const Json& d : decisions) {
    for (const auto& reply : d.value("replies", Json::array())) EXPECT_EQ(reply, "ok") << d;
  }
  std::size_t dataLines = 0;
  for (const Json& d : decisions) dataLines += d.value("data_lines", 0U);
  EXPECT_GT(dataLines, 0U) << "a 'fly like this' sends its gesture as data lines first";
  // Ctrl-C stops it cleanly.
  EXPECT_EQ(live.stop(SIGINT), 0);

  // The same commands arrived at the bee process, each answered ok.
  std::vector<std::string> arrived;
  std::size_t dataArrived = 0;
  while (arrived.size() < expected.size()) {
    const auto line = bee.readLine(10s);
    if (!line) break;
    if (line->rfind("command ", 0) != 0) continue;
    const std::string text = line->substr(8);
    const auto arrow = text.rfind(" -> ");
    ASSERT_NE(arrow, std::string::npos) << *line;
    EXPECT_EQ(text.substr(arrow + 4), "ok") << *line;
    const std::string command = text.substr(0, arrow);
    if (command.rfind("data ", 0) == 0)
      ++dataArrived;
    else
      arrived.push_back(command);
  }
  EXPECT_EQ(arrived, expected);
  EXPECT_EQ(dataArrived, dataLines);
  EXPECT_EQ(bee.stop(SIGINT), 0);
}

// Lines typed on standard input are utterances (the same SpeechSource as
// the viewer's text box); the controller on the body model in process, the
// bee in process, the viewer served. A few seconds of wall clock.
TEST(DirectorLive, LinesTypedOnStandardInputDriveTheBeeAndSigintStopsCleanly) {
  DirectorProcess live({"live", "--rig", kScenarios + "rig-thesis.yaml", "--emulate", "--stdin",
                        "--in-process", "--listen", "127.0.0.1:0", "--view", "127.0.0.1:0"},
                       true);
  const auto listening = live.readLine(30s);
  ASSERT_TRUE(listening && listening->rfind("listening ", 0) == 0) << listening.value_or("(none)");
  std::string viewer;
  while (auto line = live.readLine(30s)) {
    if (line->rfind("viewer ", 0) == 0) {
      viewer = line->substr(7);
      break;
    }
  }
  EXPECT_EQ(viewer.rfind("http://127.0.0.1:", 0), 0U) << viewer;

  // Body mode first: "fly" is ignored until "direct a bee".
  ASSERT_TRUE(live.writeLine("fly"));
  ASSERT_TRUE(live.writeLine("direct a bee"));
  ASSERT_TRUE(live.writeLine("fly"));
  ASSERT_TRUE(live.writeLine("make it dance"));
  ASSERT_TRUE(live.writeLine("stop"));
  // The decisions about the typed words (a gesture nobody claimed would be
  // logged too; the idle subject makes none, but it is not what is tested).
  std::vector<Json> decisions;
  for (const Json& d : readDecisions(live, 40s, [](const std::vector<Json>& d) {
         return std::count_if(d.begin(), d.end(),
                              [](const Json& j) { return j["kind"] != "gesture-ignored"; }) >= 5;
       }))
    if (d["kind"] != "gesture-ignored") decisions.push_back(d);
  ASSERT_EQ(decisions.size(), 5U);
  EXPECT_EQ(decisions[0]["kind"], "ignored");
  EXPECT_EQ(decisions[1]["rule"], "direct a bee");
  EXPECT_EQ(decisions[2]["sent"], Json::array({"fly 30 0.5 0.5 0.5 0.5"}));
  EXPECT_EQ(decisions[2]["replies"], Json::array({"ok"}));
  EXPECT_EQ(decisions[3]["kind"], "unknown");
  EXPECT_EQ(decisions[4]["sent"], Json::array({"stop"}));
  // The end of standard input does not stop it; SIGINT does, cleanly.
  live.closeStdin();
  EXPECT_EQ(live.stop(SIGINT), 0);
}

}  // namespace
}  // namespace director::app
