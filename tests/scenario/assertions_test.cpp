// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of scenario/assertions.hpp: Judging a run.
#include "scenario/assertions.hpp"

#include <gtest/gtest.h>

namespace director::scenario {
namespace {

Scenario parsed(std::string_view text) {
  Scenario s;
  const Status st = parseScenario(text, "t.yaml", &s);
  EXPECT_TRUE(st) << st.reason();
  return s;
}

RunResult run() {
  RunResult r;
  DeviceFigures d;
  d.name = "glove-left";
  d.kind = "glove";
  d.link = "glove-left";
  d.nominalHz = 85;
  d.deliveredHz = 84.5;
  d.recordBytes = 20;
  d.emitted = 850;
  d.received = 849;
  r.devices.push_back(d);
  StageFigures s;
  s.device = "all";
  s.stage = "end-to-end";
  s.samplesMs = {1, 2, 3, 4, 10};
  r.latency.push_back(s);
  r.segments.push_back({1, "finger", 10.2, 14.1, 40, true});
  r.decisions.push_back({2.7, "command", "fly", {"fly 30 0.5 0.5 0.5 0.5"}, ""});
  r.decisions.push_back({14.5, "fused", "fly like this", {"bounce 30 0.5 0.5 0.5 0.5", "control 4 wings finger"}, ""});
  r.budgets.push_back({"glove-left", 115200, 1700, 11520, false});
  r.bodyFrames = 1000;
  r.clientFrames = 999;
  return r;
}

const CheckResult& only(const RunResult& r) {
  EXPECT_EQ(r.checks.size(), 1u);
  return r.checks.front();
}

constexpr std::string_view kHead = "rig: r\nduration_s: 10\n";

TEST(Judge, RateWithinTolerance) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - rate: {tolerance: 0.01}\n"), r);
  EXPECT_TRUE(only(r).pass) << only(r).actual;
  EXPECT_EQ(only(r).name, "rate glove-left");
  RunResult tight = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - rate: {tolerance: 0.001}\n"), tight);
  EXPECT_FALSE(only(tight).pass);
  EXPECT_EQ(only(tight).reason, "off by -0.59 %");
}

TEST(Judge, UnknownDeviceFails) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - rate: {device: eye}\n"), r);
  EXPECT_FALSE(only(r).pass);
  EXPECT_EQ(only(r).actual, "none in the rig");
}

TEST(Judge, LossWithoutFaultsAllowsOneInFlight) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - loss:\n"), r);
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_TRUE(r.checks[0].pass) << r.checks[0].actual;
  EXPECT_TRUE(r.checks[1].pass) << r.checks[1].actual;  // the client
  RunResult lossy = run();
  lossy.devices[0].received = 840;
  lossy.clientFrames = 990;
  judge(parsed(std::string(kHead) + "assertions:\n  - loss:\n"), lossy);
  EXPECT_FALSE(lossy.checks[0].pass);
  EXPECT_FALSE(lossy.checks[1].pass);
}

TEST(Judge, LossWithFaultsMustBeExplained) {
  const Scenario sc = parsed(std::string(kHead) +
                             "faults:\n  - {at: 2, link: glove-left, kind: drop, count: 3}\n"
                             "assertions:\n  - loss: {device: glove-left}\n");
  RunResult r = run();
  r.faults.push_back({2, "glove-left", "drop", "drop", 0.02, "glove-left"});
  r.devices[0].received = 848;  // two not decoded: 0 or 1 in flight + 1 or 2 lost to the drop
  judge(sc, r);
  EXPECT_TRUE(only(r).pass) << only(r).expected << " / " << only(r).actual;
  // A drop that cost nothing did not happen (or was not noticed): fail.
  RunResult none = run();
  none.faults = r.faults;
  none.devices[0].received = 850;
  judge(sc, none);
  EXPECT_FALSE(only(none).pass);
  // Far more lost than three dropped bytes can explain: fail.
  RunResult many = run();
  many.faults = r.faults;
  many.devices[0].received = 800;
  judge(sc, many);
  EXPECT_FALSE(only(many).pass);
}

TEST(Judge, LossBoundGrowsWithTheFault) {
  FaultSpec drop;
  drop.link = "glove-left";
  drop.fault.kind = "drop";
  drop.fault.count = 40;
  EXPECT_EQ(lossBound(drop, 20, 85, 0.1), 4u);
  FaultSpec silence;
  silence.device = "glove-left";
  silence.fault.kind = "silence";
  silence.fault.duration = 1s;
  EXPECT_EQ(lossBound(silence, 20, 85, 0.5), 130u);
  FaultSpec blink;  // a device's own kind, from its own row
  blink.device = "eye";
  blink.fault.kind = "blink";
  blink.fault.duration = 250ms;
  EXPECT_EQ(lossBound(blink, 10, 60, 0.25), 32u);  // ⌈(0.25 + 0.25) × 60⌉ + 2
}

TEST(Judge, LatencyPercentile) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - latency: {stage: end-to-end, p: 80, max_ms: 4}\n"), r);
  EXPECT_TRUE(only(r).pass) << only(r).actual;
  RunResult p99 = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - latency: {stage: end-to-end, p: 99, max_ms: 4}\n"), p99);
  EXPECT_FALSE(only(p99).pass);
  RunResult missing = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - latency: {stage: wire, max_ms: 4}\n"), missing);
  EXPECT_FALSE(only(missing).pass);
  EXPECT_EQ(only(missing).actual, "stage not measured");
}

TEST(Judge, RecoveryPerFault) {
  RunResult r = run();
  r.faults.push_back({2, "glove-left", "unplug", "unplug a", 0.8, "glove-left"});
  r.faults.push_back({5, "glove-left", "silence", "silence b", std::nullopt, "glove-left"});
  judge(parsed(std::string(kHead) + "assertions:\n  - recovery: {max_s: 1}\n"), r);
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_TRUE(r.checks[0].pass);
  EXPECT_EQ(r.checks[0].name, "recovery after unplug a");
  EXPECT_FALSE(r.checks[1].pass);
  EXPECT_EQ(r.checks[1].actual, "never recovered");
}

TEST(Judge, SegmentsAndCommands) {
  RunResult r = run();
  judge(parsed(std::string(kHead) +
               "assertions:\n"
               "  - segment: {pair: finger, start: [9, 11], min_length_s: 3}\n"
               "  - segment: {pair: shoulder, start: [9, 11]}\n"
               "  - command: {send: \"fly 30 0.5 0.5 0.5 0.5\", within: [2.4, 3.5]}\n"
               "  - command: {send: \"fly 30 0.5 0.5 0.5 0.5\", within: [0, 1]}\n"
               "  - commands: [\"fly 30 0.5 0.5 0.5 0.5\", \"bounce 30 0.5 0.5 0.5 0.5\", \"control 4 wings finger\"]\n"
               "  - commands: [\"fly 30 0.5 0.5 0.5 0.5\"]\n"),
        r);
  ASSERT_EQ(r.checks.size(), 6u);
  EXPECT_TRUE(r.checks[0].pass);
  EXPECT_FALSE(r.checks[1].pass);
  EXPECT_TRUE(r.checks[2].pass);
  EXPECT_FALSE(r.checks[3].pass);
  EXPECT_EQ(r.checks[3].actual, "sent at 2.700 s");
  EXPECT_TRUE(r.checks[4].pass);
  EXPECT_FALSE(r.checks[5].pass);
}

TEST(Judge, AgainstARigSkipsWhatNeedsTheScript) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - angles:\n  - commands: []\n  - segment: {pair: finger, start: [0, 1]}\n"),
        r, JudgeOptions{false});
  ASSERT_EQ(r.checks.size(), 3u);
  for (const auto& c : r.checks) EXPECT_TRUE(c.skipped) << c.name;
  EXPECT_TRUE(r.passed());
}

TEST(Judge, LineBudget) {
  RunResult r = run();
  judge(parsed(std::string(kHead) + "assertions:\n  - line-budget: {expect: ok}\n  - line-budget: {expect: exceeded}\n"), r);
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_TRUE(r.checks[0].pass);
  EXPECT_FALSE(r.checks[1].pass);
  EXPECT_EQ(r.checks[0].actual, "ok: glove-left needs 1700 of 11520 bytes/s");
}

}  // namespace
}  // namespace director::scenario
