// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 4: `director serve --rig scenarios/rig-thesis.yaml --emulate` as a child process
///        over real ptys, `director client` connecting over loopback and receiving the scripted
///        posture; SIGINT stops the server with exit 0.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/director_process.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace director::rig {
namespace {

using Director = testing::DirectorProcess;

const char* kPose = R"(name: serve-test-pose
rest:
  left.shoulder.elevation: 40
  left.shoulder.abduction: 30
  left.elbow.flex: 60
  right.shoulder.elevation: 55
  right.shoulder.abduction: 80
  right.elbow.flex: 45
  torso.yaw: 12
)";

TEST(ServeCli, EmulatedThesisRigServesTheScriptedPostureAndStopsOnSigint) {
  const std::string motion = "/tmp/director-serve-test-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(motion) << kPose;
  Director serve({"--log-level", "warn", "serve", "--rig",
                  std::string(DIRECTOR_SOURCE_DIR) + "/scenarios/rig-thesis.yaml", "--emulate",
                  "--listen", "127.0.0.1:0", "--motion", motion, "--status", "0.2"});
  const auto first = serve.readLine(std::chrono::seconds(10));
  ASSERT_TRUE(first);
  ASSERT_EQ(first->rfind("listening 127.0.0.1:", 0), 0u) << *first;
  const std::string endpoint = first->substr(std::string("listening ").size());
  std::vector<std::string> links;
  // Wait until every device streams and none is stale (the flock's reset
  // and initialisation without RTS take about 2 s).
  bool flockRunning = false;
  for (int i = 0; i < 200 && !flockRunning; ++i) {
    const auto line = serve.readLine(std::chrono::seconds(10));
    ASSERT_TRUE(line);
    if (line->rfind("link ", 0) == 0) links.push_back(*line);
    flockRunning = line->rfind("status flock: running,", 0) == 0;
  }
  ASSERT_TRUE(flockRunning);
  ASSERT_EQ(links.size(), 4u);
  EXPECT_EQ(links[0].rfind("link flock emulator /dev/pts/", 0), 0u) << links[0];
  EXPECT_EQ(links[3].rfind("link eye emulator /dev/pts/", 0), 0u) << links[3];

  Director client({"--log-level", "warn", "client", "--connect", endpoint, "--parts", "LA,RA,TOR",
                   "--rate", "50", "--mode", "stream", "--count", "10", "--format", "json"});
  std::vector<nlohmann::json> samples;
  while (auto line = client.readLine(std::chrono::seconds(10))) {
    const auto j = nlohmann::json::parse(*line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << *line;
    if (j["type"] == "sample") samples.push_back(j);
  }
  EXPECT_EQ(client.wait(), 0);
  ASSERT_EQ(samples.size(), 10u);
  for (const auto& s : samples) {
    EXPECT_TRUE(s["stale"].empty()) << s.dump();
    const auto& v = s["values"];
    // The pose through the Flock's 14-bit words and the BMS's 0.1° steps.
    EXPECT_NEAR(v["LA.shoulder.elevation"].get<double>(), 40.0, 0.5) << s.dump();
    EXPECT_NEAR(v["LA.elbow.flex"].get<double>(), 60.0, 0.5);
    EXPECT_NEAR(v["RA.shoulder.abduction"].get<double>(), 80.0, 0.5);
    EXPECT_NEAR(v["RA.elbow.flex"].get<double>(), 45.0, 0.5);
    EXPECT_NEAR(v["TOR.yaw"].get<double>(), 12.0, 0.2);
    EXPECT_TRUE(s.contains("latency_ms"));
  }
  EXPECT_EQ(serve.stop(SIGINT), 0);
  std::remove(motion.c_str());
}

TEST(ServeCli, BadRigFileIsAUsageError) {
  const std::string rig = "/tmp/director-serve-bad-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(rig) << "flock:\n  baud: 12345\n";
  Director serve({"serve", "--rig", rig});
  EXPECT_EQ(serve.wait(), 2);
  std::remove(rig.c_str());
}

}  // namespace
}  // namespace director::rig
