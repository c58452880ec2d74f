// SPDX-License-Identifier: MIT
/// @file
/// @brief Every command of Table 4.1 (the DMMS), spoken, and what it does to the graphical bodies
///        and the view, seen through the animation frames; and "hold the head like this" (chapter
///        5.2) from a static posture.
#include <gtest/gtest.h>

#include "tests/core/director/rig.hpp"

namespace director::control {
namespace {

using body::Dof;
using testing::at;
using testing::Rig;

const creatures::AnimationFrame& frameAt(const Rig& rig, double seconds) {
  for (const auto& f : rig.animation) {
    if (f.at >= at(seconds)) return f;
  }
  return rig.animation.back();
}

double angle(const Rig& rig, double seconds, std::string_view creature, std::string_view seg,
             std::string_view dof) {
  return frameAt(rig, seconds).creature(creature)->angle(seg, dof);
}

// The user's left elbow flex follows t (degrees = 10·t), the right elbow is
// fixed at 5°, the forefinger bends with t: the body is easy to recognise.
void signature(Rig& rig, double seconds) {
  rig.body({}, seconds);
  for (auto& f : rig.frames) {
    const double t = toSeconds(f.updatedAt - kTimeZero);
    f.angle(Dof::LeftElbowFlex) = 10.0 * t;
    f.angle(Dof::RightElbowFlex) = 5.0;
    f.angle(Dof::LeftForeMcp) = std::min(90.0, 9.0 * t);
  }
}

double userLeftElbow(double seconds) {
  return 10.0 * seconds;
}

TEST(Table41, MapTheBodyStopMappingAndTheThreeMaps) {
  Rig rig;
  rig.keepAnimation = true;
  signature(rig, 10.0);
  rig.words(R"(
    0.5 1.0 map the body
    2.0 2.5 mirror map
    4.0 4.5 puppet map
    6.0 6.5 direct map
    8.0 8.5 stop mapping
  )");
  rig.run(10.0);
  // Before "map the body" the figure stands at rest.
  EXPECT_EQ(angle(rig, 0.5, "gbody", "left.forearm", "flex"), 0.0);
  // Direct: left = left (the GBody takes the latest frame at each cycle).
  EXPECT_NEAR(angle(rig, 1.8, "gbody", "left.forearm", "flex"), userLeftElbow(1.8), 0.2);
  EXPECT_NEAR(angle(rig, 1.8, "gbody", "right.forearm", "flex"), 5.0, 1.0);
  // Mirror: left = right.
  EXPECT_NEAR(angle(rig, 3.8, "gbody", "left.forearm", "flex"), 5.0, 1.0);
  EXPECT_NEAR(angle(rig, 3.8, "gbody", "right.forearm", "flex"), userLeftElbow(3.8), 0.2);
  // Puppet: the left forefinger drives the figure's left shoulder over its
  // whole range (9·t degrees of 0–90 → 2·9·t of 0–180).
  EXPECT_NEAR(angle(rig, 5.8, "gbody", "left.upperarm", "elevation"), 2.0 * 9.0 * 5.8, 1.5);
  EXPECT_EQ(angle(rig, 5.8, "gbody", "left.forearm", "twist"), 0.0);
  // Direct again, then stop mapping freezes the figure.
  EXPECT_NEAR(angle(rig, 7.8, "gbody", "left.forearm", "flex"), userLeftElbow(7.8), 0.2);
  const double frozen = angle(rig, 8.9, "gbody", "left.forearm", "flex");
  EXPECT_EQ(angle(rig, 9.9, "gbody", "left.forearm", "flex"), frozen);
  EXPECT_EQ(frameAt(rig, 3.0).creature("gbody")->activity,
            (std::vector<std::string>{"map:mirror"}));
  EXPECT_EQ(rig.controller.decisions().size(), 5u);
  for (const auto& d : rig.controller.decisions()) {
    EXPECT_EQ(d.kind, DecisionKind::Command) << d.rule;
    EXPECT_TRUE(d.sent.empty()) << d.rule;  // body commands send nothing to the bee
  }
}

TEST(Table41, ColorMotionMapColorsSegmentsByEnergy) {
  Rig rig;
  rig.keepAnimation = true;
  rig.body({{segment::JointPair::Shoulder, at(4.0), std::chrono::seconds(4), 1.0, 25.0}}, 12.0);
  rig.words(R"(
    0.5 1.0 map the body
    1.5 2.0 color motion map
    10.0 10.5 color motion map
  )");
  rig.run(12.0);
  const auto* idle = frameAt(rig, 3.5).creature("gbody");
  EXPECT_LT(idle->segment("left.upperarm")->color, 0.05);
  const auto* flapping = frameAt(rig, 7.0).creature("gbody");
  EXPECT_GT(flapping->segment("left.upperarm")->color, 0.9);  // upper arms carry the energy
  EXPECT_LT(flapping->segment("left.forearm")->color, 0.1);
  EXPECT_EQ(flapping->activity, (std::vector<std::string>{"map:direct", "color"}));
  EXPECT_EQ(frameAt(rig, 11.0).creature("gbody")->segment("left.upperarm")->color,
            0.0);  // off again
}

TEST(Table41, AnimateAndResetTheViewRecenterTheBody) {
  Rig rig;
  rig.keepAnimation = true;
  signature(rig, 8.0);
  for (auto& f : rig.frames) {
    if (f.updatedAt >= at(3.0)) f.position(body::Point::TorsoCenter) += Eigen::Vector3d(0, 30, 0);
  }
  rig.words(R"(
    0.2 0.6 map the body
    1.0 1.5 animate the view
    2.0 2.5 reset view
    4.0 4.5 recenter body
  )");
  rig.run(8.0);
  EXPECT_FALSE(frameAt(rig, 0.9).camera.orbiting);
  EXPECT_TRUE(frameAt(rig, 1.9).camera.orbiting);
  EXPECT_GT(frameAt(rig, 2.7).camera.azimuthDeg,
            0.0);  // cycles between the words and their recognition
  EXPECT_FALSE(frameAt(rig, 2.9).camera.orbiting);
  EXPECT_EQ(frameAt(rig, 2.9).camera.azimuthDeg, 0.0);
  // The user stepped 30 cm left: the figure followed, until recentred.
  EXPECT_NEAR(frameAt(rig, 3.5).creature("gbody")->rootCm.y(), 30.0, 1e-6);
  EXPECT_NEAR(frameAt(rig, 5.0).creature("gbody")->rootCm.y(), 0.0, 1e-6);
}

TEST(Table41, RecordPlaybackPartnerAndInteract) {
  Rig rig;
  rig.keepAnimation = true;
  std::vector<Recording> saved;
  rig.controller.setRecordingSink([&](const Recording& r) { saved.push_back(r); });
  signature(rig, 30.0);
  rig.words(R"(
    0.2 0.6 map the body
    1.0 1.4 record motion
    5.0 5.5 stop recording
    6.0 6.5 playback motion
    12.0 12.5 create a partner
    13.0 13.5 interact with partner
  )");
  rig.run(30.0);
  ASSERT_EQ(saved.size(), 1u);
  const Recording& r = saved[0];
  // Frames from the recognition of "record motion" (1.7 s) to that of
  // "stop recording" (5.8 s), at 100 Hz.
  EXPECT_NEAR(toSeconds(r.frames.front().updatedAt - kTimeZero), 1.7, 0.011);
  EXPECT_NEAR(toSeconds(r.frames.back().updatedAt - kTimeZero), 5.8, 0.011);
  EXPECT_EQ(rig.controller.savedMotion()->frames.size(), r.frames.size());
  // Playback (recognised at 6.8 s): the figure moves as it did 5.1 s
  // earlier, not as the user moves now; then it goes back to live.
  const double t = 8.0;
  const double offset = t - 6.8;
  EXPECT_NEAR(angle(rig, t, "gbody", "left.forearm", "flex"), userLeftElbow(1.7 + offset), 0.2);
  EXPECT_EQ(frameAt(rig, t).creature("gbody")->activity, (std::vector<std::string>{"playback"}));
  EXPECT_NEAR(angle(rig, 11.5, "gbody", "left.forearm", "flex"), userLeftElbow(11.5), 0.2);
  // No partner before "create a partner", then one, standing beside.
  EXPECT_EQ(frameAt(rig, 12.0).creature("partner"), nullptr);
  const auto* partner = frameAt(rig, 13.0).creature("partner");
  ASSERT_NE(partner, nullptr);
  EXPECT_NEAR(partner->rootCm.y(), 120.0, 1e-6);
  // Interact: the partner loops the recording while the GBody is live.
  const double start = 13.8, len = toSeconds(r.length());
  for (const double s : {15.0, 20.0, 27.0}) {
    const double loop = std::fmod(s - start, len);
    EXPECT_NEAR(angle(rig, s, "partner", "left.forearm", "flex"), userLeftElbow(1.7 + loop), 0.25)
        << s;
    EXPECT_NEAR(angle(rig, s, "gbody", "left.forearm", "flex"), userLeftElbow(s), 0.2) << s;
  }
  EXPECT_EQ(frameAt(rig, 20.0).creature("partner")->activity,
            (std::vector<std::string>{"playback:loop"}));
}

TEST(Table41, PlaybackAndInteractNeedWhatTheyPlay) {
  Rig rig;
  rig.words(R"(
    1.0 1.5 playback motion
    2.0 2.5 interact with partner
    3.0 3.5 stop recording
    4.0 4.5 create a partner
    5.0 5.5 create a partner
  )");
  rig.run(6.0);
  const auto& d = rig.controller.decisions();
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].kind, DecisionKind::Ignored);
  EXPECT_NE(d[0].note.find("record motion"), std::string::npos);
  EXPECT_EQ(d[1].kind, DecisionKind::Ignored);
  EXPECT_EQ(d[2].kind, DecisionKind::Ignored);
  EXPECT_EQ(d[3].kind, DecisionKind::Command);
  EXPECT_EQ(d[4].kind, DecisionKind::Ignored);
}

TEST(Table41, DirectABeeHidesTheBodiesAndMapTheBodyBringsThemBack) {
  Rig rig;
  rig.keepAnimation = true;
  rig.words(R"(
    0.5 1.0 create a partner
    1.5 2.0 direct a bee
    3.0 3.5 map the body
  )");
  rig.run(5.0);
  EXPECT_TRUE(frameAt(rig, 1.5).creature("gbody")->visible);
  EXPECT_FALSE(frameAt(rig, 2.5).creature("gbody")->visible);
  EXPECT_FALSE(frameAt(rig, 2.5).creature("partner")->visible);
  EXPECT_TRUE(frameAt(rig, 4.5).creature("gbody")->visible);
  EXPECT_EQ(rig.controller.mode(), Mode::Body);
}

TEST(NextSteps, HoldTheHeadLikeThisHoldsTheStaticPosture) {
  Rig rig({.startInBeeMode = true});
  rig.body({}, 10.0);
  for (auto& f : rig.frames) {
    if (f.updatedAt >= at(2.0) && f.updatedAt <= at(4.0)) {
      f.angle(Dof::NeckElevation) = 30.0;  // head up
      f.angle(Dof::NeckTwist) = -20.0;     // turned left
    }
    if (f.updatedAt >= at(6.0)) {
      f.angle(Dof::LeftShoulderElevation) = 90.0;  // arms out level
      f.angle(Dof::RightShoulderElevation) = 90.0;
    }
  }
  rig.words(R"(
    2.5 3.5 hold the head like this
    7.0 8.0 hold the wings like this
    8.5 9.0 hold the tail like this
  )");
  rig.run(10.0);
  // Neck elevation 30 of −45..45 → 0.833; twist −20 of −60..60 → 0.333,
  // and left is the bee's positive yaw → 0.667 (ranges: core/body/ranges.hpp).
  EXPECT_EQ(rig.sent(), (std::vector<std::string>{"hold 5 head 0.833 0.667", "hold 5 wings 0.5"}));
  EXPECT_NEAR(rig.bee.pose().headPitchDeg, 0.0, 1e-9);  // 5 s later the head hold has ended
  EXPECT_NEAR(rig.bee.pose().wingDeg[0], 0.0, 1e-9);    // wings level (0.5 of ±60)
  // "tail" is no part of the bee: no rule spots the words.
  EXPECT_EQ(rig.controller.decisions().back().kind, DecisionKind::Unknown);
}

}  // namespace
}  // namespace director::control
