// SPDX-License-Identifier: MIT
// Ring 4: `director serve --rig scenarios/rig-thesis.yaml --emulate` as a
// child process over real ptys, `director client` connecting over loopback
// and receiving the scripted posture; SIGINT stops the server with exit 0.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace director::rig {
namespace {

/// A child `director` with its stdout on a pipe (stderr goes to ours).
class Director {
 public:
  explicit Director(std::vector<std::string> args) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      std::string bin = DIRECTOR_BINARY;
      argv.push_back(bin.data());
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fds[0];
  }
  ~Director() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  Director(const Director&) = delete;
  Director& operator=(const Director&) = delete;

  /// The next line of stdout, waiting for it with poll() up to `timeout`.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[4096];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  int stop(int signal) {
    kill(pid_, signal);
    return wait();
  }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  bool exited_ = false;
  std::string buffer_;
};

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
