// SPDX-License-Identifier: MIT
/// @file
/// @brief RealtimeRunner: the Executor of real-time runs, on one Boost.Asio
///        io_context driven by one thread.
///
/// The same session, device model and wire objects that VirtualScheduler
/// runs in virtual time run here against CLOCK_MONOTONIC. Tasks scheduled
/// with scheduleAt() sit in one ordered queue (deadline, then scheduling
/// order) served by one steady_timer, so ties run in the order they were
/// scheduled and periodic work on absolute deadlines never drifts. The OS
/// links (pty, serial port, TCP) put their asynchronous operations on the
/// same io_context, so every handler of a run executes on the thread that
/// called run() and objects sharing the runner need no locks.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "core/executor.hpp"
#include "core/task_queue.hpp"
#include "io/asio.hpp"

namespace director::io {

/// The Instant of a std::chrono::steady_clock time point (CLOCK_MONOTONIC
/// on Linux, so comparable across processes on one machine).
[[nodiscard]] Instant toInstant(std::chrono::steady_clock::time_point t);
[[nodiscard]] std::chrono::steady_clock::time_point toSteady(Instant t);
/// CLOCK_MONOTONIC now, for io/ and apps/ code that has no runner at hand.
[[nodiscard]] Instant monotonicNow();

class RealtimeRunner final : public Executor {
 public:
  RealtimeRunner();
  ~RealtimeRunner() override;
  RealtimeRunner(const RealtimeRunner&) = delete;
  RealtimeRunner& operator=(const RealtimeRunner&) = delete;

  /// CLOCK_MONOTONIC as an Instant.
  [[nodiscard]] Instant now() const override;
  /// Runs `task` on the runner thread at `deadline` (as soon as possible if
  /// it is not in the future). Only from the runner thread (or before run()).
  TimerId scheduleAt(Instant deadline, Task task) override;
  bool cancel(TimerId id) override;

  /// The io_context for OS objects (descriptors, sockets, signal sets).
  [[nodiscard]] boost::asio::io_context& context() { return context_; }

  /// Runs handlers on the calling thread until stop().
  void run();
  /// For tests: runs handlers until `done()` returns true (checked after
  /// every handler) or `timeout` of wall time passes, then returns `done()`.
  /// Waits on events, never polls in a busy loop. Returns early (with
  /// `done()`) if stop() is called meanwhile.
  bool runUntil(const std::function<bool()>& done, Duration timeout);
  /// Makes run() / runUntil() return after the handler in progress. Safe
  /// from any thread and from signal handlers run by Asio.
  void stop();
  /// Runs `task` on the runner thread as soon as possible. The only call
  /// that is safe from another thread.
  void postFromAnyThread(Task task);

  /// Scheduled tasks run so far, and tasks waiting.
  [[nodiscard]] std::uint64_t tasksRun() const { return tasksRun_; }
  [[nodiscard]] std::size_t pending() const { return queue_.size(); }

 private:
  void armTimer();
  void runDue();

  boost::asio::io_context context_{1};
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  boost::asio::steady_timer timer_;
  TaskQueue queue_;
  std::uint64_t tasksRun_ = 0;
  std::optional<Instant> armedFor_;  ///< deadline the timer waits for, if any
  bool inRunDue_ = false;
};

}  // namespace director::io
