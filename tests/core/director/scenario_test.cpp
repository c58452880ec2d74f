// SPDX-License-Identifier: MIT
/// @file
/// @brief The thesis's interaction (1.3, 4.2.3) end to end: joint streams and timed words in, the
///        exact bee commands out, and the bee flying them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/core/director/rig.hpp"

namespace director::control {
namespace {

using namespace std::chrono_literals;
using segment::JointPair;
using testing::at;
using testing::Rig;

segment::SyntheticGesture fingerFlaps(double t0, double seconds) {
  return {JointPair::Finger, at(t0), fromSeconds(seconds), 2.0, 25.0};
}
segment::SyntheticGesture armFlaps(double t0, double seconds) {
  return {JointPair::Shoulder, at(t0), fromSeconds(seconds), 1.0, 25.0};
}
segment::SyntheticGesture wristFlaps(double t0, double seconds) {
  return {JointPair::Wrist, at(t0), fromSeconds(seconds), 2.5, 20.0};
}

TEST(Scenario, ThesisInteractionFlyThenFingerFlapsThenArmFlaps) {
  Rig rig;
  rig.keepAnimation = true;
  // User: "Fly." / "Fly like this." (flapping fingers) / "Fly like this."
  // (flapping whole arms) — thesis 1.3.
  rig.body({fingerFlaps(10.0, 4.0), armFlaps(25.0, 4.5)}, 45.0);
  rig.words(R"(
    0.5 1.3 direct a bee
    2.0 2.4 fly
    9.6 10.5 fly like this
    24.8 25.7 fly like this
  )");
  rig.run(45.0);

  const auto& d = rig.controller.decisions();
  ASSERT_GE(d.size(), 6u);
  EXPECT_EQ(d[0].rule, "direct a bee");
  EXPECT_EQ(d[1].rule, "fly");
  EXPECT_EQ(d[1].sent, (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5"}));
  EXPECT_EQ(d[1].replies, (std::vector<std::string>{"ok"}));
  EXPECT_EQ(d[1].at, at(2.4) + 300ms);  // recognised 300 ms after the word ends
  EXPECT_EQ(d[2].kind, DecisionKind::Waiting);

  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 2u);
  // Finger flaps: the finger pair wins; n is the segment's length in
  // seconds, rounded (controlRepeatsPerSecond = 1).
  const Decision& fingers = *fused[0];
  ASSERT_TRUE(fingers.segment);
  EXPECT_EQ(fingers.segment->pair, JointPair::Finger);
  const double lf = toSeconds(fingers.segment->end - fingers.segment->start);
  EXPECT_GT(lf, 3.5);
  EXPECT_LT(lf, 5.5);
  // Chapter 5.4: the bounce takes the example's period (2 Hz: the
  // fastest bounce, speed 1) and lasts as long as the control, 9 whole
  // cycles of the example per pass, so the two stay in step.
  EXPECT_EQ(fingers.sent, (std::vector<std::string>{
                              "bounce 45 1 0.5 0.5 0.5",
                              "control " + std::to_string(std::llround(lf)) + " wings finger"}));
  EXPECT_EQ(fingers.replies, (std::vector<std::string>{"ok", "ok"}));
  EXPECT_EQ(fingers.dataLines, 2u);  // left and right finger flex
  EXPECT_EQ(fingers.utterance->text(), "fly like this");
  // Arm flaps: the shoulder pair.
  const Decision& arms = *fused[1];
  ASSERT_TRUE(arms.segment);
  EXPECT_EQ(arms.segment->pair, JointPair::Shoulder);
  const double la = toSeconds(arms.segment->end - arms.segment->start);
  ASSERT_EQ(arms.sent.size(), 2u);
  EXPECT_EQ(arms.sent[1], "control " + std::to_string(std::llround(la)) + " wings shoulder");
  // 1 Hz arm flaps: bounce speed (1 − 0.25)/(2 − 0.25) = 0.429 within 5 %.
  const auto bounce = creatures::parseBeeCommand(arms.sent[0]).command;
  ASSERT_TRUE(bounce);
  EXPECT_EQ(bounce->verb, creatures::BeeVerb::Bounce);
  EXPECT_NEAR(0.25 + 1.75 * bounce->values[0], 1.0, 0.05);
  EXPECT_EQ(bounce->repeat % 6, 0u);  // 6 passes of whole cycles
  // Every bee line of the session, in order.
  EXPECT_EQ(rig.sent(), (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5", fingers.sent[0],
                                                  fingers.sent[1], arms.sent[0], arms.sent[1]}));
  EXPECT_TRUE(rig.kind(DecisionKind::Unknown).empty());
  EXPECT_TRUE(rig.kind(DecisionKind::NoGesture).empty());

  // The bee flew them: after the finger fusion the wings follow the
  // finger data — finger flex swings 20°..70° of 0–90, so the wings swing
  // between −60 + 120·(20/90) and −60 + 120·(70/90) = ±33°.
  const auto cycleAfter = [&](Instant t) {
    for (const auto& f : rig.animation) {
      if (f.at > t) return f.cycle;
    }
    return std::int64_t{-1};
  };
  const std::int64_t c0 = cycleAfter(fingers.at);
  ASSERT_GE(c0, 0);
  double lo = 1e9, hi = -1e9;
  for (std::int64_t c = c0; c < c0 + 180; ++c) {
    const auto* bee = rig.animation[static_cast<std::size_t>(c)].creature("bee");
    const double w = bee->angle("left.wing", "flap");
    lo = std::min(lo, w);
    hi = std::max(hi, w);
    EXPECT_EQ(bee->activity.size(), 2u);  // bounce and control
  }
  EXPECT_NEAR(hi, 33.3, 3.0);
  EXPECT_NEAR(lo, -33.3, 3.0);
  // Before the first "fly like this" the bee flew its default flight: ±30°.
  double before = 0.0;
  for (std::int64_t c = 200; c < 500; ++c) {
    before =
        std::max(before, std::abs(rig.animation[static_cast<std::size_t>(c)].creature("bee")->angle(
                             "left.wing", "flap")));
  }
  EXPECT_NEAR(before, 30.0, 0.5);
  // The arm flaps' data replaced the finger data on the wings.
  const auto programs = rig.bee.programs();
  ASSERT_EQ(programs.size(), 2u);
  EXPECT_EQ(programs[1].command.source, "shoulder");

  // Every decision as a JSON line with its inputs and instant.
  const auto j = nlohmann::json::parse(decisionToJson(fingers));
  EXPECT_EQ(j["kind"], "fused");
  EXPECT_EQ(j["rule"], "fly like this");
  EXPECT_EQ(j["segment"]["pair"], "finger");
  EXPECT_EQ(j["sent"][1], fingers.sent[1]);
  EXPECT_NEAR(j["utterance"]["start"].get<double>(), 9.6, 1e-9);
}

TEST(Scenario, TheGestureMayComeBeforeTheWords) {
  Rig rig({.startInBeeMode = true});
  rig.body({wristFlaps(2.0, 4.0)}, 20.0);
  rig.words("6.8 7.6 fly like me");  // the segment closed at ~7 s
  rig.run(20.0);
  const auto fused = rig.kind(DecisionKind::Fused);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0]->segment->pair, JointPair::Wrist);
  EXPECT_EQ(fused[0]->sent.back(), "control 5 wings wrist");
  EXPECT_EQ(fused[0]->at, at(7.6) + 300ms);  // at once: nothing else is open
}

TEST(Scenario, AGestureWithNoCoOccurringSpeechDoesNothing) {
  Rig rig({.startInBeeMode = true});
  rig.body({wristFlaps(3.0, 4.0)}, 30.0);
  rig.words("20.0 20.5 fly");  // words long after the gesture
  rig.run(30.0);
  const auto ignored = rig.kind(DecisionKind::GestureIgnored);
  ASSERT_EQ(ignored.size(), 1u);
  EXPECT_EQ(ignored[0]->segment->pair, JointPair::Wrist);
  EXPECT_TRUE(ignored[0]->sent.empty());
  EXPECT_EQ(rig.sent(), (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5"}));
}

TEST(Scenario, LikeThisWithoutAGestureSendsNothingWhenItsWindowCloses) {
  Rig rig({.startInBeeMode = true});
  rig.body({}, 20.0);
  rig.words("2.0 2.8 fly like this");
  rig.run(20.0);
  const auto none = rig.kind(DecisionKind::NoGesture);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0]->at, at(2.8 + 3.0));  // the window: utterance end + 3 s
  EXPECT_TRUE(rig.sent().empty());
  EXPECT_TRUE(rig.bee.programs().empty());
}

TEST(Scenario, AShortBurstIsNotAGesture) {
  Rig rig({.startInBeeMode = true});
  rig.body({wristFlaps(3.0, 1.5)}, 20.0);
  rig.words("2.5 3.2 fly like this");
  rig.run(20.0);
  EXPECT_TRUE(rig.kind(DecisionKind::Fused).empty());
  EXPECT_EQ(rig.kind(DecisionKind::NoGesture).size(), 1u);
}

TEST(Scenario, UnknownPhrasesAreIgnoredAndLogged) {
  Rig rig({.startInBeeMode = true});
  rig.words(R"(
    1.0 2.0 make me a sandwich
    3.0 3.5 please fly
  )");
  rig.run(5.0);
  const auto& d = rig.controller.decisions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].kind, DecisionKind::Unknown);
  EXPECT_EQ(d[0].utterance->text(), "make me a sandwich");
  EXPECT_TRUE(d[0].sent.empty());
  EXPECT_EQ(d[1].rule, "fly");  // "please" is a filler
}

TEST(Scenario, BeeCommandsWaitForDirectABee) {
  Rig rig;
  rig.words(R"(
    1.0 1.4 fly
    2.0 2.8 direct a bee
    3.0 3.4 fly
  )");
  rig.run(5.0);
  const auto& d = rig.controller.decisions();
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].kind, DecisionKind::Ignored);
  EXPECT_NE(d[0].note.find("direct a bee"), std::string::npos);
  EXPECT_EQ(d[2].sent, (std::vector<std::string>{"fly 30 0.5 0.5 0.5 0.5"}));
}

TEST(Scenario, ModifiersActOnTheLastCommand) {
  Rig rig({.startInBeeMode = true});
  rig.body({wristFlaps(20.0, 4.0)}, 40.0);
  rig.words(R"(
    0.5 0.9 faster
    1.0 1.4 fly
    2.0 2.4 faster
    3.0 3.4 fly faster
    4.0 4.4 faster
    5.0 5.4 slower
    6.0 6.4 higher
    7.0 7.4 lower
    19.5 20.3 fly like this
    30.0 30.5 faster
    31.0 31.5 higher
  )");
  rig.run(40.0);
  const auto& d = rig.controller.decisions();
  EXPECT_EQ(d[0].kind, DecisionKind::Ignored);  // nothing to modify yet
  EXPECT_EQ(rig.sent(),
            (std::vector<std::string>{
                "fly 30 0.5 0.5 0.5 0.5", "fly 30 0.5 0.5 0.5 0.75", "fly 30 0.5 0.5 0.5 1",
                "fly 30 0.5 0.5 0.5 1",  // at its limit
                "fly 30 0.5 0.5 0.5 0.75", "fly 30 0.75 0.5 0.5 0.75", "fly 30 0.5 0.5 0.5 0.75",
                // 2.5 Hz wrist flaps: the bounce's fastest rate (2 Hz, speed 1)
                "bounce 55 1 0.5 0.5 0.5", "control 5 wings wrist",
                "bounce 55 1 0.5 0.75 0.5",   // faster: the bounce's forward speed
                "bounce 55 1 0.75 0.75 0.5",  // higher: its height
            }));
  // The control sent with the bounce keeps the wings: modifiers re-send
  // the bounce only, and a bounce drives the wings only as a fallback.
  const auto programs = rig.bee.programs();
  ASSERT_EQ(programs.size(), 2u);
  EXPECT_EQ(programs[0].command.verb, creatures::BeeVerb::Control);
  EXPECT_EQ(formatBeeCommand(programs[1].command), "bounce 55 1 0.75 0.75 0.5");
  EXPECT_EQ(rig.controller.history().size(), 10u);
}

}  // namespace
}  // namespace director::control
