// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of scenario/scenario_file.hpp: Scenario files (docs/scenarios.md).
#include "scenario/scenario_file.hpp"

#include <gtest/gtest.h>

namespace director::scenario {
namespace {

Status parse(std::string_view text, Scenario* out) { return parseScenario(text, "t.yaml", out); }

std::string errorOf(std::string_view text) {
  Scenario s;
  const Status st = parse(text, &s);
  EXPECT_FALSE(st) << text;
  return st.reason();
}

TEST(ScenarioFile, ReadsEverySection) {
  constexpr std::string_view kText = R"(name: thesis
description: the thesis 1.3 interaction
rig: rig-thesis.yaml
subject: {stature_cm: 180}
motion: flap-fingers
utterances:
  - [0.5, 1.3, "direct a bee"]
  - {at: 2.0, end: 2.4, say: fly}
faults:
  - {at: 5, link: flock, kind: drop, count: 3}
  - {at: 6, device: left-glove, kind: unplug, for: 1.5}
duration_s: 30
seed: 7
assertions:
  - rate: {tolerance: 0.02}
  - loss:
  - latency: {stage: end-to-end, p: 99, max_ms: 25}
  - command: {send: "fly 30 0.5 0.5 0.5 0.5", within: [2.4, 3.5]}
  - commands: ["fly 30 0.5 0.5 0.5 0.5"]
  - segment: {pair: finger, start: [9, 11]}
  - line-budget: {expect: exceeded}
)";
  Scenario s;
  ASSERT_TRUE(parse(kText, &s)) << parse(kText, &s).reason();
  EXPECT_EQ(s.name, "thesis");
  EXPECT_EQ(s.rig.path, "rig-thesis.yaml");
  ASSERT_TRUE(s.subject.statureCm);
  EXPECT_EQ(*s.subject.statureCm, 180.0);
  EXPECT_EQ(s.motion.builtin, "flap-fingers");
  ASSERT_EQ(s.utterances.size(), 2u);
  EXPECT_EQ(s.utterances[0].text(), "direct a bee");
  EXPECT_EQ(s.utterances[1].start, kTimeZero + fromSeconds(2.0));
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_TRUE(s.faults[0].isLineFault());
  EXPECT_EQ(s.faults[0].fault.count, 3u);
  EXPECT_EQ(s.faults[1].device, "left-glove");
  EXPECT_EQ(s.faults[1].fault.duration, 1500ms);
  EXPECT_EQ(s.durationSeconds, 30.0);
  EXPECT_EQ(s.seed, 7u);
  ASSERT_EQ(s.checks.size(), 7u);
  EXPECT_EQ(s.checks[0].kind, CheckKind::Rate);
  EXPECT_EQ(s.checks[0].tolerance, 0.02);
  EXPECT_EQ(s.checks[1].kind, CheckKind::Loss);
  EXPECT_EQ(s.checks[2].maxMs, 25.0);
  EXPECT_EQ(s.checks[3].fromSeconds, 2.4);
  EXPECT_EQ(s.checks[4].sends.size(), 1u);
  EXPECT_EQ(s.checks[5].pair, segment::JointPair::Finger);
  EXPECT_TRUE(s.checks[6].budgetExceeded);
}

TEST(ScenarioFile, NameDefaultsToTheFileStem) {
  Scenario s;
  ASSERT_TRUE(parseScenario("rig: r.yaml\nduration_s: 1\n", "dir/flock-alone.yaml", &s));
  EXPECT_EQ(s.name, "flock-alone");
  EXPECT_EQ(s.motion.builtin, "");
}

TEST(ScenarioFile, InlineRigKeepsTheScenarioLineNumbers) {
  constexpr std::string_view kText = "duration_s: 1\nrig:\n  name: r\n  devices:\n    - a: 1\n# x\nseed: 2\n";
  Scenario s;
  ASSERT_TRUE(parse(kText, &s));
  EXPECT_TRUE(s.rig.path.empty());
  EXPECT_EQ(s.rig.firstLine, 3);
  // Two blank lines, then the dedented block: a parser of it reports line 3 for "name".
  EXPECT_EQ(s.rig.text, "\n\nname: r\ndevices:\n  - a: 1\n\n");
}

TEST(ScenarioFile, MotionFileOrInline) {
  Scenario s;
  ASSERT_TRUE(parse("rig: r.yaml\nduration_s: 1\nmotion: wave.yaml\n", &s));
  EXPECT_EQ(s.motion.script.path, "wave.yaml");
  ASSERT_TRUE(parse("rig: r.yaml\nduration_s: 1\nmotion:\n  name: w\n", &s));
  EXPECT_EQ(s.motion.script.text, "\n\n\nname: w\n\n");
}

TEST(ScenarioFile, ErrorsNameFileLineAndField) {
  EXPECT_EQ(errorOf("rig: r.yaml\nduration_s: 1\nassertions:\n  - rate: {tolerance: x}\n"),
            "t.yaml: line 4, column 23: assertions[0].rate.tolerance: expected a number");
  EXPECT_EQ(errorOf("rig: r.yaml\nduration_s: 1\nassertions:\n  - rat: {}\n"),
            "t.yaml: line 4, column 5: assertions[0]: unknown 'rat' (did you mean 'rate'?); "
            "expected one of rate, loss, latency, recovery, angles, segment, command, commands, "
            "line-budget");
  EXPECT_NE(errorOf("rig: r.yaml\nduration_s: 1\nfaults:\n  - {at: 2, link: a, device: b, kind: drop}\n")
                .find("line 4, column 5: faults[0]: name exactly one of 'link'"),
            std::string::npos);
  EXPECT_NE(errorOf("rig: r.yaml\nduration_s: 1\nfaults:\n  - {at: 2, link: a, kind: unplug}\n")
                .find("faults[0].kind: unknown 'unplug'"),
            std::string::npos);
  EXPECT_NE(errorOf("duration_s: 1\n").find("t.yaml: line 1, column 1: rig: missing"),
            std::string::npos)
      << errorOf("duration_s: 1\n");
  EXPECT_NE(errorOf("rig: r\nduration_s: 1\nbogus: 2\n").find("line 3, column 1: unknown field 'bogus'"),
            std::string::npos);
  EXPECT_NE(errorOf("rig: r\nduration_s: 1\nutterances:\n  - [3, 2, fly]\n")
                .find("line 4, column 5: utterances[0]: expected 0 <= START <= END"),
            std::string::npos);
  EXPECT_NE(errorOf("rig: r\nduration_s: [\n").find("t.yaml: line"), std::string::npos);
  EXPECT_NE(errorOf("rig: r\nduration_s: 2\nfaults:\n  - {at: 5, link: a, kind: drop}\n")
                .find("fires after the end of the run"),
            std::string::npos);
  EXPECT_NE(errorOf("rig: r\nduration_s: 2\nassertions:\n  - angles: {dofs: [left.knee]}\n")
                .find("unknown DOF 'left.knee'"),
            std::string::npos);
}

}  // namespace
}  // namespace director::scenario
