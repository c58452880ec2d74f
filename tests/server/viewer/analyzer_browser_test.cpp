// SPDX-License-Identifier: MIT
/// @file
/// @brief The analyzer page in a real browser (Debian's headless Chromium over the DevTools
///        protocol, label `browser`): `director analyze` on a recording with a strong and a gentle
///        flap; no console error; the segments on the page are the segmenter's; the threshold
///        changed through the page changes the segment count; a region dragged with the mouse and
///        set with the sliders is segmented alone; Save writes the segmenter file that `director
///        direct --segmenter` then runs with, byte for byte; the static `--report` opens from disk.
///        Screenshots: build/test-output/analyzer.png (the first analysis; docs/images/analyzer.png
///        is a copy), analyzer-momentum.png (the last), analyzer-report.png.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/segment/segmenter_file.hpp"
#include "io/file.hpp"
#include "server/viewer/analyzer.hpp"
#include "tests/server/viewer/test_recording.hpp"
#include "tests/support/browser_page.hpp"
#include "tests/support/chromium.hpp"
#include "tests/support/director_process.hpp"

namespace director::viewer {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using director::testing::Chromium;
using director::testing::DirectorProcess;
using Json = nlohmann::json;

using director::testing::joinedConsole;
using director::testing::testOutputDir;

/// Evaluates in the page, failing the test with the reason (tests/support/browser_page.hpp).
Json eval(Chromium& browser, const std::string& js, std::chrono::milliseconds timeout = 15s) {
  return director::testing::evaluateOrFail(browser, js, timeout);
}

/// The analysis shown once `predicate` (JS, of `a`) holds for it.
Json analysisWhen(Chromium& browser, const std::string& predicate) {
  return eval(browser,
              "directorAnalyzer.waitFor(() => { const a = directorAnalyzer.analysis;"
              " return a && (" + predicate + ") && a; }, 15000)"
              ".then(a => ({kept: a.kept, discarded: a.discarded, threshold: a.threshold,"
              " region: a.region, segments: a.segments}))",
              20s);
}

/// Sets a form field as a user would (its value, then its change event).
void setField(Chromium& browser, const std::string& id, const std::string& value,
              const char* event = "change") {
  eval(browser, "(() => { const e = document.getElementById('" + id + "'); e.value = '" + value +
                    "'; e.dispatchEvent(new Event('" + event +
                    "', {bubbles: true})); return true; })()");
}

TEST(AnalyzerBrowser, ThresholdRegionAndSavedSettingsThroughThePage) {
  const fs::path dir = testOutputDir();
  const std::string tag = std::to_string(getpid());
  const fs::path recording = dir / ("analyzer-" + tag + ".bodydata");
  const fs::path saved = dir / ("analyzer-" + tag + ".segmenter.yaml");
  fs::remove(saved);
  testing::writeRecordingAt(
      recording, testing::flapFrames(14.0, {{2.0, 3.5, 30.0, 2.0}, {8.0, 3.5, 20.0, 1.5}}));
  LoadedRecording rec;
  ASSERT_TRUE(loadRecording(recording, rec));

  DirectorProcess analyzer({"analyze", recording.string(), "--view", "127.0.0.1:0",
                            "--segmenter", saved.string()});
  const auto url = analyzer.readLine(20s);
  ASSERT_TRUE(url && url->rfind("analyzer http://", 0) == 0) << url.value_or("(none)");

  io::RealtimeRunner runner;
  Chromium browser(runner, dir / "analyzer-chromium.log");
  ASSERT_TRUE(browser.ok()) << browser.error();
  std::string why;
  ASSERT_TRUE(browser.open(url->substr(9), 30s, &why)) << why;
  EXPECT_EQ(eval(browser, "directorAnalyzer.waitFor(() => directorAnalyzer.hello, 15000)"
                          ".then(h => h.protocol)"),
            "director-analyzer");

  // The thesis's settings: both flaps are kept, as the segmenter says.
  const Json first = analysisWhen(browser, "a.threshold === 20");
  const auto expected = segment::segmentRecording(rec.frames, {});
  ASSERT_EQ(first["kept"], expected.size());
  ASSERT_EQ(expected.size(), 2U);
  std::size_t k = 0;
  for (const Json& s : first["segments"]) {
    if (!s["kept"].get<bool>()) continue;
    EXPECT_NEAR(s["start"].get<double>(), toSeconds(expected[k].start), 1e-6);
    EXPECT_NEAR(s["end"].get<double>(), toSeconds(expected[k].end), 1e-6);
    ++k;
  }
  EXPECT_EQ(eval(browser, "document.getElementById('segment-rows').querySelectorAll('tr.kept').length"),
            2);
  EXPECT_EQ(eval(browser, "document.querySelectorAll('.plot canvas').length"), 3);
  ASSERT_TRUE(browser.screenshot(dir / "analyzer.png", &why)) << why;

  // A threshold above the gentle flap: one segment, at once.
  setField(browser, "threshold", "100");
  EXPECT_EQ(analysisWhen(browser, "a.threshold === 100")["kept"], 1);
  // The logarithmic slider moves the threshold too (10^1 = 10: both kept).
  setField(browser, "threshold-slider", "1", "input");
  EXPECT_EQ(analysisWhen(browser, "a.threshold === 10")["kept"], 2);

  // A region dragged across the streams plot with the mouse: 7 s to the end.
  const Json box = eval(browser,
                        "(() => { const o = document.querySelector('#streams-plot .u-over');"
                        " const r = o.getBoundingClientRect(); const u = directorAnalyzer.analysis;"
                        " return {left: r.left, top: r.top, width: r.width, height: r.height,"
                        " from: u.t[0], to: u.t[u.t.length - 1]}; })()");
  const auto xAt = [&](double seconds) {
    return box["left"].get<double>() + box["width"].get<double>() *
                                           (seconds - box["from"].get<double>()) /
                                           (box["to"].get<double>() - box["from"].get<double>());
  };
  const double y = box["top"].get<double>() + box["height"].get<double>() / 2;
  const auto mouse = [&](const char* type, double x) {
    Json e{{"type", type}, {"x", x}, {"y", y}, {"button", "left"}, {"clickCount", 1}};
    if (std::string(type) == "mouseMoved") e["buttons"] = 1;
    EXPECT_FALSE(browser.call("Input.dispatchMouseEvent", e, 5s).contains("error"));
  };
  mouse("mouseMoved", xAt(7.0));
  mouse("mousePressed", xAt(7.0));
  for (double t = 7.5; t <= 13.9; t += 0.8) mouse("mouseMoved", xAt(t));
  mouse("mouseMoved", xAt(13.95));
  mouse("mouseReleased", xAt(13.95));
  const Json dragged = analysisWhen(browser, "a.region[0] > 5");
  EXPECT_NEAR(dragged["region"][0].get<double>(), 7.0, 0.1) << dragged["region"];
  EXPECT_NEAR(dragged["region"][1].get<double>(), 13.95, 0.1) << dragged["region"];
  EXPECT_EQ(dragged["kept"], 1) << "the gentle flap alone";
  EXPECT_GT(dragged["segments"][0]["start"].get<double>(), 8.0);
  // The sliders: back to the whole recording, then 0 to 6 s.
  eval(browser, "document.getElementById('region-all').click(), true");
  EXPECT_EQ(analysisWhen(browser, "a.region[0] === 0 && a.region[1] > 13.9")["kept"], 2);
  eval(browser, "(() => { const e = document.getElementById('region-to'); e.value = '6';"
                " e.dispatchEvent(new Event('input')); return true; })()");
  EXPECT_EQ(analysisWhen(browser, "a.region[1] === 6")["kept"], 1);

  // Other settings, then Save: the file is what the page shows.
  setField(browser, "model", "momentum");
  EXPECT_EQ(analysisWhen(browser, "a.settings.model === 'momentum'")["threshold"], 6);
  setField(browser, "min-length", "2.5");
  setField(browser, "weight-wrist", "0.3");
  analysisWhen(browser, "a.settings.weights.wrist === 0.3 && a.settings.min_length_s === 2.5");
  ASSERT_TRUE(fs::path(eval(browser, "document.getElementById('file-path').value").get<std::string>()) ==
              saved);
  eval(browser, "document.getElementById('save').click(), true");
  const Json savedReply =
      eval(browser, "directorAnalyzer.waitFor(() => directorAnalyzer.lastSaved, 10000)");
  Status status;
  const std::string file = io::readTextFile(saved, status);
  ASSERT_TRUE(status) << status.reason();
  EXPECT_EQ(savedReply["text"], file);
  segment::SegmenterConfig c;
  ASSERT_TRUE(segment::parseSegmenterFile(file, saved.string(), &c));
  EXPECT_EQ(c.model, segment::AttentionModel::Momentum);
  EXPECT_EQ(c.thresholdValue(), 6.0);
  EXPECT_EQ(c.minSegmentValue(), 2500ms);
  EXPECT_EQ(c.inertia[2], 0.3);

  // `director direct --segmenter` runs its controller with exactly that.
  const fs::path used = dir / ("analyzer-" + tag + ".used.yaml");
  const std::string command = std::string(DIRECTOR_BINARY) + " direct --transcript " +
                              DIRECTOR_SOURCE_DIR "/scenarios/bee/thesis-1.3.transcript" +
                              " --gesture finger@10+4 --seconds 20 --segmenter " +
                              saved.string() + " --show-segmenter > /dev/null 2> " + used.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(io::readTextFile(used, status), file);

  // Load the file back into a page whose form was changed.
  setField(browser, "threshold", "50");
  analysisWhen(browser, "a.threshold === 50");
  eval(browser, "document.getElementById('load').click(), true");
  EXPECT_EQ(analysisWhen(browser, "a.threshold === 6")["kept"], 1);
  // A bad value is refused with the field named, and the page goes on.
  setField(browser, "cutoff", "");
  EXPECT_NE(eval(browser, "directorAnalyzer.waitFor(() => directorAnalyzer.errors.find(e =>"
                          " e.includes('cutoff_hz')), 10000)")
                .get<std::string>()
                .find("cutoff_hz: expected a number"),
            std::string::npos);
  setField(browser, "cutoff", "0.3333333333333333");
  eval(browser, "document.getElementById('region-all').click(), true");
  analysisWhen(browser, "a.region[1] > 13.9 && a.settings.cutoff_hz > 0.33");
  ASSERT_TRUE(browser.screenshot(dir / "analyzer-momentum.png", &why)) << why;
  EXPECT_TRUE(browser.consoleErrors().empty()) << joinedConsole(browser.consoleErrors());
  EXPECT_EQ(analyzer.stop(SIGINT), 0);

  // The static report of the saved settings opens from disk.
  const fs::path report = dir / ("analyzer-report-" + tag);
  fs::remove_all(report);
  DirectorProcess reporter({"analyze", recording.string(), "--segmenter", saved.string(),
                            "--report", report.string()});
  const auto line = reporter.readLine(30s);
  ASSERT_TRUE(line && line->rfind("report ", 0) == 0) << line.value_or("(none)");
  EXPECT_EQ(reporter.wait(), 0);
  Chromium reader(runner, dir / "analyzer-report-chromium.log");
  ASSERT_TRUE(reader.ok()) << reader.error();
  ASSERT_TRUE(reader.open("file://" + (report / "index.html").string(), 30s, &why)) << why;
  EXPECT_EQ(eval(reader, "window.directorReport.drawn()"), 1);
  EXPECT_EQ(eval(reader, "window.directorReport.analysis.settings.model"), "momentum");
  EXPECT_EQ(eval(reader, "document.querySelectorAll('#streams-plot canvas').length"), 1);
  ASSERT_TRUE(reader.screenshot(dir / "analyzer-report.png", &why)) << why;
  EXPECT_TRUE(reader.consoleErrors().empty()) << joinedConsole(reader.consoleErrors());
  fs::remove(recording);
  fs::remove(used);
}

}  // namespace
}  // namespace director::viewer
