// SPDX-License-Identifier: MIT
/// @file
/// @brief The indexed binary heap of task_queue.hpp.
#include "core/task_queue.hpp"

#include <utility>

namespace director {
namespace {

// A TimerId is the slot (plus one, so that zero is never valid) and the
// slot's generation when the task was pushed.
TimerId makeId(std::uint32_t slot, std::uint32_t generation) {
  return TimerId{(static_cast<std::uint64_t>(generation) << 32) | (slot + 1ULL)};
}

}  // namespace

TimerId TaskQueue::push(Instant deadline, Task task) {
  std::uint32_t slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[slot];
  s.task = std::move(task);
  s.used = true;
  heap_.push_back(Node{deadline, nextSequence_++, slot});
  slots_[slot].heapIndex = static_cast<std::uint32_t>(heap_.size() - 1);
  siftUp(heap_.size() - 1);
  return makeId(slot, s.generation);
}

bool TaskQueue::cancel(TimerId id) {
  if (!id.valid()) return false;
  const std::uint64_t low = id.value & 0xFFFFFFFFULL;
  if (low == 0 || low > slots_.size()) return false;
  const auto slot = static_cast<std::uint32_t>(low - 1);
  const Slot& s = slots_[slot];
  if (!s.used || s.generation != static_cast<std::uint32_t>(id.value >> 32)) return false;
  Task dropped = removeAt(s.heapIndex);
  return true;  // `dropped` is destroyed here, after the queue is consistent again
}

std::optional<Instant> TaskQueue::nextDeadline() const {
  if (heap_.empty()) return std::nullopt;
  return heap_.front().deadline;
}

TaskQueue::Entry TaskQueue::popFront() {
  const Node front = heap_.front();
  return Entry{front.deadline, front.sequence, removeAt(0)};
}

Task TaskQueue::removeAt(std::size_t i) {
  const std::uint32_t slot = heap_[i].slot;
  const Node last = heap_.back();
  heap_.pop_back();
  if (i < heap_.size()) {
    place(i, last);
    if (i > 0 && before(last, heap_[(i - 1) / 2])) {
      siftUp(i);
    } else {
      siftDown(i);
    }
  }
  Slot& s = slots_[slot];
  Task task = std::move(s.task);
  s.used = false;
  ++s.generation;
  free_.push_back(slot);
  return task;
}

void TaskQueue::siftUp(std::size_t i) {
  const Node n = heap_[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (!before(n, heap_[parent])) break;
    place(i, heap_[parent]);
    i = parent;
  }
  place(i, n);
}

void TaskQueue::siftDown(std::size_t i) {
  const Node n = heap_[i];
  const std::size_t size = heap_.size();
  for (;;) {
    std::size_t child = 2 * i + 1;
    if (child >= size) break;
    if (child + 1 < size && before(heap_[child + 1], heap_[child])) ++child;
    if (!before(heap_[child], n)) break;
    place(i, heap_[child]);
    i = child;
  }
  place(i, n);
}

void TaskQueue::clear() {
  // Move every task out first: their destructors may cancel (other) ids,
  // which must then find nothing pending.
  std::vector<Task> tasks;
  tasks.reserve(heap_.size());
  for (const Node& n : heap_) {
    Slot& s = slots_[n.slot];
    tasks.push_back(std::move(s.task));
    s.used = false;
    ++s.generation;
    free_.push_back(n.slot);
  }
  heap_.clear();
  tasks.clear();
}

}  // namespace director
