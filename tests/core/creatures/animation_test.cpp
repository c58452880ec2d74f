// SPDX-License-Identifier: MIT
/// @file
/// @brief The animation engine: 60 Hz cycles on absolute deadlines in virtual time or stepped by
///        the caller (3.3.3's synchronous mode), one frame each, as values and as a JSON line a
///        viewer can parse.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/creatures/gbody.hpp"
#include "core/scheduler.hpp"

namespace director::creatures {
namespace {

TEST(Animator, FreeRunsAtSixtyHertzOnAbsoluteDeadlines) {
  VirtualScheduler scheduler;
  Bee bee;
  Animator animator;
  animator.add(bee);
  std::vector<AnimationFrame> frames;
  animator.setFrameSink([&](const AnimationFrame& f) { frames.push_back(f); });
  ASSERT_TRUE(bee.execute("fly 30 0.5 0.5 0.5 0.5"));
  animator.start(scheduler, kTimeZero);
  scheduler.runUntil(kTimeZero + std::chrono::seconds(60));
  ASSERT_EQ(frames.size(), 3601u);  // cycles at 0, 1/60, ..., 60 s
  EXPECT_EQ(frames[60].at, kTimeZero + std::chrono::seconds(1));
  EXPECT_EQ(frames[3600].at, kTimeZero + std::chrono::seconds(60));
  EXPECT_EQ(frames[3600].cycle, 3600);
  ASSERT_NE(frames[10].creature("bee"), nullptr);
  // The frame's bee is the bee's state at that cycle.
  EXPECT_EQ(frames.back().creature("bee")->rootCm, bee.state().rootCm);
  animator.stop();
  scheduler.runFor(std::chrono::seconds(1));
  EXPECT_EQ(frames.size(), 3601u);
}

TEST(Animator, SynchronousModeCyclesWhenTheCallerSays) {
  Bee bee;
  GBody body;
  Animator animator;
  animator.add(bee);
  animator.add(body);
  std::vector<std::int64_t> hooked;
  animator.setCycleHook([&](std::int64_t k, Instant) { hooked.push_back(k); });
  for (int i = 0; i < 5; ++i) animator.cycle(kTimeZero + std::chrono::milliseconds(7 * i));
  EXPECT_EQ(hooked, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(animator.last().creatures.size(), 2u);
  EXPECT_EQ(bee.cycles(), 5);
  animator.remove(body);
  EXPECT_EQ(animator.cycle(kTimeZero + std::chrono::seconds(1)).creatures.size(), 1u);
}

TEST(Animator, CameraOrbitsWhileAnimatedAndResets) {
  Animator animator;
  animator.camera().orbiting = true;
  for (int i = 0; i < 60; ++i) animator.cycle(kTimeZero);
  EXPECT_NEAR(animator.last().camera.azimuthDeg, 12.0, 1e-9);
  animator.resetCamera();
  EXPECT_EQ(animator.camera().azimuthDeg, 0.0);
  EXPECT_FALSE(animator.camera().orbiting);
}

TEST(FrameJson, IsOneLineAViewerCanParse) {
  Bee bee;
  GBody body("partner");
  body.setColor(body.forearm[0], 0.5);
  body.setActivity({"map:direct"});
  Animator animator;
  animator.add(bee);
  animator.add(body);
  ASSERT_TRUE(bee.execute("fly 30 0.5 0.5 0.5 0.5"));
  for (int i = 0; i < 10; ++i) animator.cycle(kTimeZero + std::chrono::milliseconds(i * 16));
  const std::string line = frameToJson(animator.last());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["cycle"], 9);
  EXPECT_NEAR(j["t"].get<double>(), 0.144, 1e-9);
  ASSERT_EQ(j["creatures"].size(), 2u);
  const auto& b = j["creatures"][0];
  EXPECT_EQ(b["name"], "bee");
  EXPECT_EQ(b["activity"][0], "fly#1");
  EXPECT_EQ(b["segments"].size(), 4u);
  EXPECT_EQ(b["segments"][2]["name"], "left.wing");
  EXPECT_NEAR(b["segments"][2]["dofs"]["flap"].get<double>(), bee.pose().wingDeg[0], 1e-4);
  EXPECT_NEAR(b["root"]["p"][2].get<double>(), bee.state().rootCm.z(), 1e-4);
  const auto& p = j["creatures"][1];
  EXPECT_EQ(p["kind"], "gbody");
  EXPECT_EQ(p["segments"][3]["name"], "left.forearm");
  EXPECT_EQ(p["segments"][3]["color"], 0.5);
  EXPECT_EQ(p["activity"][0], "map:direct");
}

}  // namespace
}  // namespace director::creatures
