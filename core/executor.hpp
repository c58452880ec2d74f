// SPDX-License-Identifier: MIT
/// @file
/// @brief Clock and Executor: the only way code below io/ learns the time
///        and asks to be woken.
///
/// Sessions, device models and wires are written against `Executor`. In
/// tests and `--virtual` runs it is a `VirtualScheduler` (core/scheduler.hpp);
/// in real time it is the Asio runner in io/. Both run every task on one
/// thread, so objects sharing an executor need no locks.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>

#include "core/task.hpp"
#include "core/time.hpp"

namespace director {

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual Instant now() const = 0;
};

/// A clock that only moves when told to: the time base of virtual runs.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(Instant start = kTimeZero) : now_(start) {}
  [[nodiscard]] Instant now() const override { return now_; }
  /// Moves the clock forward to `t`; a `t` in the past is ignored (time is
  /// monotonic).
  void advanceTo(Instant t) {
    if (t > now_) now_ = t;
  }
  void advanceBy(Duration d) { advanceTo(now_ + d); }

 private:
  Instant now_;
};

/// Identifies one scheduled task. Zero is never a valid id.
struct TimerId {
  std::uint64_t value = 0;
  [[nodiscard]] bool valid() const { return value != 0; }
  friend bool operator==(TimerId, TimerId) = default;
};

/// Runs tasks at absolute instants, one at a time, on one thread.
///
/// Contract for every implementation:
/// - A task scheduled for an instant at or before now() runs as soon as the
///   running task returns, never re-entrantly inside scheduleAt().
/// - Tasks due at the same instant run in the order they were scheduled.
/// - now() inside a task is at least the task's deadline (equal in virtual
///   time; later by the scheduling latency in real time).
class Executor : public Clock {
 public:
  virtual TimerId scheduleAt(Instant deadline, Task task) = 0;
  /// Cancels a pending task. Returns false if it already ran, was already
  /// cancelled, or the id is invalid.
  virtual bool cancel(TimerId id) = 0;

  TimerId scheduleAfter(Duration delay, Task task) {
    return scheduleAt(now() + delay, std::move(task));
  }
  /// Runs `task` after the current task, in FIFO order with other posts.
  TimerId post(Task task) { return scheduleAt(now(), std::move(task)); }
};

/// One re-armable timer that cancels itself when destroyed, so an object
/// that owns its timers can never be called back after it is gone.
class Timer {
 public:
  explicit Timer(Executor& executor) : executor_(&executor) {}
  ~Timer() { cancel(); }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;

  /// Arms the timer for `deadline`, replacing any earlier arming.
  void armAt(Instant deadline, Task task);
  void armAfter(Duration delay, Task task) { armAt(executor_->now() + delay, std::move(task)); }
  /// Disarms the timer and destroys its task (and what it captured).
  void cancel();
  [[nodiscard]] bool armed() const { return id_.valid(); }
  [[nodiscard]] std::optional<Instant> deadline() const {
    return armed() ? std::optional<Instant>(deadline_) : std::nullopt;
  }
  [[nodiscard]] Executor& executor() const { return *executor_; }

 private:
  Executor* executor_;
  TimerId id_{};
  Instant deadline_{};
  /// The armed task, kept here so that the executor only holds a pointer
  /// to this timer (no wrapper around the task, nothing allocated).
  Task task_;
};

/// Calls a handler at start + k * period for k = 0, 1, 2, ... on absolute
/// deadlines, so it never drifts: 100 Hz for an hour is exactly 360 000
/// ticks. The period is a rational number of nanoseconds
/// (`periodNumeratorNs / periodDenominator`), so 85 Hz is exactly
/// 1e9 / 85 ns. If the executor runs late (real time), late ticks still run,
/// each with its own scheduled instant, and `lateTicks()` counts them.
class PeriodicTimer {
 public:
  /// Handler arguments: tick index k and its scheduled instant.
  using Handler = std::function<void(std::int64_t tick, Instant scheduled)>;

  explicit PeriodicTimer(Executor& executor) : timer_(executor) {}

  void start(Instant first, std::int64_t periodNumeratorNs, std::int64_t periodDenominator,
             Handler handler);
  /// Frequency form: ticks at `hz` per second (hz > 0).
  void startHz(Instant first, double hz, Handler handler);
  void stop() { timer_.cancel(); }
  [[nodiscard]] bool running() const { return timer_.armed(); }
  [[nodiscard]] std::int64_t ticks() const { return next_; }
  /// Ticks whose handler ran more than one period after their instant.
  [[nodiscard]] std::int64_t lateTicks() const { return late_; }
  /// The instant of tick k (for k >= 0) of the current schedule.
  [[nodiscard]] Instant tickInstant(std::int64_t k) const {
    return nthTick(first_, k, numerator_, denominator_);
  }

 private:
  void arm();

  Timer timer_;
  Handler handler_;
  Instant first_{};
  std::int64_t numerator_ = 1;
  std::int64_t denominator_ = 1;
  std::int64_t next_ = 0;
  std::int64_t late_ = 0;
};

}  // namespace director
