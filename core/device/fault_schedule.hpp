// SPDX-License-Identifier: MIT
/// @file
/// @brief Faults fired at their instants: what `director emulate --fault`
///        and the scenario runner both use to call an emulator's inject().
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "core/device/faults.hpp"
#include "core/executor.hpp"

namespace director::device {

class FaultSchedule {
 public:
  using Apply = std::function<Status(const Fault&)>;
  /// Called with each fault as it fires and what inject() said.
  using Fired = std::function<void(const Fault&, const Status&)>;

  FaultSchedule(Executor& executor, Apply apply) : executor_(executor), apply_(std::move(apply)) {}
  void onFired(Fired fired) { fired_ = std::move(fired); }

  /// Fires `fault` at origin + fault.at. Destroying the schedule cancels
  /// what has not fired.
  void add(const Fault& fault, Instant origin);

  [[nodiscard]] std::size_t fired() const { return count_; }
  /// The first refusal from inject(), if any.
  [[nodiscard]] const Status& status() const { return status_; }

 private:
  Executor& executor_;
  Apply apply_;
  Fired fired_;
  std::vector<std::unique_ptr<Timer>> timers_;
  std::size_t count_ = 0;
  Status status_;
};

}  // namespace director::device
