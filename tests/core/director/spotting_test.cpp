// SPDX-License-Identifier: MIT
/// @file
/// @brief Word spotting in whole sentences, every Table 4.2 motor program by voice (chapter 5.1),
///        the modifiers (5.3), the example's features turned into motor parameters (5.4), and
///        fusion timed by the command's own words.
#include <gtest/gtest.h>

#include "core/creatures/bee_protocol.hpp"
#include "tests/core/director/rig.hpp"

namespace director::control {
namespace {

using namespace std::chrono_literals;
using segment::JointPair;
using testing::at;
using testing::Rig;

std::vector<std::string> spottedRules(const Rig& rig) {
  std::vector<std::string> out;
  for (const auto& d : rig.controller.decisions()) out.push_back(d.rule);
  return out;
}

TEST(Spotting, CommandsAreFoundInsideLongerSentences) {
  Rig rig;
  // Thesis 1.1's own lines, and several commands in one breath.
  rig.words(R"(
    0.5 2.5 okay so now direct a bee and then fly
    3.0 5.0 no, I want you to fly faster
    6.0 8.0 flap your wings slower
    9.0 11.0 could you make me a sandwich
  )");
  rig.run(12.0);
  const auto& d = rig.controller.decisions();
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(spottedRules(rig),
            (std::vector<std::string>{"direct a bee", "fly", "fly", "flap", ""}));
  EXPECT_EQ(d[1].spoken->text(), "fly");
  EXPECT_EQ(d[2].spoken->text(), "fly faster");  // a fly command with the modifier "faster"
  EXPECT_EQ(d[4].kind, DecisionKind::Unknown);
  EXPECT_EQ(rig.sent(), (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5",
                                                  "fly 30 0.5 0.5 0.5 0.75",
                                                  "flap 30 0.5 0.25 0.5 0.25"}));
  // The spoken words carry their own instants (spread evenly over the line).
  EXPECT_GT(d[2].spoken->start, d[2].utterance->start);
  EXPECT_EQ(d[2].spoken->end, at(5.0));
}

TEST(Spotting, EveryMotorProgramOfTableFourTwoIsReachableBySpeech) {
  Rig rig({.startInBeeMode = true});
  rig.body({}, 40.0);
  rig.words(R"(
    1.0 1.5 fly
    2.0 2.5 bounce
    3.0 3.5 flap your wings
    4.0 4.5 puff up
    5.0 5.5 turn
    6.0 6.5 turn right
    7.0 7.5 turn around
    10.0 10.5 shake
    11.0 12.0 shake up and down
    13.0 14.0 hold the head like this
    15.0 15.5 bounce higher
    16.0 16.5 stop
  )");
  rig.run(18.0);
  EXPECT_EQ(rig.sent(),
            (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5", "bounce 30 0.5 0.5 0.5 0.5",
                                      "flap 30 0.5 0.5 0.5 0.5", "puff 2 0.5 0.5",
                                      "turn 1 yaw 90", "turn 1 yaw -90", "turn 2 yaw 90",
                                      "shake 5 0.5 0", "shake 5 0.5 1", "hold 5 head 0.5 0.5",
                                      "bounce 30 0.5 0.75 0.5 0.5", "stop"}));
  for (const auto& d : rig.controller.decisions()) {
    for (const auto& r : d.replies) EXPECT_EQ(r, "ok") << d.rule;
  }
  // The bee turned: 90 − 90 + 180 about yaw.
  EXPECT_TRUE(rig.bee.programs().empty());
}

TEST(Spotting, ModifiersChangeTheLastCommandOfTheirVerb) {
  Rig rig({.startInBeeMode = true});
  rig.words(R"(
    1.0 1.5 flap slower
    2.0 2.5 higher
    3.0 3.5 shake
    4.0 4.5 faster
    5.0 5.5 higher
  )");
  rig.run(6.0);
  EXPECT_EQ(rig.sent(), (std::vector<std::string>{"flap 30 0.5 0.25 0.5 0.25",
                                                  "flap 30 0.75 0.25 0.75 0.25", "shake 5 0.5 0",
                                                  "shake 5 0.75 0"}));
  EXPECT_EQ(rig.controller.decisions().back().kind, DecisionKind::Ignored);  // a shake has no height
}

// --- fusion by the words' instants ------------------------------------------

segment::SyntheticGesture wristBurst(double t0, double seconds) {
  return {JointPair::Wrist, at(t0), fromSeconds(seconds), 2.5, 20.0};
}

/// "fly like this" said at the end of a long sentence: the words "fly like
/// this" span 8.5–10.0 s of an utterance that starts at 3.0 s.
constexpr const char* kLongSentence =
    "3.0 10.0 and@3.0 after@3.5 that@4.0 I@4.5 would@5.0 like@5.5 you@6.0 to@6.5 maybe@7.0 "
    "fly@8.5 like@9.0 this@9.5";

TEST(Fusion, AnEarlyGestureInsideTheWindowOfTheWordsIsTaken) {
  // Wrist flaps from 6.5 s: under way when "fly" is spoken (8.5 s), 2 s
  // before it at most (the lead).
  Rig rig({.startInBeeMode = true});
  rig.body({wristBurst(6.5, 4.0)}, 25.0);
  rig.words(kLongSentence);
  rig.run(25.0);
  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0]->spoken->text(), "fly like this");
  EXPECT_EQ(fused[0]->spoken->start, at(8.5));
  EXPECT_EQ(fused[0]->segment->pair, JointPair::Wrist);
}

TEST(Fusion, AGestureBeforeTheWindowOfTheWordsIsNotTakenThoughTheSentenceCoversIt) {
  // Flaps from 1.0 to 5.0 s: the segment ends about 5.7 s, inside the
  // sentence's span but before the words' window [8.5 − 2, 10 + 3].
  Rig rig({.startInBeeMode = true});
  rig.body({wristBurst(1.0, 4.0)}, 25.0);
  rig.words(kLongSentence);
  rig.run(25.0);
  EXPECT_TRUE(rig.kind(DecisionKind::Fused).empty());
  const auto none = rig.kind(DecisionKind::NoGesture);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0]->at, at(13.0));  // the words' end + the 3 s lag
  EXPECT_EQ(rig.kind(DecisionKind::GestureIgnored).size(), 1u);
}

TEST(Fusion, ALateGestureStartingWithinTheLagIsTakenAndOneAfterItIsNot) {
  {
    Rig rig({.startInBeeMode = true});
    rig.body({wristBurst(12.0, 4.0)}, 30.0);  // 2 s after the words end
    rig.words(kLongSentence);
    rig.run(30.0);
    const auto fused = rig.kind(DecisionKind::Fused);
    ASSERT_EQ(fused.size(), 1u);
    EXPECT_GT(fused[0]->at, at(16.0));  // taken when its segment closed
  }
  {
    Rig rig({.startInBeeMode = true});
    rig.body({wristBurst(13.5, 4.0)}, 30.0);  // 3.5 s after: outside the lag
    rig.words(kLongSentence);
    rig.run(30.0);
    EXPECT_TRUE(rig.kind(DecisionKind::Fused).empty());
    EXPECT_EQ(rig.kind(DecisionKind::NoGesture).size(), 1u);
  }
}

// --- chapter 5.4: features of the example ------------------------------------

TEST(Examples, BounceLikeThisTakesTheHeightAndRateOfAVerticalGesture) {
  Rig rig({.startInBeeMode = true});
  segment::SyntheticStream s;
  s.length = 20s;
  s.bounces = {{at(5.0), 5s, 1.0, 6.0}};  // ±6 cm at 1 Hz: 12 cm up and down
  rig.frames = segment::synthesise(s);
  rig.words("5.5 6.5 bounce like this");
  rig.run(20.0);
  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 1u) << rig.controller.decisions().back().note;
  const auto c = creatures::parseBeeCommand(fused[0]->sent.at(0)).command;
  ASSERT_TRUE(c);
  EXPECT_EQ(c->verb, creatures::BeeVerb::Bounce);
  // speed: (f − 0.25 Hz)/(2 − 0.25 Hz); height: 12 cm of the bee's 30.
  EXPECT_NEAR(0.25 + 1.75 * c->values[0], 1.0, 0.05);
  EXPECT_NEAR(30.0 * c->values[1], 12.0, 0.6);
  EXPECT_EQ(fused[0]->replies, (std::vector<std::string>{"ok"}));
}

TEST(Examples, FlapLikeThisTakesEachSidesRangeAndRate) {
  Rig rig({.startInBeeMode = true});
  segment::SyntheticGesture left{JointPair::Shoulder, at(5.0), 5s, 1.0, 30.0};
  left.right = false;
  segment::SyntheticGesture right{JointPair::Shoulder, at(5.0), 5s, 1.5, 20.0};
  right.left = false;
  rig.body({left, right}, 20.0);
  rig.words("5.5 6.5 flap your wings like this");
  rig.run(20.0);
  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 1u);
  const auto c = creatures::parseBeeCommand(fused[0]->sent.at(0)).command;
  ASSERT_TRUE(c);
  ASSERT_EQ(c->verb, creatures::BeeVerb::Flap);
  const double span =
      creatures::JointRanges{}.range(body::Dof::LeftShoulderElevation).span();
  // range: 2A over the joint's span; freq: (f − 0.5)/(4 − 0.5).
  EXPECT_NEAR(c->values[0], 60.0 / span, 0.05 * 60.0 / span);
  EXPECT_NEAR(0.5 + 3.5 * c->values[1], 1.0, 0.05);
  EXPECT_NEAR(c->values[2], 40.0 / span, 0.05 * 40.0 / span);
  EXPECT_NEAR(0.5 + 3.5 * c->values[3], 1.5, 0.075);
}

TEST(Examples, FlyLikeThisBouncesInStepWithTheControlledWings) {
  Rig rig({.startInBeeMode = true});
  rig.keepAnimation = true;
  rig.body({{JointPair::Elbow, at(5.0), 5s, 1.5, 25.0}}, 25.0);
  rig.words("5.5 6.5 fly like this");
  rig.run(25.0);
  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 1u);
  const auto& sent = fused[0]->sent;
  ASSERT_EQ(sent.size(), 2u);
  const auto bounce = creatures::parseBeeCommand(sent[0]).command;
  const auto control = creatures::parseBeeCommand(sent[1]).command;
  ASSERT_TRUE(bounce && control);
  const double bounceHz = 0.25 + 1.75 * bounce->values[0];
  EXPECT_NEAR(bounceHz, 1.5, 0.075);
  // The bounce lasts exactly as long as the control's passes through the
  // data (whole cycles): both programs end on the same animation cycle.
  const auto programs = rig.bee.programs();
  ASSERT_EQ(programs.size(), 2u);
  EXPECT_NEAR(programs[0].durationSeconds, programs[1].durationSeconds, 0.05);
  // In step: the wings are at their lowest when the bounce is (cycle 0 of
  // each pass starts at the example's lowest point and the bounce's).
  const auto first = programs[0].startCycle;
  const auto* start = rig.animation[static_cast<std::size_t>(first)].creature("bee");
  const auto* half = rig.animation[static_cast<std::size_t>(
                                       first + std::llround(30.0 / bounceHz))].creature("bee");
  EXPECT_LT(start->angle("left.wing", "flap"), half->angle("left.wing", "flap"));
}

}  // namespace
}  // namespace director::control
