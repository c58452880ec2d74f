// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee service's per-client protocol rules, in virtual time.
#include <gtest/gtest.h>

#include "core/scheduler.hpp"
#include "server/bee/bee_service.hpp"

namespace director::beeserver {
namespace {

TEST(BeeService, AnswersEveryLineOkOrErrorAndSkipsBlankLines) {
  VirtualScheduler scheduler;
  BeeService service(scheduler);
  ClientState client;
  EXPECT_EQ(service.handle("fly 30 0.5 0.5 0.5 0.5", client), "ok");
  EXPECT_EQ(service.handle("fly 30 2 0.5 0.5", client),
            "error fly: bounce_ht '2' must be a normalised value from 0 to 1");
  EXPECT_EQ(service.handle("control 3 wings wrist", client),
            "error control: no recorded data for left.wrist.pitch or right.wrist.pitch (send data "
            "lines first)");
  EXPECT_EQ(service.handle("", client), std::nullopt);
  EXPECT_EQ(service.handle("# note", client), std::nullopt);
  EXPECT_EQ(service.handle("data left.wrist.pitch 60 0 10 20 10", client), "ok");
  EXPECT_EQ(service.handle("control 3 wings wrist", client), "ok");
  EXPECT_EQ(client.lines, 5u);
  EXPECT_EQ(client.errors, 2u);
  EXPECT_EQ(service.bee().programs().size(), 2u);
  EXPECT_FALSE(client.frames);
  EXPECT_EQ(service.handle("frames on", client), "ok");
  EXPECT_TRUE(client.frames);
  EXPECT_EQ(service.handle("quit", client), "ok");
  EXPECT_TRUE(client.closing);
  EXPECT_TRUE(service.bee().programs().empty());
}

TEST(BeeService, AnimatesAtSixtyHertzAndHandsOutJsonFrames) {
  VirtualScheduler scheduler;
  BeeService service(scheduler);
  std::vector<std::string> lines;
  service.setFrameSink(
      [&](const creatures::AnimationFrame&, const std::string& json) { lines.push_back(json); });
  service.start(kTimeZero);
  ClientState client;
  ASSERT_EQ(service.handle("fly 30 0.5 0.5 0.5 0.5", client), "ok");
  scheduler.runUntil(kTimeZero + std::chrono::seconds(2));
  EXPECT_EQ(lines.size(), 121u);
  EXPECT_NE(lines.back().find("\"fly#1\""), std::string::npos);
}

}  // namespace
}  // namespace director::beeserver
