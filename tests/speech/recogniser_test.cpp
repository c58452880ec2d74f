// SPDX-License-Identifier: MIT
/// @file
/// @brief The recogniser on real audio: espeak-ng's voices saying every command of the table,
///        commands inside sentences, in noise from sox, word instants in the stream's time base,
///        and the vocabulary made from the table. The audio is generated once per program
///        (SetUpTestSuite).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "core/director/commands.hpp"
#include "speech/recogniser.hpp"
#include "speech/vocabulary.hpp"
#include "tests/support/speech_audio.hpp"

namespace director::speech {
namespace {

using namespace testing;

std::unique_ptr<Recogniser> commandRecogniser() {
  Status status;
  auto r = Recogniser::create({}, control::commandGrammar(), status);
  EXPECT_TRUE(r) << status.toString();
  return r;
}

std::vector<std::string> spotted(const std::vector<Heard>& heard) {
  const auto grammar = control::commandGrammar();
  std::vector<std::string> out;
  for (const auto& h : heard) {
    std::vector<std::string> raw;
    for (const auto& w : h.utterance.words) raw.push_back(w.text);
    for (const auto& m : grammar.spot(control::normaliseWords(raw))) out.push_back(m.rule);
  }
  return out;
}

/// How well a decode matched what was said: the commands found in order
/// (the longest common subsequence of the two lists) and those found that
/// were not said.
struct Score {
  std::size_t matched = 0;
  std::size_t extra = 0;
};
Score score(const std::vector<std::string>& got, const std::vector<std::string>& want) {
  std::vector<std::vector<std::size_t>> l(got.size() + 1, std::vector<std::size_t>(want.size() + 1));
  for (std::size_t i = 1; i <= got.size(); ++i)
    for (std::size_t j = 1; j <= want.size(); ++j)
      l[i][j] = got[i - 1] == want[j - 1] ? l[i - 1][j - 1] + 1 : std::max(l[i - 1][j], l[i][j - 1]);
  return {l[got.size()][want.size()], got.size() - l[got.size()][want.size()]};
}
std::string listed(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return "[" + s + "]";
}

// Recognition accuracy: issue 18 asks for every command of the table from a
// clean utterance, every command inside sentences at 10 dB SNR, and no
// command in speech that has none. The recogniser does not reach that yet
// (docs/performance.md § Speech gives the figures). These tests hold it at
// least where it is now (measured 2026-12-20, PocketSphinx 0.8+5prealpha,
// en-us model, espeak-ng Klatt voices), so that a change that makes it worse
// fails; raise the floors as it improves, up to the targets.
constexpr std::size_t kCleanCommandsFloor = 29;     // of 32; target: all
constexpr std::size_t kCleanExtraCeiling = 2;       // target: 0
constexpr std::size_t kSentencesCleanFloor = 4;     // of 5; target: 5
constexpr std::size_t kSentencesNoisyFloor = 1;     // of 5 at 10 dB; target: 5
constexpr std::size_t kFalseCommandsCeiling = 4;    // in two sentences; target: 0

TEST(Vocabulary, TheGrammarHoldsEveryWordOfTheCommandTable) {
  const auto grammar = control::commandGrammar();
  const auto text = commandFsg(grammar, [](const std::string& w) { return w != "recentre"; }, 1e-6);
  for (const auto& w : grammar.vocabulary()) {
    if (w == "recentre") continue;
    EXPECT_NE(text.fsg.find(" " + w + "\n"), std::string::npos) << w;
  }
  EXPECT_EQ(text.missing, (std::vector<std::string>{"recentre"}));
  for (const auto& p : garbagePhones()) EXPECT_NE(text.fsg.find(garbageWord(p)), std::string::npos);
  auto r = commandRecogniser();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->words().size(), grammar.vocabulary().size());  // recenter: extraPronunciations()
  EXPECT_TRUE(r->missingWords().empty());
}

class Recognition : public ::testing::Test {
 protected:
  struct Placed {
    std::string rule;
    std::string text;
    double start = 0.0, end = 0.0;  ///< voiced span on the timeline, s
  };
  static inline Timeline commands;
  static inline std::vector<Placed> placed;

  static void SetUpTestSuite() {
    // Every command of the table, once, 1 s apart, in a Klatt en-us voice.
    const auto grammar = control::commandGrammar();
    std::map<std::string, bool> seen;
    double t = 0.5;
    for (const auto& rule : grammar.rules()) {
      if (seen[rule.name]) continue;
      seen[rule.name] = true;
      const std::string text = commandWords(rule);
      const auto clip = speak(text);
      ASSERT_FALSE(clip.empty()) << "espeak-ng failed on '" << text << "'";
      const auto [a, b] = voicedSpan(clip);
      commands.place(clip, t);
      placed.push_back({rule.name, text, t + a, t + b});
      t += static_cast<double>(clip.size()) / kSampleRateHz + 1.0;
    }
    commands.pad(1.0);
  }
};

TEST_F(Recognition, EveryCommandOfTheTableIsRecognisedFromACleanUtterance) {
  auto r = commandRecogniser();
  ASSERT_TRUE(r);
  const auto heard = decodeClip(*r, commands.samples, kTimeZero);
  const auto got = spotted(heard);
  std::vector<std::string> want;
  for (const auto& p : placed) want.push_back(p.rule);
  const Score sc = score(got, want);
  RecordProperty("commands_matched", static_cast<int>(sc.matched));
  RecordProperty("commands_extra", static_cast<int>(sc.extra));
  EXPECT_GE(sc.matched, kCleanCommandsFloor) << "heard " << listed(got) << "\nsaid  " << listed(want);
  EXPECT_LE(sc.extra, kCleanExtraCeiling) << "heard " << listed(got) << "\nsaid  " << listed(want);
  // Word instants are the stream's: each recognised command's words lie
  // within 0.35 s of its voiced span on the timeline, and it is heard
  // within 0.6 s of the end of the speech (the end silence is 0.2 s).
  const auto grammar = control::commandGrammar();
  std::size_t checked = 0;
  for (const auto& h : heard) {
    const Placed* p = nullptr;
    double best = 0.0;
    for (const auto& q : placed) {
      const double o = std::min(toSeconds(h.utterance.end), q.end) -
                       std::max(toSeconds(h.utterance.start), q.start);
      if (o > best) {
        best = o;
        p = &q;
      }
    }
    ASSERT_TRUE(p) << h.utterance.text();
    std::vector<std::string> raw;
    for (const auto& w : h.utterance.words) raw.push_back(w.text);
    const auto m = grammar.spot(control::normaliseWords(raw));
    if (m.size() != 1 || m[0].rule != p->rule) continue;
    ++checked;
    EXPECT_NEAR(toSeconds(h.utterance.start), p->start, 0.35) << p->text;
    EXPECT_NEAR(toSeconds(h.utterance.end), p->end, 0.35) << p->text;
    EXPECT_GE(h.heardAt, h.utterance.end);
    EXPECT_LT(toSeconds(h.heardAt) - p->end, 0.6) << p->text;
  }
  EXPECT_GE(checked, placed.size() * 3 / 4);
}

TEST_F(Recognition, CommandsInsideSentencesInSeveralVoicesAndSpeeds) {
  struct Line {
    std::string voice;
    int wpm;
    std::string text;
    std::vector<std::string> rules;
  };
  const Line lines[] = {
      {"en-us+klatt", 140, "no, I want you to fly faster", {"fly"}},
      {"en-us+klatt2", 175, "now flap your wings slower", {"flap"}},
      {"en-us+klatt3", 160, "and then please fly like this", {"fly like this"}},
      {"en-us+klatt4", 150, "well, hold the head like this", {"hold like this"}},
      {"en-gb-x-rp+klatt2", 200, "okay, direct a bee", {"direct a bee"}},
  };
  Timeline t;
  double at = 0.5;
  std::vector<std::string> want;
  for (const auto& l : lines) {
    const auto clip = speak(l.text, l.voice, l.wpm);
    ASSERT_FALSE(clip.empty());
    t.place(clip, at);
    at += static_cast<double>(clip.size()) / kSampleRateHz + 1.0;
    want.insert(want.end(), l.rules.begin(), l.rules.end());
  }
  t.pad(1.0);
  auto r = commandRecogniser();
  ASSERT_TRUE(r);
  const auto clean = spotted(decodeClip(*r, t.samples, kTimeZero));
  EXPECT_GE(score(clean, want).matched, kSentencesCleanFloor) << "heard " << listed(clean);
  // The same at 10 dB SNR in pink noise from sox.
  const auto noisy = spotted(decodeClip(*r, mix(t.samples, soxNoise(5.0), 10.0), kTimeZero));
  EXPECT_GE(score(noisy, want).matched, kSentencesNoisyFloor) << "heard " << listed(noisy);
}

TEST_F(Recognition, SpeechWithoutCommandsGivesNone) {
  Timeline t;
  t.place(speak("the weather was nice and we went shopping in the morning"), 0.5);
  t.place(speak("my sister likes to read books about history", "en-us+klatt3"), 5.0);
  t.pad(1.0);
  auto r = commandRecogniser();
  ASSERT_TRUE(r);
  const auto got = spotted(decodeClip(*r, t.samples, kTimeZero));
  EXPECT_LE(got.size(), kFalseCommandsCeiling) << "heard " << listed(got);
}

TEST(Audio, WavFilesOfEveryLayoutAreReadAndResampled) {
  // A 440 Hz tone as 22.05 kHz stereo 16-bit WAV: mixed down, resampled.
  const int rate = 22050;
  std::vector<std::uint8_t> wav;
  const auto put32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) wav.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  const auto put16 = [&](std::uint16_t v) {
    wav.push_back(static_cast<std::uint8_t>(v));
    wav.push_back(static_cast<std::uint8_t>(v >> 8));
  };
  const std::uint32_t frames = rate;  // 1 s
  for (char c : std::string("RIFF")) wav.push_back(static_cast<std::uint8_t>(c));
  put32(36 + frames * 4);
  for (char c : std::string("WAVEfmt ")) wav.push_back(static_cast<std::uint8_t>(c));
  put32(16);
  put16(1);
  put16(2);
  put32(rate);
  put32(rate * 4);
  put16(4);
  put16(16);
  for (char c : std::string("data")) wav.push_back(static_cast<std::uint8_t>(c));
  put32(frames * 4);
  for (std::uint32_t i = 0; i < frames; ++i) {
    const auto v = static_cast<std::int16_t>(std::lround(10000.0 * std::sin(2.0 * M_PI * 440.0 * i / rate)));
    put16(static_cast<std::uint16_t>(v));
    put16(static_cast<std::uint16_t>(v));
  }
  Status status;
  const auto clip = parseAudio(wav, false, status);
  ASSERT_TRUE(status) << status.toString();
  EXPECT_EQ(clip.rateHz, rate);
  ASSERT_EQ(clip.samples.size(), frames);
  const auto r = resample(clip, 16000);
  ASSERT_EQ(r.samples.size(), 16000u);
  // The tone survives: amplitude and zero crossings (880 per second).
  int crossings = 0;
  double peak = 0.0;
  for (std::size_t i = 1000; i < 15000; ++i) {
    if ((r.samples[i - 1] < 0) != (r.samples[i] < 0)) ++crossings;
    peak = std::max(peak, std::abs(static_cast<double>(r.samples[i])));
  }
  EXPECT_NEAR(crossings, 880 * 14000 / 16000, 3);
  EXPECT_NEAR(peak, 10000.0, 150.0);
  const auto junk = parseAudio(std::vector<std::uint8_t>{1, 2, 3}, false, status);
  EXPECT_FALSE(status);
  EXPECT_TRUE(junk.samples.empty());
  EXPECT_NE(status.reason().find("not a WAV file"), std::string_view::npos);
}

}  // namespace
}  // namespace director::speech
