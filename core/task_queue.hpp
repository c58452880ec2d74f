// SPDX-License-Identifier: MIT
/// @file
/// @brief The ordered task queue behind both executors: tasks sorted by
///        (deadline, scheduling order), cancellable by id.
///
/// VirtualScheduler (virtual time) and io::RealtimeRunner (wall clock) both
/// keep their pending tasks here, so "ties run in scheduling order" is one
/// piece of code.
///
/// It allocates nothing once warm: tasks live in a pool of slots that is
/// reused (a Task keeps small callables in place, core/task.hpp), and the
/// order is a binary heap of (deadline, sequence, slot) over a vector, each
/// slot knowing its place in the heap so that cancel() removes it at once
/// (no dead entries left to skip). push, cancel and popFront are O(log n).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/executor.hpp"

namespace director {

class TaskQueue {
 public:
  struct Entry {
    Instant deadline{};
    std::uint64_t sequence = 0;  ///< scheduling order
    Task task;
  };

  TaskQueue() = default;
  TaskQueue(const TaskQueue&) = delete;
  TaskQueue& operator=(const TaskQueue&) = delete;
  ~TaskQueue() { clear(); }

  /// Adds a task; the caller decides how to treat deadlines in the past.
  TimerId push(Instant deadline, Task task);
  /// Removes a pending task (destroying it); false if it is not pending.
  bool cancel(TimerId id);

  [[nodiscard]] bool empty() const { return heap_.empty(); }
  [[nodiscard]] std::size_t size() const { return heap_.size(); }
  /// The earliest entry's deadline and sequence (precondition: !empty()).
  [[nodiscard]] Instant frontDeadline() const { return heap_.front().deadline; }
  [[nodiscard]] std::uint64_t frontSequence() const { return heap_.front().sequence; }
  [[nodiscard]] std::optional<Instant> nextDeadline() const;
  /// The sequence the next push will get (tasks pushed from now on compare
  /// greater or equal).
  [[nodiscard]] std::uint64_t nextSequence() const { return nextSequence_; }

  /// Removes and returns the earliest task (precondition: !empty()).
  Entry popFront();
  /// Drops every task (their captured state is destroyed here; a task
  /// whose destructor cancels another finds the queue already empty).
  void clear();

 private:
  struct Node {
    Instant deadline;
    std::uint64_t sequence;
    std::uint32_t slot;
  };
  struct Slot {
    Task task;
    std::uint32_t heapIndex = 0;
    std::uint32_t generation = 0;  ///< bumped when the slot is freed: old ids stop matching
    bool used = false;
  };

  static bool before(const Node& a, const Node& b) {
    return a.deadline != b.deadline ? a.deadline < b.deadline : a.sequence < b.sequence;
  }
  void place(std::size_t i, const Node& n) {
    heap_[i] = n;
    slots_[n.slot].heapIndex = static_cast<std::uint32_t>(i);
  }
  void siftUp(std::size_t i);
  void siftDown(std::size_t i);
  /// Takes node i out of the heap and frees its slot; returns its task.
  Task removeAt(std::size_t i);

  std::vector<Node> heap_;
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_;
  std::uint64_t nextSequence_ = 1;
};

}  // namespace director
