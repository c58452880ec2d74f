// SPDX-License-Identifier: MIT
/// @file
/// @brief Rig files: the shipped ones parse to what they say; every bad field is rejected with
///        "<file>:<line>: <field>: <reason>".
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "rig/rig_file.hpp"

namespace director::rig {
namespace {

std::string readShipped(const std::string& name) {
  std::ifstream in(std::string(DIRECTOR_SOURCE_DIR) + "/scenarios/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RigFile, ThesisRigParses) {
  RigFile rig;
  const Status s = parseRigFile(readShipped("rig-thesis.yaml"), "rig-thesis.yaml", &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  EXPECT_EQ(rig.name, "thesis");
  ASSERT_TRUE(rig.flock);
  EXPECT_EQ(rig.flock->links, std::vector<std::string>{"emulator"});
  EXPECT_EQ(rig.flock->birds, 4);
  EXPECT_FALSE(rig.flock->erc);
  EXPECT_DOUBLE_EQ(rig.flock->measurementRateHz, 100.0);
  ASSERT_EQ(rig.gloves.size(), 2u);
  EXPECT_EQ(rig.gloves[0].side, body::Side::Left);
  EXPECT_EQ(rig.gloves[1].sensors, 18);
  EXPECT_DOUBLE_EQ(rig.gloves[1].rateHz, 85.0);
  ASSERT_TRUE(rig.eye);
  EXPECT_EQ(rig.eye->protocol, eye::EyeProtocol::Iscan);
  EXPECT_DOUBLE_EQ(rig.eye->rateHz, 60.0);
  EXPECT_EQ(rig.eye->effectiveBaud(), 115200);
  // On sample by default, with the newest sample as the filter.
  EXPECT_EQ(rig.modelUpdate.mode, UpdateMode::OnSample);
  EXPECT_EQ(rig.filters.birdFilter, body::FilterMode::Latest);
  EXPECT_DOUBLE_EQ(rig.frameRateHz(), 100.0 + 85.0 + 85.0 + 60.0);
  // The body rig is the default one (Figure 3.3), with the devices worn.
  EXPECT_EQ(rig.body.birds.size(), 4u);
  ASSERT_NE(rig.body.birdUnit(3), nullptr);
  EXPECT_EQ(rig.body.birdUnit(3)->site, body::Site::RightCuff);
  EXPECT_EQ(rig.body.gloves.size(), 2u);
  EXPECT_TRUE(rig.body.eyeTracker);
  EXPECT_EQ(rig.body.transmitter.hemisphere, body::Hemisphere::Aft);
  EXPECT_DOUBLE_EQ(rig.body.transmitter.fullScaleInch, 72.0);
  // Same as the built-in thesis rig.
  const RigFile builtin = thesisRig();
  EXPECT_EQ(builtin.body.birds.size(), rig.body.birds.size());
  EXPECT_EQ(builtin.links(), rig.links());
}

TEST(RigFile, SerialExampleParses) {
  RigFile rig;
  const Status s =
      parseRigFile(readShipped("rig-serial-example.yaml"), "rig-serial-example.yaml", &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  ASSERT_TRUE(rig.flock);
  EXPECT_EQ(rig.flock->links.front(), "/dev/ttyUSB0");
  EXPECT_EQ(rig.gloves[1].link, "serial:/dev/ttyS0");
  EXPECT_EQ(rig.eye->link, "tcp:192.168.1.20:4001");
  rig.forceEmulators();
  for (const auto& [device, link] : rig.links()) EXPECT_EQ(link, "emulator") << device;
}

TEST(RigFile, FixedCycleKeepsTheThesisAveraging) {
  RigFile rig;
  Status s = parseRigFile("model_update: {mode: fixed, hz: 50}\n", "r.yaml", &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  EXPECT_EQ(rig.modelUpdate.mode, UpdateMode::Fixed);
  EXPECT_DOUBLE_EQ(rig.modelUpdate.hz, 50.0);
  EXPECT_DOUBLE_EQ(rig.frameRateHz(), 50.0);
  EXPECT_EQ(rig.filters.gloveFilter, body::FilterMode::Average);
  s = parseRigFile("model_update: {mode: fixed}\nfilters: {birds: median3+average}\n", "r.yaml",
                   &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  EXPECT_DOUBLE_EQ(rig.modelUpdate.hz, 100.0);
  EXPECT_EQ(rig.filters.birdFilter, body::FilterMode::Median3ThenAverage);
  s = parseRigFile("filters: {birds: median3}\n", "r.yaml", &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  EXPECT_EQ(rig.modelUpdate.mode, UpdateMode::OnSample);
  EXPECT_EQ(rig.filters.birdFilter, body::FilterMode::Median3);
  EXPECT_EQ(rig.filters.eyeFilter, body::FilterMode::Latest);
}

TEST(RigFile, DefaultsAndPortPerBird) {
  RigFile rig;
  const Status s = parseRigFile(
      "flock:\n  links: [emulator, emulator, emulator, emulator]\n", "pb.yaml", &rig);
  ASSERT_TRUE(s.isOk()) << s.toString();
  EXPECT_EQ(rig.flock->links.size(), 4u);
  EXPECT_TRUE(rig.gloves.empty());
  EXPECT_FALSE(rig.eye);
  EXPECT_FALSE(rig.body.eyeTracker);
  EXPECT_TRUE(rig.body.gloves.empty());
  EXPECT_EQ(rig.links().front().first, "flock-1");
}

struct BadCase {
  const char* text;
  const char* expected;  // a prefix-free substring: "<file>:<line>: <field>: <reason start>"
};

class RigFileErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(RigFileErrors, NamesFileLineAndField) {
  RigFile rig;
  const Status s = parseRigFile(GetParam().text, "bad.yaml", &rig);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.reason().find(GetParam().expected), std::string::npos) << s.reason();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RigFileErrors,
    ::testing::Values(
        BadCase{"name: x\nflok: {}\n", "bad.yaml:2: unknown field 'flok' (did you mean 'flock'?)"},
        BadCase{"flock:\n  baud: 12345\n", "bad.yaml:2: flock.baud: expected 1200"},
        BadCase{"flock:\n  birds: 20\n", "bad.yaml:2: flock.birds: expected 1..13"},
        BadCase{"flock:\n  links: [emulator, emulator]\n",
                "bad.yaml:2: flock.links: expected 1 link"},
        BadCase{"flock:\n  format: position\n", "bad.yaml:2: flock.format: expected position-angles"},
        BadCase{"flock:\n  link: pty\n", "bad.yaml:2: flock.link: 'pty' is the emulator side"},
        BadCase{"flock: {}\ngloves:\n  - {side: left}\n  - {side: left}\n",
                "bad.yaml:4: gloves[1].side: side used twice"},
        BadCase{"gloves:\n  - {side: left, sensors: 20}\n",
                "bad.yaml:2: gloves[0].sensors: expected 18 or 22"},
        BadCase{"gloves:\n  - {side: middle}\n", "bad.yaml:2: gloves[0].side: expected left or right"},
        BadCase{"gloves:\n  - {side: left, rate: 85}\n",
                "bad.yaml:2: gloves[0]: unknown field 'rate'"},
        BadCase{"eye:\n  protocol: tobii\n", "bad.yaml:2: eye.protocol: expected iscan or asl"},
        BadCase{"eye:\n  rate_hz: 50\n", "bad.yaml:2: eye.rate_hz: expected 59.94, 60, 120 or 240"},
        BadCase{"model_update_hz: 100\n", "bad.yaml:1: model_update_hz: replaced by model_update"},
        BadCase{"model_update: {mode: fixed, hz: 0}\n", "bad.yaml:1: model_update.hz"},
        BadCase{"model_update: {mode: sometimes}\n", "bad.yaml:1: model_update.mode: expected"},
        BadCase{"model_update: {hz: 50}\n", "bad.yaml:1: model_update.hz: only with mode: fixed"},
        BadCase{"filters: {birds: average}\n",
                "bad.yaml:1: filters.birds: average averages the samples between two update"},
        BadCase{"filters: {eye: median3+average}\n", "bad.yaml:1: filters.eye: median3+average"},
        BadCase{"filters: {birds: mean}\n", "bad.yaml:1: filters.birds: expected latest"},
        BadCase{"body:\n  birds:\n    - {unit: 1, site: knee}\n",
                "bad.yaml:3: body.birds[0].site: expected left.cuff"},
        BadCase{"body:\n  gloves: []\n", "bad.yaml:2: body.gloves: not here"},
        BadCase{"flock: {erc: true}\n", "bad.yaml:1: flock.erc: an extended-range transmitter"},
        BadCase{"flock: {birds: 2}\n", "body.birds: unit 3 is not a bird of the flock"},
        BadCase{"name: x\nwatchdog_ms: 5\n", "bad.yaml:2: watchdog_ms"},
        BadCase{"flock: [1, 2\n", "bad.yaml:"}));

}  // namespace
}  // namespace director::rig
