// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements runner.hpp: RealtimeRunner.
#include "io/runner.hpp"

#include <utility>

namespace director::io {

Instant toInstant(std::chrono::steady_clock::time_point t) {
  return Instant{std::chrono::duration_cast<Duration>(t.time_since_epoch())};
}

std::chrono::steady_clock::time_point toSteady(Instant t) {
  return std::chrono::steady_clock::time_point{
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(t.time_since_epoch())};
}

Instant monotonicNow() {
  return toInstant(std::chrono::steady_clock::now());
}

RealtimeRunner::RealtimeRunner()
    : work_(boost::asio::make_work_guard(context_)), timer_(context_) {}

RealtimeRunner::~RealtimeRunner() {
  // Tasks may own objects whose destructors cancel timers on this runner;
  // drop them while the runner is still whole.
  queue_.clear();
}

Instant RealtimeRunner::now() const {
  return monotonicNow();
}

TimerId RealtimeRunner::scheduleAt(Instant deadline, Task task) {
  // As in VirtualScheduler, a deadline in the past means "as soon as
  // possible" and keeps FIFO order with other immediate tasks.
  const Instant current = now();
  if (deadline < current) deadline = current;
  const TimerId id = queue_.push(deadline, std::move(task));
  if (!inRunDue_ && (!armedFor_ || deadline < *armedFor_)) armTimer();
  return id;
}

bool RealtimeRunner::cancel(TimerId id) {
  if (!queue_.cancel(id)) return false;
  // The timer may stay armed for a deadline nobody waits for any more; it
  // then finds nothing due and re-arms for the next one.
  return true;
}

void RealtimeRunner::armTimer() {
  if (queue_.empty()) {
    armedFor_.reset();
    timer_.cancel();
    return;
  }
  const Instant deadline = queue_.frontDeadline();
  armedFor_ = deadline;
  // expires_at() cancels a pending wait; its handler sees operation_aborted.
  timer_.expires_at(toSteady(deadline));
  timer_.async_wait([this](const boost::system::error_code& error) {
    if (error == boost::asio::error::operation_aborted) return;
    armedFor_.reset();
    runDue();
  });
}

void RealtimeRunner::runDue() {
  // Runs the tasks due now that were scheduled before this batch began.
  // Tasks they schedule for "now" run in the next batch, after Asio has had
  // a chance to dispatch I/O completions, so a task that re-posts itself
  // cannot starve the links.
  inRunDue_ = true;
  const Instant batchTime = now();
  const std::uint64_t batchEnd = queue_.nextSequence();
  while (!queue_.empty()) {
    // Tasks scheduled meanwhile have deadlines >= batchTime (scheduleAt
    // clamps to now()), so they sort after every older task due by then.
    if (queue_.frontDeadline() > batchTime || queue_.frontSequence() >= batchEnd) break;
    TaskQueue::Entry entry = queue_.popFront();
    ++tasksRun_;
    entry.task();
  }
  inRunDue_ = false;
  armTimer();
}

void RealtimeRunner::run() {
  if (context_.stopped()) context_.restart();
  context_.run();
}

bool RealtimeRunner::runUntil(const std::function<bool()>& done, Duration timeout) {
  if (done()) return true;
  if (context_.stopped()) context_.restart();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) break;
    // The work guard keeps run_one_until() blocking until a handler is
    // ready or the deadline passes; it returns 0 only then or on stop().
    if (context_.run_one_until(deadline) == 0) break;
  }
  return done();
}

void RealtimeRunner::stop() {
  context_.stop();
}

void RealtimeRunner::postFromAnyThread(Task task) {
  boost::asio::post(context_, std::move(task));
}

}  // namespace director::io
