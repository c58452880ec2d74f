// SPDX-License-Identifier: MIT
/// @file
/// @brief The thesis's session (1.3) as audio: espeak-ng says the director's lines at the
///        transcript's instants, the recogniser hears them, and with the same scripted motion the
///        controller sends the same bee commands as it does from the transcript.
#include <gtest/gtest.h>

#include "core/director/commands.hpp"
#include "speech/recogniser.hpp"
#include "tests/core/director/rig.hpp"
#include "tests/support/speech_audio.hpp"

namespace director::speech {
namespace {

using control::testing::at;
using control::testing::Rig;
using segment::JointPair;

constexpr const char* kTranscript = R"(
  0.5 1.3 direct a bee
  2.0 2.4 fly
  9.6 10.5 fly like this
  24.8 25.7 fly like this
)";

std::vector<segment::SyntheticGesture> thesisMotion() {
  // Finger flaps while saying the first "fly like this", arm flaps with
  // the second (scenario_test.cpp's session).
  return {{JointPair::Finger, at(10.0), fromSeconds(4.0), 2.0, 25.0},
          {JointPair::Shoulder, at(25.0), fromSeconds(4.5), 1.0, 25.0}};
}

TEST(Session, TheThesisSessionAsAudioGivesTheTranscriptsBeeCommands) {
  Rig fromText;
  fromText.body(thesisMotion(), 45.0);
  fromText.words(kTranscript);
  fromText.run(45.0);

  // The same lines spoken, each starting at its transcript instant.
  Status status;
  const auto utterances = control::parseTranscript(kTranscript, status);
  ASSERT_TRUE(status);
  testing::Timeline audio;
  for (const auto& u : utterances) audio.place(testing::speak(u.text()), toSeconds(u.start));
  audio.pad(2.0);
  auto recogniser = Recogniser::create({}, control::commandGrammar(), status);
  ASSERT_TRUE(recogniser) << status.toString();
  std::vector<control::TimedUtterance> heard;
  for (auto& h : decodeClip(*recogniser, audio.samples, kTimeZero)) {
    heard.push_back({h.utterance, h.heardAt});
  }
  ASSERT_EQ(heard.size(), utterances.size());

  Rig fromAudio;
  fromAudio.body(thesisMotion(), 45.0);
  fromAudio.heard(std::move(heard));
  fromAudio.run(45.0);
  EXPECT_EQ(fromAudio.sent(), fromText.sent());
  ASSERT_EQ(fromAudio.kind(control::DecisionKind::Fused).size(), 2u);
  EXPECT_TRUE(fromAudio.kind(control::DecisionKind::Unknown).empty());
}

}  // namespace
}  // namespace director::speech
