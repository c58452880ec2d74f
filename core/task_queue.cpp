// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements task_queue.hpp: The ordered task queue behind both executors.
#include "core/task_queue.hpp"

#include <utility>

namespace director {

TimerId TaskQueue::push(Instant deadline, Task task) {
  const Key key{deadline, nextSequence_++};
  queue_.emplace(key, std::move(task));
  byId_.emplace(key.sequence, key);
  return TimerId{key.sequence};
}

bool TaskQueue::cancel(TimerId id) {
  const auto found = byId_.find(id.value);
  if (found == byId_.end()) return false;
  queue_.erase(found->second);
  byId_.erase(found);
  return true;
}

std::optional<Instant> TaskQueue::nextDeadline() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.begin()->first.deadline;
}

TaskQueue::Entry TaskQueue::popFront() {
  auto first = queue_.begin();
  Entry entry{first->first.deadline, first->first.sequence, std::move(first->second)};
  queue_.erase(first);
  byId_.erase(entry.sequence);
  return entry;
}

void TaskQueue::clear() {
  std::map<Key, Task> tasks;
  tasks.swap(queue_);
  byId_.clear();
  tasks.clear();
}

}  // namespace director
