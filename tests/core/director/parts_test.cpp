// SPDX-License-Identifier: MIT
/// @file
/// @brief The controller's parts: transcripts, the grammar, recordings.
#include <gtest/gtest.h>

#include "core/director/grammar.hpp"
#include "core/director/recording.hpp"
#include "core/director/utterance.hpp"
#include "core/scheduler.hpp"
#include "core/segment/synthetic.hpp"
#include "tests/core/director/rig.hpp"

namespace director::control {
namespace {

using testing::at;

TEST(Transcript, ParsesUtterancesWithEvenOrGivenWordTimes) {
  Status status;
  const auto u = parseTranscript(R"(
    # seconds from the start of the session
    1.0 2.0 fly like this
    5 6 hold@5.0 the@5.2 head@5.3 like@5.6 this@5.8
  )",
                                 status);
  ASSERT_TRUE(status) << status.toString();
  ASSERT_EQ(u.size(), 2u);
  EXPECT_EQ(u[0].text(), "fly like this");
  EXPECT_EQ(u[0].start, at(1.0));
  EXPECT_EQ(u[0].end, at(2.0));
  ASSERT_EQ(u[0].words.size(), 3u);
  EXPECT_EQ(u[0].words[1].start, at(1.0) + (at(2.0) - at(1.0)) / 3);
  EXPECT_EQ(u[0].words[2].end, at(2.0));
  EXPECT_EQ(u[1].words[2].text, "head");
  EXPECT_EQ(u[1].words[2].start, at(5.3));
  EXPECT_EQ(u[1].words[2].end, at(5.6));
}

TEST(Transcript, RejectsMalformedLinesNamingThem) {
  Status status;
  (void)parseTranscript("1 2 fly\n3 x fly\n", status);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("line 2"), std::string::npos);
  (void)parseTranscript("3 2 fly", status);
  EXPECT_NE(status.reason().find("END is before START"), std::string::npos);
  (void)parseTranscript("1 2", status);
  EXPECT_NE(status.reason().find("START END word"), std::string::npos);
  (void)parseTranscript("1 2 fly@7", status);
  EXPECT_NE(status.reason().find("within the utterance"), std::string::npos);
}

TEST(Transcript, PlayerDeliversEachUtteranceAfterItEndsPlusLatency) {
  VirtualScheduler scheduler;
  Status status;
  TranscriptPlayer player(scheduler, parseTranscript("1 2 fly\n3 4 stop\n", status),
                          std::chrono::milliseconds(250));
  std::vector<std::pair<Instant, std::string>> got;
  player.setHandler([&](const Utterance& u) { got.emplace_back(scheduler.now(), u.text()); });
  player.start();
  scheduler.runUntil(at(10));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], std::pair(at(2.25), std::string("fly")));
  EXPECT_EQ(got[1], std::pair(at(4.25), std::string("stop")));
  EXPECT_EQ(player.delivered(), 2u);
}

std::vector<std::string> words(std::initializer_list<const char*> w) {
  return normaliseWords(std::vector<std::string>(w.begin(), w.end()));
}

TEST(Grammar, MatchesWholeUtterancesWithChoicesOptionsAndSlots) {
  Grammar g;
  g.add("fly like this", "fly like (this|me)");
  g.add("fly", "fly");
  g.add("faster", "[fly] (faster|quicker)");
  g.add("hold", "hold the {part} like this");
  EXPECT_EQ(g.match(words({"Fly", "like", "me."}))->rule, "fly like this");
  EXPECT_EQ(g.match(words({"fly!"}))->rule, "fly");
  EXPECT_EQ(g.match(words({"faster"}))->rule, "faster");
  EXPECT_EQ(g.match(words({"fly", "quicker"}))->rule, "faster");
  const auto hold = g.match(words({"hold", "the", "head", "like", "this"}));
  ASSERT_TRUE(hold);
  EXPECT_EQ(hold->slots.at("part"), "head");
  EXPECT_FALSE(g.match(words({"fly", "like"})));
  EXPECT_FALSE(
      g.match(words({"fly", "like", "this", "now", "please", "bee"})));  // "bee" is not a filler
  EXPECT_EQ(g.match(words({"uh", "fly", "please"}))->rule, "fly");
}

TEST(Recording, TextFormRoundTripsExactly) {
  segment::SyntheticStream s;
  s.length = std::chrono::seconds(2);
  s.gestures = {{segment::JointPair::Wrist, at(0.5), std::chrono::seconds(1), 2.0, 20.0}};
  Recording r;
  r.frames = segment::synthesise(s);
  r.frames[7].stale = body::kMaskLH;
  r.frames[9].torsoEulerDeg = {1.25, -2.5, 3.0};
  const std::string text = formatRecording(r);
  Status status;
  const Recording back = parseRecording(text, status);
  ASSERT_TRUE(status) << status.toString();
  ASSERT_EQ(back.frames.size(), r.frames.size());
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    EXPECT_EQ(back.frames[i].updatedAt, r.frames[i].updatedAt);
    EXPECT_EQ(back.frames[i].angleDeg, r.frames[i].angleDeg);
    EXPECT_EQ(back.frames[i].positionCm, r.frames[i].positionCm);
    EXPECT_EQ(back.frames[i].stale, r.frames[i].stale);
    EXPECT_EQ(back.frames[i].torsoEulerDeg, r.frames[i].torsoEulerDeg);
    EXPECT_EQ(back.frames[i].sequence, r.frames[i].sequence);
  }
  EXPECT_EQ(&back.at(std::chrono::milliseconds(105)), &back.frames[10]);
  (void)parseRecording("hello\n", status);
  EXPECT_NE(status.reason().find("first line"), std::string::npos);
  (void)parseRecording("# director motion v1\n0 1 0 5\n", status);
  EXPECT_NE(status.reason().find("line 2: expected 88 numbers, found 4"), std::string::npos);
}

}  // namespace
}  // namespace director::control
