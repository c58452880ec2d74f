// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements scheduler.hpp: The discrete-event scheduler that runs virtual time.
#include "core/scheduler.hpp"

#include <utility>

namespace director {

TimerId VirtualScheduler::scheduleAt(Instant deadline, Task task) {
  // A deadline in the past means "as soon as possible": clamp it to now so
  // it keeps FIFO order with other immediate tasks.
  if (deadline < now()) deadline = now();
  return queue_.push(deadline, std::move(task));
}

bool VirtualScheduler::cancel(TimerId id) { return queue_.cancel(id); }

bool VirtualScheduler::runNext() {
  if (queue_.empty()) return false;
  TaskQueue::Entry entry = queue_.popFront();
  clock_.advanceTo(entry.deadline);
  ++tasksRun_;
  entry.task();
  return true;
}

std::size_t VirtualScheduler::runUntil(Instant until) {
  std::size_t ran = 0;
  while (!queue_.empty() && queue_.frontDeadline() <= until) {
    runNext();
    ++ran;
  }
  clock_.advanceTo(until);
  return ran;
}

std::size_t VirtualScheduler::runUntilIdle(std::size_t limit) {
  std::size_t ran = 0;
  while (ran < limit && runNext()) ++ran;
  return ran;
}

}  // namespace director
