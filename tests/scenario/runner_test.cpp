// SPDX-License-Identifier: MIT
/// @file
/// @brief Whole runs in virtual time, from scenario text: determinism, the verdicts, what faults
///        do to the figures.
#include "scenario/runner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "scenario/report.hpp"

namespace director::scenario {
namespace {

constexpr std::string_view kGloveRig = R"(rig:
  name: one-glove
  gloves:
    - {side: right, link: emulator, sensors: 18, rate_hz: 85}
)";

RunResult runText(const std::string& text, std::uint64_t seed = 1) {
  LoadedScenario l;
  const Status s = loadScenarioText(text, "inline.yaml", &l);
  EXPECT_TRUE(s) << s.reason();
  RunOptions o;
  o.mode = RunMode::Virtual;
  o.seed = seed;
  RunResult r;
  const Status run = runScenario(l, o, &r);
  EXPECT_TRUE(run) << run.reason();
  return r;
}

std::string withoutWall(const RunResult& r) {
  auto j = nlohmann::json::parse(reportJson(r));
  j.erase("wall");
  return j.dump();
}

TEST(Runner, SameSeedSameReport) {
  const std::string text = std::string(kGloveRig) +
                           "motion: flap-fingers\nduration_s: 3\nassertions:\n  - rate:\n  - loss:\n";
  const RunResult a = runText(text, 5), b = runText(text, 5), c = runText(text, 6);
  EXPECT_EQ(withoutWall(a), withoutWall(b));
  EXPECT_NE(withoutWall(a), withoutWall(c));  // the noise follows the seed
  EXPECT_TRUE(a.passed()) << reportJson(a);
  ASSERT_EQ(a.devices.size(), 1u);
  EXPECT_EQ(a.devices[0].name, "glove-right");
  EXPECT_NEAR(a.devices[0].deliveredHz, 85.0, 1.0);
  EXPECT_GT(a.devices[0].emitted, 240u);
}

TEST(Runner, ADroppedByteCostsARecordAndIsExplained) {
  const std::string text = std::string(kGloveRig) +
                           "duration_s: 3\nfaults:\n  - {at: 1, link: glove-right, kind: drop, count: 2}\n"
                           "assertions:\n  - loss:\n  - recovery: {max_s: 0.5}\n";
  const RunResult r = runText(text);
  ASSERT_EQ(r.faults.size(), 1u);
  ASSERT_TRUE(r.faults[0].recoverySeconds);
  EXPECT_GT(r.devices[0].emitted, r.devices[0].received);
  EXPECT_TRUE(r.passed()) << reportJson(r);
}

TEST(Runner, ARecordingIsAMotion) {
  // Two seconds of a right hand closing its fore finger, as `director record` writes them.
  bytes::Bytes file = bms::encodeRecordingStart({{"rig", "thesis"}});
  for (std::uint32_t n = 1; n <= 200; ++n) {
    body::BodyFrame f = bms::nanFrame();
    for (const body::Field& field : body::partLayout(body::Part::RightHand))
      body::setFieldValue(f, field, 0.0);
    f.angle(body::Dof::RightForeMcp) = 0.4 * n;
    bms::DataRecord d;
    d.frameSequence = d.recordSequence = n;
    d.mask = body::kMaskRH;
    d.modelUpdatedAt = Instant{std::chrono::milliseconds(10 * n)};
    d.sentAt = d.modelUpdatedAt;
    bms::quantizeFrame(f, d.mask, d.values);
    bms::appendEntry(file, d.sentAt, bms::encode(d));
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("director-runner-test-" + std::to_string(::getpid()) + ".bodydata");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  LoadedScenario l;
  const Status s = loadScenarioText(std::string(kGloveRig) + "motion: " + path.string() +
                                        "\nduration_s: 2\nassertions:\n  - rate:\n  - loss:\n",
                                    "inline.yaml", &l);
  std::filesystem::remove(path);
  ASSERT_TRUE(s) << s.reason();
  EXPECT_TRUE(l.motion.torsoAbsolute);
  ASSERT_TRUE(l.motion.duration());
  EXPECT_NEAR(*l.motion.duration(), 1.99, 1e-9);
  EXPECT_NEAR(l.motion.at(1.0).angle(body::Dof::RightForeMcp), 40.4, 1e-6);
  RunResult r;
  ASSERT_TRUE(runScenario(l, RunOptions{}, &r));
  EXPECT_TRUE(r.passed()) << reportJson(r);
}

TEST(Runner, AnUnknownFaultTargetIsABadFile) {
  LoadedScenario l;
  ASSERT_TRUE(loadScenarioText(std::string(kGloveRig) +
                                   "duration_s: 1\nfaults:\n  - {at: 0.5, device: eye, kind: blink}\n",
                               "inline.yaml", &l));
  RunResult r;
  const Status s = runScenario(l, RunOptions{}, &r);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason().find("no device 'eye' in the rig"), std::string::npos) << s.reason();
}

TEST(Runner, BadRigInlineNamesTheScenarioLine) {
  LoadedScenario l;
  const Status s = loadScenarioText("duration_s: 1\nrig:\n  name: x\n  glovez: []\n", "inline.yaml", &l);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason().find("inline.yaml"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("4"), std::string::npos) << s.reason();
}

}  // namespace
}  // namespace director::scenario
