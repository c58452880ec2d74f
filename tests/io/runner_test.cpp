// SPDX-License-Identifier: MIT
/// @file
/// @brief The real-time runner (io/runner.hpp): its clock, tasks by deadline then scheduling
///        order, never early.
#include "io/runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <thread>
#include <vector>

namespace director::io {
namespace {

TEST(RealtimeRunner, NowIsCLOCK_MONOTONIC) {
  RealtimeRunner runner;
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  const Instant mono{Duration{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec}};
  const Instant ours = runner.now();
  EXPECT_GE(ours, mono);
  EXPECT_LT(ours - mono, 100ms);
}

TEST(RealtimeRunner, RunsTasksByDeadlineThenSchedulingOrder) {
  RealtimeRunner runner;
  std::vector<int> order;
  const Instant t0 = runner.now() + 20ms;
  runner.scheduleAt(t0 + 5ms, [&] { order.push_back(3); });
  runner.scheduleAt(t0, [&] { order.push_back(1); });
  runner.scheduleAt(t0, [&] { order.push_back(2); });
  runner.scheduleAt(t0 + 5ms, [&] { order.push_back(4); });
  ASSERT_TRUE(runner.runUntil([&] { return order.size() == 4; }, 2s));
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4}));
}

TEST(RealtimeRunner, TaskNeverRunsBeforeItsDeadline) {
  RealtimeRunner runner;
  std::vector<Duration> early;
  int ran = 0;
  for (int i = 0; i < 50; ++i) {
    const Instant deadline = runner.now() + std::chrono::milliseconds(i % 7);
    runner.scheduleAt(deadline, [&, deadline] {
      if (runner.now() < deadline) early.push_back(deadline - runner.now());
      ++ran;
    });
  }
  ASSERT_TRUE(runner.runUntil([&] { return ran == 50; }, 2s));
  EXPECT_TRUE(early.empty());
}

TEST(RealtimeRunner, CancelledTaskDoesNotRun) {
  RealtimeRunner runner;
  bool cancelledRan = false;
  bool laterRan = false;
  const TimerId id = runner.scheduleAfter(5ms, [&] { cancelledRan = true; });
  runner.scheduleAfter(15ms, [&] { laterRan = true; });
  EXPECT_TRUE(runner.cancel(id));
  EXPECT_FALSE(runner.cancel(id));
  ASSERT_TRUE(runner.runUntil([&] { return laterRan; }, 2s));
  EXPECT_FALSE(cancelledRan);
}

TEST(RealtimeRunner, PostRunsAfterTheCurrentTaskNotInside) {
  RealtimeRunner runner;
  std::vector<int> order;
  runner.post([&] {
    runner.post([&] { order.push_back(2); });
    order.push_back(1);
  });
  ASSERT_TRUE(runner.runUntil([&] { return order.size() == 2; }, 2s));
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

TEST(RealtimeRunner, SelfRepostingTaskDoesNotStarveOtherWork) {
  RealtimeRunner runner;
  int spins = 0;
  bool timerRan = false;
  std::function<void()> spin = [&] {
    ++spins;
    if (!timerRan) runner.post(spin);
  };
  runner.post(spin);
  runner.scheduleAfter(10ms, [&] { timerRan = true; });
  ASSERT_TRUE(runner.runUntil([&] { return timerRan; }, 2s));
  EXPECT_GT(spins, 1);
}

TEST(RealtimeRunner, PostFromAnotherThreadRunsOnTheRunnerThread) {
  RealtimeRunner runner;
  std::atomic<bool> ran{false};
  std::thread::id ranOn;
  std::thread other([&] {
    runner.postFromAnyThread([&] {
      ranOn = std::this_thread::get_id();
      ran = true;
    });
  });
  ASSERT_TRUE(runner.runUntil([&] { return ran.load(); }, 2s));
  other.join();
  EXPECT_EQ(ranOn, std::this_thread::get_id());
}

TEST(RealtimeRunner, StopEndsRun) {
  RealtimeRunner runner;
  // `start` first: the timer is due 10 ms after the instant it is scheduled
  // at, which is no earlier than `start` (read after it, a slow moment
  // between the two made the elapsed time look short).
  const Instant start = runner.now();
  runner.scheduleAfter(10ms, [&] { runner.stop(); });
  runner.run();
  EXPECT_GE(runner.now() - start, 10ms);
  EXPECT_LT(runner.now() - start, 2s);
  // The runner can run again after a stop.
  bool again = false;
  runner.post([&] { again = true; });
  EXPECT_TRUE(runner.runUntil([&] { return again; }, 2s));
}

TEST(RealtimeRunner, RunUntilTimesOutWithoutSpinning) {
  RealtimeRunner runner;
  const Instant start = runner.now();
  std::clock_t cpuStart = std::clock();
  EXPECT_FALSE(runner.runUntil([] { return false; }, 200ms));
  const Duration wall = runner.now() - start;
  const double cpuSeconds = static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
  EXPECT_GE(wall, 200ms);
  EXPECT_LT(wall, 2s);
  EXPECT_LT(cpuSeconds, 0.1);  // waited on the reactor, not in a loop
}

// No drift: a PeriodicTimer at 1 kHz for 2 s on absolute deadlines gives
// exactly one tick per millisecond of elapsed schedule, each at its exact
// instant, however late the machine runs individual ticks.
TEST(RealtimeRunner, PeriodicTimerAt1kHzDoesNotDrift) {
  RealtimeRunner runner;
  PeriodicTimer timer(runner);
  constexpr std::int64_t kTicks = 2000;
  std::vector<Duration> lateness;
  lateness.reserve(kTicks);
  std::int64_t expectedNext = 0;
  bool inOrder = true;
  const Instant first = runner.now() + 10ms;
  timer.startHz(first, 1000.0, [&](std::int64_t k, Instant scheduled) {
    inOrder = inOrder && k == expectedNext && scheduled == first + std::chrono::milliseconds(k);
    ++expectedNext;
    lateness.push_back(runner.now() - scheduled);
    if (k + 1 == kTicks) timer.stop();
  });
  ASSERT_TRUE(runner.runUntil([&] { return !timer.running(); }, 10s));
  const Instant end = runner.now();
  EXPECT_TRUE(inOrder);
  EXPECT_EQ(static_cast<std::int64_t>(lateness.size()), kTicks);
  EXPECT_EQ(timer.ticks(), kTicks);
  // The last tick is due 1.999 s after the first; finishing within a
  // generous bound of that shows no accumulated drift.
  EXPECT_GE(end - first, 1999ms);
  EXPECT_LT(end - first, 1999ms + 500ms);
  for (const Duration d : lateness) ASSERT_GE(d, Duration::zero());

  std::vector<Duration> sorted = lateness;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) {
    return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
  };
  std::cout << "1 kHz PeriodicTimer lateness over " << sorted.size() << " ticks: median "
            << formatDuration(pct(0.5)) << ", p90 " << formatDuration(pct(0.9)) << ", p99 "
            << formatDuration(pct(0.99)) << ", max " << formatDuration(sorted.back())
            << ", late ticks (> 1 period) " << timer.lateTicks() << "\n";
}

}  // namespace
}  // namespace director::io
