// SPDX-License-Identifier: MIT
/// @file
/// @brief The analyzer without a browser: a region's segments are the
///        segmenter's own over that region; series are bounded and carry the
///        quantities they name; the protocol's requests (analyze, save, load)
///        answer with the payload or the reason; the report is written.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/segment/segmenter_file.hpp"
#include "io/file.hpp"
#include "server/viewer/analyzer.hpp"
#include "tests/server/viewer/test_recording.hpp"

namespace director::viewer {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using segment::JointPair;

/// 14 s: a strong flap (±30° at 2 Hz, 2–5.5 s) and a gentle one (±15° at
/// 1 Hz, 8–11.5 s) of the left shoulder.
const LoadedRecording& twoFlaps() {
  static const LoadedRecording rec = [] {
    const fs::path path = testing::writeRecording(
        "analyzer.bodydata", testing::flapFrames(14.0, {{2.0, 3.5, 30.0, 2.0}, {8.0, 3.5, 20.0, 1.5}}));
    LoadedRecording r;
    EXPECT_TRUE(loadRecording(path, r));
    return r;
  }();
  return rec;
}

/// The largest finite value (NaN marks stale or not yet measured).
double finiteMax(const std::vector<double>& v, std::size_t from = 0) {
  double m = 0.0;
  for (std::size_t i = from; i < v.size(); ++i)
    if (std::isfinite(v[i])) m = std::max(m, v[i]);
  return m;
}

TEST(Analyzer, ARegionsSegmentsAreTheSegmentersOwn) {
  const LoadedRecording& rec = twoFlaps();
  segment::SegmenterConfig c;
  Analysis a;
  ASSERT_TRUE(analyze(rec, c, 0.0, rec.durationS(), 1500, &a));
  ASSERT_EQ(a.keptCount(), 2U);
  std::vector<segment::Segment> discarded;
  const auto kept = segment::segmentRecording(rec.frames, c, &discarded);
  ASSERT_EQ(kept.size(), 2U);
  std::size_t k = 0;
  for (const auto& s : a.segments) {
    if (!s.kept) continue;
    EXPECT_EQ(s.pair, kept[k].pair);
    EXPECT_DOUBLE_EQ(s.startS, toSeconds(kept[k].start));
    EXPECT_DOUBLE_EQ(s.endS, toSeconds(kept[k].end));
    ++k;
  }
  EXPECT_EQ(a.segments.size(), kept.size() + discarded.size());

  // A threshold above the gentle flap keeps only the strong one; a region
  // around the gentle flap alone starts the segmenter there.
  c.threshold = 100.0;
  ASSERT_TRUE(analyze(rec, c, 0.0, rec.durationS(), 1500, &a));
  EXPECT_EQ(a.keptCount(), 1U);
  c.threshold.reset();
  ASSERT_TRUE(analyze(rec, c, 7.0, 14.0, 1500, &a));
  ASSERT_EQ(a.keptCount(), 1U);
  EXPECT_GT(a.segments.front().startS, 8.0);
  EXPECT_EQ(a.frames, 700U);
  // A shorter minimum length keeps what the 3 s rule discards, a longer one
  // keeps nothing.
  c.minSegment = fromSeconds(10.0);
  ASSERT_TRUE(analyze(rec, c, 0.0, rec.durationS(), 1500, &a));
  EXPECT_EQ(a.keptCount(), 0U);
  EXPECT_EQ(a.segments.size(), 2U);
}

TEST(Analyzer, SeriesAreBoundedAndCarryTheirQuantities) {
  const LoadedRecording& rec = twoFlaps();
  Analysis a;
  ASSERT_TRUE(analyze(rec, {}, 0.0, rec.durationS(), 500, &a));
  ASSERT_LE(a.t.size(), 500U);
  ASSERT_GE(a.t.size(), 400U);
  for (const auto& v : a.speed) EXPECT_EQ(v.size(), a.t.size());
  for (const auto& v : a.angle) EXPECT_EQ(v.size(), a.t.size());
  // Left shoulder elevation: 60° at rest, 30° ± 30° flapping.
  const auto& shoulder = a.angle[0];
  EXPECT_NEAR(shoulder.front(), 60.0, 0.1);
  const auto [lo, hi] = std::minmax_element(shoulder.begin(), shoulder.end());
  EXPECT_NEAR(*lo, 30.0, 2.0);
  EXPECT_NEAR(*hi, 90.0, 2.0);
  // The left elbow point moves with the flap, the right one does not.
  const double leftPeak = finiteMax(a.speed[0]);
  const double rightPeak = finiteMax(a.speed[3]);
  EXPECT_GT(leftPeak, 50.0);
  EXPECT_LT(rightPeak, 0.5);
  // Joint energy is the kinetic-energy model's per joint value: its
  // filtered pair stream is what the streams plot shows under that model.
  const double peakJoint = finiteMax(a.jointEnergy[0]);
  const double peakStream = finiteMax(a.streams[0]);
  EXPECT_GT(peakJoint, peakStream);
  EXPECT_GT(peakStream, 100.0);
  // Bad regions and sizes are refused with the reason.
  EXPECT_FALSE(analyze(rec, {}, 20.0, 30.0, 500, &a));
  EXPECT_FALSE(analyze(rec, {}, 5.0, 1.0, 500, &a));
  EXPECT_FALSE(analyze(rec, {}, 0.0, 1.0, 1, &a));
}

Json ask(AnalyzerSession& s, const Json& request) {
  const Json r = Json::parse(s.handle(request.dump()));
  EXPECT_EQ(r["type"], "reply");
  if (request.contains("id")) {
    EXPECT_EQ(r["id"], request["id"]);
  }
  return r;
}

TEST(Analyzer, TheProtocolsRequests) {
  const fs::path file = testing::tempFile("viewer", "analyzer.segmenter.yaml");
  fs::remove(file);
  AnalyzerSession session(twoFlaps(), {{}, file});
  const Json hello = Json::parse(session.hello());
  EXPECT_EQ(hello["protocol"], "director-analyzer");
  EXPECT_EQ(hello["parts"].size(), kAnalyzerPartCount);
  EXPECT_EQ(hello["joints"][0], "left.shoulder.elevation");
  EXPECT_EQ(hello["settings"]["threshold"], 20.0);
  EXPECT_EQ(hello["segmenterFile"], file.string());

  // analyze: the page's settings (the segmenter file's fields) and region.
  Json settings = hello["settings"];
  Json r = ask(session, {{"type", "analyze"}, {"id", 1}, {"settings", settings}, {"points", 300}});
  ASSERT_TRUE(r["ok"].get<bool>()) << r;
  EXPECT_EQ(r["analysis"]["kept"], 2);
  EXPECT_LE(r["analysis"]["t"].size(), 300U);
  EXPECT_EQ(r["analysis"]["segments"][0]["pair"], "shoulder");
  settings["threshold"] = 100;
  r = ask(session, {{"type", "analyze"}, {"id", 2}, {"settings", settings}, {"region", {0, 14}}});
  EXPECT_EQ(r["analysis"]["kept"], 1);

  // Bad settings are refused by the segmenter file's own rules.
  Json bad = settings;
  bad["cutoff_hz"] = nullptr;
  r = ask(session, {{"type", "analyze"}, {"id", 3}, {"settings", bad}});
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_NE(r["reason"].get<std::string>().find("cutoff_hz: expected a number"), std::string::npos)
      << r;
  bad = settings;
  bad["weights"]["elbow"] = -1;
  r = ask(session, {{"type", "analyze"}, {"id", 4}, {"settings", bad}});
  EXPECT_NE(r["reason"].get<std::string>().find("weights.elbow"), std::string::npos) << r;
  r = ask(session, {{"type", "analyze"}, {"id", 5}, {"settings", settings}, {"region", {3}}});
  EXPECT_NE(r["reason"].get<std::string>().find("region"), std::string::npos) << r;
  r = ask(session, {{"type", "fly"}, {"id", 6}});
  EXPECT_NE(r["reason"].get<std::string>().find("unknown 'fly'"), std::string::npos) << r;
  EXPECT_FALSE(Json::parse(session.handle("not json"))["ok"].get<bool>());

  // save writes the segmenter file; load reads it back.
  settings["model"] = "momentum";
  settings["threshold"] = 4.5;
  r = ask(session, {{"type", "save"}, {"id", 7}, {"settings", settings}});
  ASSERT_TRUE(r["ok"].get<bool>()) << r;
  Status status;
  const std::string text = io::readTextFile(file, status);
  ASSERT_TRUE(status);
  EXPECT_EQ(r["text"], text);
  segment::SegmenterConfig c;
  ASSERT_TRUE(segment::parseSegmenterFile(text, "saved", &c));
  EXPECT_EQ(c.model, segment::AttentionModel::Momentum);
  EXPECT_EQ(c.thresholdValue(), 4.5);
  r = ask(session, {{"type", "load"}, {"id", 8}});
  ASSERT_TRUE(r["ok"].get<bool>()) << r;
  EXPECT_EQ(r["settings"], settings);
  r = ask(session, {{"type", "load"}, {"id", 9}, {"text", "segmenter: 1\nthreshold: x\n"},
                    {"name", "up.yaml"}});
  EXPECT_EQ(r["reason"], "up.yaml: line 2, column 12: threshold: expected a number");
  r = ask(session, {{"type", "load"}, {"id", 10}, {"path", (file.string() + ".missing")}});
  EXPECT_FALSE(r["ok"].get<bool>());
  EXPECT_EQ(session.refused(), 7U);
  fs::remove(file);
}

TEST(Analyzer, TheReportHoldsTheSamePlotsAndSettings) {
  const LoadedRecording& rec = twoFlaps();
  Analysis a;
  ASSERT_TRUE(analyze(rec, {}, 0.0, rec.durationS(), 400, &a));
  const fs::path dir = testing::tempFile("viewer", "analyzer-report");
  fs::remove_all(dir);
  ASSERT_TRUE(writeAnalyzerReport(dir, DIRECTOR_WEB_ROOT, rec, a));
  for (const char* f : {"index.html", "analysis.js", "analyzer-plots.js", "analyzer-report.js",
                        "analyzer.css", "uPlot.iife.min.js", "uPlot.min.css",
                        "settings.segmenter.yaml"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  Status status;
  std::string js = io::readTextFile(dir / "analysis.js", status);
  const std::string prefix = "window.DIRECTOR_ANALYSIS = ";
  ASSERT_EQ(js.rfind(prefix, 0), 0U);
  js = js.substr(prefix.size(), js.rfind(';') - prefix.size());
  const Json data = Json::parse(js);
  EXPECT_EQ(data["analysis"]["kept"], 2);
  EXPECT_EQ(data["analysis"]["t"].size(), a.t.size());
  EXPECT_EQ(data["segmenterFile"], segment::formatSegmenterFile(a.config));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace director::viewer
