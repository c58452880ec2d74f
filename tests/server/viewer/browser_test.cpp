// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer page in a real browser (Debian's headless Chromium over the DevTools protocol,
///        tests/support/chromium.hpp), label `browser`: - live: `director live` on the emulated
///        thesis rig, the subject flapping, the bee in process: no console error, frames at
///        60 Hz ± 10 %, the drawn shoulder angle moves with the subject, "fly" typed in the text
///        box gives a `fly` command in the decision log and makes the bee fly (its drawn wings
///        move), a screenshot; - DataView:
///        `director view` on a recording `director record` made from `director serve --emulate` in
///        this test: seeking shows that instant, the colouring is the selected attention model's
///        energy at that frame, the speed sets how fast the position moves, a screenshot.
///        Screenshots: build/test-output/ (docs/images/ has one of each).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/segment/segmenter.hpp"
#include "server/viewer/dataview.hpp"
#include "server/viewer/viewer_server.hpp"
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
Json eval(Chromium& browser, const std::string& js, std::chrono::milliseconds timeout = 10s) {
  return director::testing::evaluateOrFail(browser, js, timeout);
}

/// min and max of a drawn quantity over `ms` of the page's animation frames.
std::string rangeOver(const std::string& expr, int ms) {
  return "new Promise(resolve => { let lo = Infinity, hi = -Infinity; const t0 = performance.now();"
         " function f() { const a = " +
         expr +
         "; if (a !== null && a !== undefined) {"
         " lo = Math.min(lo, a); hi = Math.max(hi, a); }"
         " if (performance.now() - t0 < " +
         std::to_string(ms) +
         ") requestAnimationFrame(f);"
         " else resolve({lo, hi}); } f(); })";
}

TEST(ViewerBrowser, DirectorLiveFramesAt60HzTheFlappingSubjectAndFlyTypedInTheTextBox) {
  // The live system as a user starts it: the emulated thesis rig, the
  // subject flapping its arms, bee mode, the viewer on any free port.
  DirectorProcess live({"live", "--rig", DIRECTOR_SOURCE_DIR "/scenarios/rig-thesis.yaml",
                        "--emulate", "--motion", "flap-arms", "--bee-mode", "--listen",
                        "127.0.0.1:0", "--view", "127.0.0.1:0"});
  std::string url;
  while (auto line = live.readLine(30s)) {
    if (line->rfind("viewer ", 0) == 0) {
      url = line->substr(7);
      break;
    }
  }
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0U) << url;

  io::RealtimeRunner runner;
  Chromium browser(runner, testOutputDir() / "viewer-live-chromium.log");
  ASSERT_TRUE(browser.ok()) << browser.error();
  std::string why;
  ASSERT_TRUE(browser.open(url, 30s, &why)) << why;
  // The first frames come once the rig streams (time 0).
  ASSERT_EQ(eval(browser,
                 "directorViewer.waitFor(() => directorViewer.framesDrawn > 30, 25000)"
                 ".then(() => directorViewer.hello.protocol)",
                 30s),
            "director-viewer");

  // Frames at 60 Hz ± 10 %, counted as they arrive over three seconds,
  // after a second for the page to settle.
  const Json rate =
      eval(browser, "new Promise(r => setTimeout(() => r(directorViewer.rate(3000)), 4050))");
  EXPECT_NEAR(rate.get<double>(), 60.0, 6.0);

  // The emulated subject flaps its arms (±30° at 2 Hz), measured by the
  // emulated flock: the drawn shoulder angle moves, and it is the frame's
  // own shoulder elevation.
  const Json shoulder = eval(browser, rangeOver("directorViewer.drawn.shoulderDeg.left", 1000));
  EXPECT_GT(shoulder["hi"].get<double>() - shoulder["lo"].get<double>(), 30.0) << shoulder;
  const Json same = eval(browser,
                         "[directorViewer.drawn.shoulderDeg.left, "
                         "directorViewer.drawnFrame.subject.angles[0]]");
  EXPECT_NEAR(same[0].get<double>(), same[1].get<double>(), 0.5);
  // Flapping shoulders are the loudest pair: the upper arms are drawn red.
  EXPECT_GT(eval(browser, "directorViewer.drawn.colors['left.upperarm']").get<double>(), 0.3);
  // Every device of the rig on the status line.
  EXPECT_EQ(eval(browser,
                 "directorViewer.waitFor(() => directorViewer.status && "
                 "directorViewer.status.devices.length >= 4, 5000)"
                 ".then(() => directorViewer.status.devices.map(d => d.name).sort().join(' '))"),
            "eye flock glove-left glove-right");

  // Before "fly" the bee rests (no program): wings level.
  const Json resting = eval(browser, rangeOver("directorViewer.drawn.wingDeg.left", 300));
  EXPECT_LT(resting["hi"].get<double>() - resting["lo"].get<double>(), 1.0) << resting;

  // Type "fly" in the text box and press Enter: the live system's decision
  // log (its stdout) says it sent the bee's fly command.
  eval(browser, "document.getElementById('utterance').focus(), true");
  ASSERT_TRUE(browser.insertText("fly"));
  ASSERT_TRUE(browser.pressEnter());
  std::optional<Json> fly;
  while (auto line = live.readLine(10s)) {
    if (line->empty() || (*line)[0] != '{') continue;
    const Json d = Json::parse(*line);
    if (d.value("rule", "") == "fly") {
      fly = d;
      break;
    }
  }
  ASSERT_TRUE(fly) << "no fly decision in the log";
  EXPECT_EQ((*fly)["sent"], Json::array({"fly 30 0.5 0.5 0.5 0.5"})) << *fly;
  EXPECT_EQ((*fly)["utterance"]["text"], "fly") << *fly;
  EXPECT_EQ(eval(browser,
                 "directorViewer.waitFor(() => directorViewer.events.find(e => "
                 "e.kind === 'command' && e.text.startsWith('fly')), 5000).then(e => e.text)"),
            "fly 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ(eval(browser,
                 "directorViewer.waitFor(() => directorViewer.replies.find(r => "
                 "r.request === 'utterance'), 5000).then(r => r.ok)"),
            true);
  // The bee flies: its drawn wings flap (±30° at 2.25 Hz).
  const Json wings = eval(browser, rangeOver("directorViewer.drawn.wingDeg.left", 1000));
  EXPECT_GT(wings["hi"].get<double>() - wings["lo"].get<double>(), 30.0) << wings;
  EXPECT_EQ(eval(browser, "directorViewer.drawn.creatures.includes('bee')"), true);

  ASSERT_TRUE(browser.screenshot(testOutputDir() / "viewer-live.png", &why)) << why;
  EXPECT_TRUE(browser.consoleErrors().empty()) << joinedConsole(browser.consoleErrors());
  EXPECT_EQ(live.stop(SIGINT), 0);
}

/// The recording's own energy colour of one segment at one frame: its
/// side's filtered stream over the threshold, from the segmenter run here.
double expectedColour(const LoadedRecording& rec, segment::AttentionModel model, std::size_t frame,
                      segment::JointPair pair, segment::Side side) {
  segment::SegmenterConfig c;
  c.model = model;
  segment::Segmenter s(c);
  for (std::size_t i = 0; i <= frame; ++i) s.push(rec.frames[i]);
  const double v =
      s.last().channelFiltered[static_cast<std::size_t>(pair)][static_cast<std::size_t>(side)];
  return std::clamp(v / c.thresholdValue(), 0.0, 1.0);
}

std::size_t frameAt(const LoadedRecording& rec, double seconds) {
  std::size_t i = 0;
  while (i + 1 < rec.frames.size() && rec.seconds(i + 1) <= seconds) ++i;
  return i;
}

TEST(ViewerBrowser, DataViewSeeksPlaysAtTheChosenSpeedAndColoursByTheSelectedEnergy) {
  const fs::path dir = testOutputDir();
  const fs::path motion = dir / ("dataview-motion-" + std::to_string(getpid()) + ".yaml");
  const fs::path recording = dir / ("dataview-" + std::to_string(getpid()) + ".bodydata");
  std::ofstream(motion) << "name: idle-flap-idle\n"
                           "description: stands, flaps the arms for three seconds, stands\n"
                           "gestures:\n"
                           "  - {name: idle}\n"
                           "  - {name: flap-arms, start: 5, duration: 3}\n";
  {
    // Record 7 s of the emulated rig as a user would.
    DirectorProcess serve({"serve", "--rig", DIRECTOR_SOURCE_DIR "/scenarios/rig-thesis.yaml",
                           "--emulate", "--motion", motion.string(), "--listen", "127.0.0.1:0",
                           "--status", "0"});
    const auto listening = serve.readLine(20s);
    ASSERT_TRUE(listening && listening->rfind("listening ", 0) == 0)
        << listening.value_or("(none)");
    const std::string address = listening->substr(10);
    DirectorProcess record({"record", "--connect", address, "--rate", "100", "--duration", "7",
                            "-o", recording.string()});
    EXPECT_EQ(record.wait(), 0);
    serve.stop(SIGINT);
  }
  LoadedRecording rec;
  ASSERT_TRUE(loadRecording(recording, rec));
  ASSERT_GT(rec.frames.size(), 500U);

  DirectorProcess dataview({"view", recording.string(), "--view", "127.0.0.1:0", "--paused"});
  const auto url = dataview.readLine(20s);
  ASSERT_TRUE(url && url->rfind("viewer http://", 0) == 0) << url.value_or("(none)");

  io::RealtimeRunner runner;
  Chromium browser(runner, dir / "viewer-dataview-chromium.log");
  ASSERT_TRUE(browser.ok()) << browser.error();
  std::string why;
  ASSERT_TRUE(browser.open(url->substr(7), 30s, &why)) << why;
  ASSERT_EQ(eval(browser,
                 "directorViewer.waitFor(() => directorViewer.dataview && "
                 "directorViewer.drawnFrame, 15000).then(() => directorViewer.mode)",
                 20s),
            "dataview");
  EXPECT_NEAR(eval(browser, "directorViewer.dataview.duration").get<double>(), rec.durationS(),
              1e-3);

  // Where the left shoulder's energy is quietest and loudest in the recording.
  segment::SegmenterConfig ke;
  segment::Segmenter s(ke);
  std::size_t quiet = 0, loud = 0;
  double lo = 1e300, hi = -1;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const double v = s.push(rec.frames[i]).channelFiltered[0][0];
    // The flock needs about 2.5 s to come up: quiet means measured (no
    // part stale) and still.
    const bool measured = i >= 5 && rec.frames[i].stale == 0 && rec.frames[i - 5].stale == 0;
    if (measured && rec.seconds(i) > 1.0 && v < lo) lo = v, quiet = i;
    if (v > hi) hi = v, loud = i;
  }
  ASSERT_GT(hi, ke.thresholdValue()) << "the recorded flap should start a segment";

  // Seek with the page's slider; the drawn frame is the recording's at
  // that instant, coloured by its kinetic energy.
  const auto seekTo = [&](double seconds) {
    eval(browser, "(() => { const s = document.getElementById('seek'); s.value = '" +
                      std::to_string(seconds) +
                      "'; s.dispatchEvent(new Event('change')); return true; })()");
    return eval(browser,
                "directorViewer.waitFor(() => Math.abs(directorViewer.drawnPosition - " +
                    std::to_string(seconds) +
                    ") < 0.011 && directorViewer.drawnFrame, 5000)"
                    ".then(f => ({t: f.subject.t, shoulder: directorViewer.drawn.shoulderDeg.left,"
                    " colour: directorViewer.drawn.colors['left.upperarm'],"
                    " elevation: f.subject.angles[0]}))");
  };
  // Seek positions on the slider's 0.01 s steps, at or before the update.
  const auto step = [&](std::size_t i) { return std::floor(rec.seconds(i) * 100.0) / 100.0; };
  for (const std::size_t i : {quiet, loud}) {
    const double t = step(i);
    const std::size_t shown = frameAt(rec, t);
    const Json at = seekTo(t);
    EXPECT_NEAR(at["t"].get<double>(), rec.seconds(shown), 1e-5) << "seek " << t;
    EXPECT_NEAR(at["shoulder"].get<double>(),
                rec.frames[shown].angle(body::Dof::LeftShoulderElevation), 0.5)
        << "seek " << t << " (update " << shown << ", stale " << rec.frames[shown].stale
        << "): " << at;
    EXPECT_NEAR(
        at["colour"].get<double>(),
        expectedColour(rec, ke.model, shown, segment::JointPair::Shoulder, segment::Side::Left),
        0.01);
  }
  const Json quietShown = seekTo(step(quiet));
  EXPECT_LT(quietShown["colour"].get<double>(), 0.2);
  const double loudT = step(loud);
  EXPECT_GT(seekTo(loudT)["colour"].get<double>(), 0.5);
  ASSERT_TRUE(browser.screenshot(dir / "viewer-dataview.png", &why)) << why;

  // Another attention model from the page: the colouring follows it.
  eval(browser,
       "(() => { const m = document.getElementById('model'); m.value = 'momentum';"
       " m.dispatchEvent(new Event('change')); return true; })()");
  const Json momentum = eval(browser,
                             "directorViewer.waitFor(() => directorViewer.drawnFrame && "
                             "directorViewer.drawnFrame.energy.model === 'momentum', 5000)"
                             ".then(() => directorViewer.drawn.colors['left.upperarm'])");
  EXPECT_NEAR(momentum.get<double>(),
              expectedColour(rec, segment::AttentionModel::Momentum, frameAt(rec, loudT),
                             segment::JointPair::Shoulder, segment::Side::Left),
              0.01);

  // Play at 2× and at 0.5×: the drawn position moves at that speed.
  const auto speedOver = [&](const std::string& factor) {
    eval(browser,
         "(() => { if (directorViewer.dataview.playing) document.getElementById('play').click();"
         " return directorViewer.waitFor(() => !directorViewer.dataview.playing, 5000); })()");
    seekTo(0.5);
    eval(browser, "(() => { const s = document.getElementById('speed'); s.value = '" + factor +
                      "'; s.dispatchEvent(new Event('change')); return true; })()");
    eval(browser, "document.getElementById('play').click(), true");
    // The drawn position against the page's clock on every animation frame
    // for 2.5 s, and the slope of a least-squares line through them.
    return eval(browser,
                "directorViewer.waitFor(() => directorViewer.dataview.playing, 5000).then(() => "
                "new Promise(r => {"
                " const xs = [], ys = [], t0 = performance.now();"
                " function f() { const now = performance.now();"
                "  xs.push((now - t0) / 1000); ys.push(directorViewer.drawnPosition);"
                "  if (now - t0 < 2500) { requestAnimationFrame(f); return; }"
                "  const n = xs.length, mx = xs.reduce((a, b) => a + b) / n, my = ys.reduce((a, b) "
                "=> a + b) / n;"
                "  let sxy = 0, sxx = 0;"
                "  for (let i = 0; i < n; ++i) { sxy += (xs[i] - mx) * (ys[i] - my); sxx += (xs[i] "
                "- mx) ** 2; }"
                "  r(sxy / sxx); }"
                " requestAnimationFrame(f); }))")
        .get<double>();
  };
  EXPECT_NEAR(speedOver("2"), 2.0, 0.3);
  EXPECT_NEAR(speedOver("0.5"), 0.5, 0.1);
  EXPECT_TRUE(browser.consoleErrors().empty()) << joinedConsole(browser.consoleErrors());
  EXPECT_EQ(dataview.stop(SIGINT), 0);
  fs::remove(motion);
  fs::remove(recording);
}

}  // namespace
}  // namespace director::viewer
