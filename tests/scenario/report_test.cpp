// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of scenario/report.hpp: The bench's reports, as plain functions of a RunResult.
#include "scenario/report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

namespace director::scenario {
namespace {

RunResult sample() {
  RunResult r;
  r.scenario = "demo";
  r.file = "scenarios/demo.yaml";
  r.mode = "virtual";
  r.seed = 3;
  r.durationSeconds = 4.0;
  DeviceFigures d;
  d.name = "left-glove";
  d.kind = "glove";
  d.link = "glove0";
  d.nominalHz = 85;
  d.deliveredHz = 84.9;
  d.emitted = 340;
  d.received = 339;
  d.rateSeries = {{{0.5, 85.0}}, {{1.5, 84.0}}};
  d.interArrivalMs = {11.7, 11.8, 11.8, 12.0};
  r.devices.push_back(d);
  StageFigures s;
  s.device = "all";
  s.stage = "end-to-end";
  s.samplesMs = {1.0, 2.0, 3.0};
  s.ms = distributionOf(s.samplesMs);
  r.latency.push_back(s);
  r.utterances.push_back({2.0, 2.4, "fly"});
  r.segments.push_back({1, "finger", 1.0, 3.5, 40.0, true});
  r.decisions.push_back({2.7, "command", "fly", {"fly 30 0.5 0.5 0.5 0.5"}, "{}"});
  r.beeCommands.push_back("2.700 fly 30 0.5 0.5 0.5 0.5");
  r.energy.push_back({"finger", {{{0.0, 0.0}}, {{2.0, 50.0}}}});
  r.energyThreshold = 20;
  r.checks.push_back({"rate left-glove", "rate", "85 Hz ± 5 %", "84.9 Hz", true, false, ""});
  r.checks.push_back({"loss left-glove", "loss", "0 <lost> & \"x\"", "1", false, false, "1 record unexplained"});
  r.checks.push_back({"angles", "angles", "", "", false, true, "needs a scripted subject"});
  r.wall.seconds = 0.25;
  r.wall.processes = {ProcessCpu{"director bench", 42, 0.02, 0.01125, 12.5}};
  return r;
}

TEST(Distribution, NearestRankPercentiles) {
  const auto d = distributionOf({5, 1, 4, 2, 3});
  EXPECT_EQ(d.count, 5u);
  EXPECT_EQ(d.p50, 3.0);
  EXPECT_EQ(d.p99, 5.0);
  EXPECT_EQ(d.max, 5.0);
  EXPECT_EQ(d.mean, 3.0);
  EXPECT_EQ(percentile({}, 50), 0.0);
  EXPECT_EQ(percentile({10, 20, 30, 40}, 25), 10.0);
  EXPECT_EQ(percentile({10, 20, 30, 40}, 26), 20.0);
  // Selected, not sorted: the same ranks as a sort over shuffled values with ties.
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(static_cast<double>((i * 7919) % 997 / 10));
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const auto big = distributionOf(v);
  EXPECT_EQ(big.p50, sorted[499]);
  EXPECT_EQ(big.p90, sorted[899]);
  EXPECT_EQ(big.p99, sorted[989]);
  EXPECT_EQ(big.max, sorted.back());
}

TEST(Report, JsonHoldsEveryFigureAndTheVerdict) {
  const RunResult r = sample();
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.failures(), 1u);
  const auto j = nlohmann::json::parse(reportJson(r));
  EXPECT_EQ(j["scenario"], "demo");
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["failures"], 1);
  ASSERT_EQ(j["assertions"].size(), 3u);
  EXPECT_EQ(j["assertions"][2]["skipped"], true);
  EXPECT_EQ(j["devices"][0]["emitted"], 340);
  EXPECT_EQ(j["devices"][0]["inter_arrival_ms"]["p50"], 11.8);
  EXPECT_EQ(j["latency"][0]["ms"]["p99"], 3.0);
  EXPECT_EQ(j["decisions"][0]["sent"][0], "fly 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ(j["utterances"][0]["text"], "fly");
  EXPECT_EQ(j["wall"]["seconds"], 0.25);
  ASSERT_EQ(j["wall"]["processes"].size(), 1u);
  EXPECT_EQ(j["wall"]["processes"][0]["percent_of_one_core"], 12.5);
}

TEST(Report, OnlyTheWallSectionDependsOnTheMachine) {
  RunResult a = sample(), b = sample();
  b.wall.seconds = 9.0;
  b.wall.startedAt = "2026-01-01T00:00:00Z";
  auto ja = nlohmann::json::parse(reportJson(a)), jb = nlohmann::json::parse(reportJson(b));
  EXPECT_NE(ja, jb);
  ja.erase("wall");
  jb.erase("wall");
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(goldenText(a), goldenText(b));
}

TEST(Report, JunitHasOneCasePerCheckEscaped) {
  const std::string x = junitXml(sample());
  EXPECT_NE(x.find("tests=\"3\" failures=\"1\" skipped=\"1\""), std::string::npos);
  EXPECT_NE(x.find("<testcase classname=\"demo.rate\" name=\"rate left-glove\">"), std::string::npos);
  EXPECT_NE(x.find("<failure message=\"expected 0 &lt;lost&gt; &amp; &quot;x&quot;; actual 1; 1 "
                   "record unexplained\"/>"),
            std::string::npos);
  EXPECT_NE(x.find("<skipped message=\"needs a scripted subject\"/>"), std::string::npos);
  std::size_t cases = 0;
  for (auto p = x.find("<testcase"); p != std::string::npos; p = x.find("<testcase", p + 1)) ++cases;
  EXPECT_EQ(cases, 3u);
}

TEST(Report, HtmlIsSelfContainedWithPlots) {
  const std::string h = indexHtml(sample());
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_EQ(h.find("http://"), h.find("http://www.w3.org/2000/svg"));  // only the SVG namespace
  EXPECT_NE(h.find("FAILED"), std::string::npos);
  EXPECT_NE(h.find("Delivered rate per device"), std::string::npos);
  EXPECT_NE(h.find("left-glove: time between decoded samples"), std::string::npos);
  EXPECT_NE(h.find("Kinetic energy per joint pair"), std::string::npos);
  EXPECT_NE(h.find("Timeline"), std::string::npos);
  EXPECT_NE(h.find("<polyline"), std::string::npos);
  EXPECT_NE(h.find("0 &lt;lost&gt;"), std::string::npos);
}

TEST(Report, GoldenTextPinsCommandsSegmentsAndVerdicts) {
  const std::string t = goldenText(sample());
  EXPECT_NE(t.find("[bee commands]\n2.700 fly 30 0.5 0.5 0.5 0.5\n"), std::string::npos);
  EXPECT_NE(t.find("[segments]\nfinger 1.0 3.5\n"), std::string::npos);
  EXPECT_NE(t.find("pass rate left-glove\nFAIL loss left-glove\nskip angles\n"), std::string::npos);
}

TEST(Report, ProgressLine) {
  EXPECT_EQ(progressLine(sample(), 2.0), "elapsed   2.0/4.0 s  left-glove 84.9 Hz  checks 1/3");
  RunResult running = sample();
  running.checks.clear();
  running.plannedChecks = 7;
  EXPECT_EQ(progressLine(running, 2.0), "elapsed   2.0/4.0 s  left-glove 84.9 Hz  assertions 7");
}

}  // namespace
}  // namespace director::scenario
