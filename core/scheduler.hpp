// SPDX-License-Identifier: MIT
/// @file
/// @brief The discrete-event scheduler that runs virtual time.
///
/// Tasks run in order of (deadline, scheduling order); the clock jumps from
/// one deadline to the next, so a ten-minute scenario runs as fast as the
/// CPU allows and exactly the same way every time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/executor.hpp"
#include "core/task_queue.hpp"

namespace director {

class VirtualScheduler final : public Executor {
 public:
  explicit VirtualScheduler(Instant start = kTimeZero) : clock_(start) {}

  [[nodiscard]] Instant now() const override { return clock_.now(); }
  TimerId scheduleAt(Instant deadline, Task task) override;
  bool cancel(TimerId id) override;

  /// Runs every task due at or before `until` (including tasks those tasks
  /// schedule within the window), then leaves now() == until. Returns the
  /// number of tasks run.
  std::size_t runUntil(Instant until);
  std::size_t runFor(Duration d) { return runUntil(now() + d); }
  /// Runs the earliest pending task, advancing the clock to its deadline.
  /// Returns false when nothing is pending.
  bool runNext();
  /// Runs tasks until none is pending or `limit` have run; returns how many
  /// ran. The limit stops a self-rescheduling task from looping forever.
  std::size_t runUntilIdle(std::size_t limit = 10'000'000);

  [[nodiscard]] std::optional<Instant> nextDeadline() const { return queue_.nextDeadline(); }
  [[nodiscard]] std::size_t pending() const { return queue_.size(); }
  [[nodiscard]] std::uint64_t tasksRun() const { return tasksRun_; }

 private:
  VirtualClock clock_;
  TaskQueue queue_;
  std::uint64_t tasksRun_ = 0;
};

}  // namespace director
