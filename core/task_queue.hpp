// SPDX-License-Identifier: MIT
/// @file
/// @brief The ordered task queue behind both executors: tasks sorted by
///        (deadline, scheduling order), cancellable by id.
///
/// VirtualScheduler (virtual time) and io::RealtimeRunner (wall clock) both
/// keep their pending tasks here, so "ties run in scheduling order" is one
/// piece of code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>

#include "core/executor.hpp"

namespace director {

class TaskQueue {
 public:
  struct Entry {
    Instant deadline{};
    std::uint64_t sequence = 0;  ///< scheduling order; also the TimerId value
    Task task;
  };

  /// Adds a task; the caller decides how to treat deadlines in the past.
  TimerId push(Instant deadline, Task task);
  /// Removes a pending task; false if it is not pending.
  bool cancel(TimerId id);

  [[nodiscard]] bool empty() const { return queue_.empty(); }
  [[nodiscard]] std::size_t size() const { return queue_.size(); }
  /// The earliest entry's deadline and sequence (precondition: !empty()).
  [[nodiscard]] Instant frontDeadline() const { return queue_.begin()->first.deadline; }
  [[nodiscard]] std::uint64_t frontSequence() const { return queue_.begin()->first.sequence; }
  [[nodiscard]] std::optional<Instant> nextDeadline() const;
  /// The sequence the next push will get (tasks pushed from now on compare
  /// greater or equal).
  [[nodiscard]] std::uint64_t nextSequence() const { return nextSequence_; }

  /// Removes and returns the earliest task (precondition: !empty()).
  Entry popFront();
  /// Drops every task (their captured state is destroyed here).
  void clear();

 private:
  struct Key {
    Instant deadline;
    std::uint64_t sequence;
    friend bool operator<(const Key& a, const Key& b) {
      return a.deadline != b.deadline ? a.deadline < b.deadline : a.sequence < b.sequence;
    }
  };

  std::map<Key, Task> queue_;
  std::unordered_map<std::uint64_t, Key> byId_;
  std::uint64_t nextSequence_ = 1;
};

}  // namespace director
