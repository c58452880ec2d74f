// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/scheduler.hpp: The discrete-event scheduler that runs virtual time.
#include "core/scheduler.hpp"

#include <map>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "core/task_queue.hpp"

#include <array>
#include <string>
#include <vector>

namespace director {
namespace {

// The heap of slots against an ordered map, over random pushes, cancels
// (of pending, run and never-issued ids) and pops: same order, same answers.
TEST(TaskQueue, MatchesAnOrderedReferenceUnderRandomUse) {
  TaskQueue q;
  std::map<std::pair<Instant, std::uint64_t>, int> reference;  // (deadline, sequence) -> tag
  std::map<int, std::pair<TimerId, std::pair<Instant, std::uint64_t>>> ids;  // tag -> id, key
  std::vector<TimerId> gone;  // ids whose task ran or was cancelled
  std::mt19937 rng(7);
  int ran = -1;
  for (int tag = 0; tag < 20000; ++tag) {
    const unsigned op = rng() % 10;
    if (op < 5 || reference.empty()) {
      const Instant at = kTimeZero + std::chrono::microseconds(rng() % 500);
      const std::uint64_t seq = q.nextSequence();
      const TimerId id = q.push(at, [&ran, tag] { ran = tag; });
      reference[{at, seq}] = tag;
      ids[tag] = {id, {at, seq}};
    } else if (op < 7) {
      auto it = ids.begin();
      std::advance(it, static_cast<long>(rng() % ids.size()));
      ASSERT_TRUE(q.cancel(it->second.first));
      reference.erase(it->second.second);
      gone.push_back(it->second.first);
      ids.erase(it);
    } else if (op < 8 && !gone.empty()) {
      EXPECT_FALSE(q.cancel(gone[rng() % gone.size()]));  // a reused slot must not match
    } else {
      TaskQueue::Entry e = q.popFront();
      const auto want = reference.begin();
      ASSERT_EQ(e.deadline, want->first.first);
      ASSERT_EQ(e.sequence, want->first.second);
      e.task();
      ASSERT_EQ(ran, want->second);
      gone.push_back(ids[want->second].first);
      ids.erase(want->second);
      reference.erase(want);
    }
    ASSERT_EQ(q.size(), reference.size());
  }
}

TEST(TaskQueue, SmallTasksLiveInPlaceAndClearDestroysWhatTheyCaptured) {
  auto token = std::make_shared<int>(1);
  {
    Task small([token, a = 1, b = 2] { (void)a, (void)b; });
    EXPECT_TRUE(small.isInline());
    Task big([token, pad = std::array<char, 200>{}] { (void)pad; });
    EXPECT_FALSE(big.isInline());
    TaskQueue q;
    q.push(kTimeZero, std::move(small));
    q.push(kTimeZero, std::move(big));
    EXPECT_EQ(token.use_count(), 3);
    q.clear();
    EXPECT_EQ(token.use_count(), 1);
  }
}

TEST(VirtualScheduler, RunsTasksInDeadlineOrder) {
  VirtualScheduler s;
  std::vector<int> order;
  s.scheduleAt(kTimeZero + 30ms, [&] { order.push_back(3); });
  s.scheduleAt(kTimeZero + 10ms, [&] { order.push_back(1); });
  s.scheduleAt(kTimeZero + 20ms, [&] { order.push_back(2); });
  EXPECT_EQ(s.runUntilIdle(), 3u);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(s.now(), kTimeZero + 30ms);
}

TEST(VirtualScheduler, TiesRunInSchedulingOrder) {
  VirtualScheduler s;
  std::string order;
  for (char c : std::string("abcdefgh")) s.scheduleAt(kTimeZero + 5ms, [&order, c] { order += c; });
  s.runUntilIdle();
  EXPECT_EQ(order, "abcdefgh");
}

TEST(VirtualScheduler, PastDeadlinesRunNowInFifoOrderAfterCurrentTask) {
  VirtualScheduler s;
  std::string order;
  s.scheduleAt(kTimeZero + 10ms, [&] {
    order += 'a';
    s.scheduleAt(kTimeZero, [&] { order += 'c'; });  // in the past: runs at 10 ms
    s.post([&] { order += 'd'; });
    order += 'b';  // not re-entrant: c and d run after this task returns
  });
  s.scheduleAt(kTimeZero + 10ms, [&] { order += 'x'; });
  s.runUntilIdle();
  EXPECT_EQ(order, "abxcd");
  EXPECT_EQ(s.now(), kTimeZero + 10ms);
}

TEST(VirtualScheduler, CancelRemovesOnlyThatTask) {
  VirtualScheduler s;
  int ran = 0;
  const TimerId a = s.scheduleAfter(1ms, [&] { ran += 1; });
  s.scheduleAfter(2ms, [&] { ran += 10; });
  EXPECT_TRUE(s.cancel(a));
  EXPECT_FALSE(s.cancel(a));
  EXPECT_FALSE(s.cancel(TimerId{}));
  s.runUntilIdle();
  EXPECT_EQ(ran, 10);
}

TEST(VirtualScheduler, RunUntilStopsAtTheInstantAndIncludesTasksScheduledInTheWindow) {
  VirtualScheduler s;
  int ran = 0;
  s.scheduleAt(kTimeZero + 1ms, [&] {
    ++ran;
    s.scheduleAt(kTimeZero + 2ms, [&] { ++ran; });   // inside the window
    s.scheduleAt(kTimeZero + 50ms, [&] { ++ran; });  // outside
  });
  EXPECT_EQ(s.runUntil(kTimeZero + 10ms), 2u);
  EXPECT_EQ(ran, 2);
  EXPECT_EQ(s.now(), kTimeZero + 10ms);
  EXPECT_EQ(s.pending(), 1u);
  EXPECT_EQ(s.nextDeadline(), kTimeZero + 50ms);
}

TEST(Timer, RearmingReplacesAndDestructionCancels) {
  VirtualScheduler s;
  int ran = 0;
  {
    Timer t(s);
    t.armAfter(5ms, [&] { ran += 1; });
    t.armAfter(7ms, [&] { ran += 100; });
    EXPECT_TRUE(t.armed());
    EXPECT_EQ(t.deadline(), kTimeZero + 7ms);
    s.runUntil(kTimeZero + 10ms);
    EXPECT_FALSE(t.armed());
    t.armAfter(5ms, [&] { ran += 1000; });
  }  // destroyed while armed
  s.runUntilIdle();
  EXPECT_EQ(ran, 100);
}

TEST(Timer, TaskMayRearmItsOwnTimer) {
  VirtualScheduler s;
  Timer t(s);
  int ticks = 0;
  std::function<void()> tick = [&] {
    if (++ticks < 5) t.armAfter(1ms, tick);
  };
  t.armAfter(1ms, tick);
  s.runUntilIdle();
  EXPECT_EQ(ticks, 5);
  EXPECT_EQ(s.now(), kTimeZero + 5ms);
}

TEST(PeriodicTimer, HundredHertzForAnHourIsExactly360000TicksWithoutDrift) {
  VirtualScheduler s;
  PeriodicTimer p(s);
  std::int64_t count = 0;
  Instant last{};
  p.startHz(kTimeZero, 100.0, [&](std::int64_t k, Instant at) {
    EXPECT_EQ(k, count);
    ++count;
    last = at;
  });
  s.runUntil(kTimeZero + std::chrono::hours(1) - 1ns);
  EXPECT_EQ(count, 360'000);
  EXPECT_EQ(last, kTimeZero + 10ms * 359'999);
}

TEST(PeriodicTimer, MillionTicksAtAnUnevenRateLandOnExactInstants) {
  // 85 Hz: the period 11.764705882... ms is not a whole number of ns.
  VirtualScheduler s;
  PeriodicTimer p(s);
  std::int64_t count = 0;
  bool exact = true;
  p.startHz(kTimeZero + 3ms, 85.0, [&](std::int64_t k, Instant at) {
    ++count;
    const Int128 expected = static_cast<Int128>(k) * 1'000'000'000 / 85;
    if (at != kTimeZero + 3ms + Duration{static_cast<std::int64_t>(expected)}) exact = false;
    if (s.now() != at) exact = false;
  });
  s.runUntil(kTimeZero + 3ms + Duration{static_cast<std::int64_t>(1'000'000LL * 1'000'000'000 / 85)});
  EXPECT_EQ(count, 1'000'001);
  EXPECT_TRUE(exact);
  EXPECT_EQ(p.lateTicks(), 0);
}

TEST(PeriodicTimer, StopFromTheHandler) {
  VirtualScheduler s;
  PeriodicTimer p(s);
  int count = 0;
  p.startHz(kTimeZero, 1000.0, [&](std::int64_t, Instant) {
    if (++count == 3) p.stop();
  });
  s.runUntilIdle();
  EXPECT_EQ(count, 3);
  EXPECT_FALSE(p.running());
}

}  // namespace
}  // namespace director
