// SPDX-License-Identifier: MIT
/// @file
/// @brief FaultSchedule: faults fired at their instants (fault_schedule.hpp).
#include "core/device/fault_schedule.hpp"

namespace director::device {

void FaultSchedule::add(const Fault& fault, Instant origin) {
  auto timer = std::make_unique<Timer>(executor_);
  timer->armAt(origin + fault.at, [this, fault] {
    const Status s = apply_(fault);
    ++count_;
    if (!s && status_) status_ = s;
    if (fired_) fired_(fault, s);
  });
  timers_.push_back(std::move(timer));
}

}  // namespace director::device
