// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements executor.hpp: Clock and Executor.
#include "core/executor.hpp"

#include <cmath>

namespace director {

void Timer::armAt(Instant deadline, Task task) {
  cancel();
  deadline_ = deadline;
  task_ = std::move(task);
  // The id is cleared and the task moved out before it runs, so the task
  // may re-arm (or destroy) this timer.
  id_ = executor_->scheduleAt(deadline, [this] {
    id_ = {};
    Task run = std::move(task_);
    run();
  });
}

void Timer::cancel() {
  if (id_.valid()) {
    executor_->cancel(id_);
    id_ = {};
  }
  task_.reset();
}

void PeriodicTimer::start(Instant first, std::int64_t periodNumeratorNs,
                          std::int64_t periodDenominator, Handler handler) {
  timer_.cancel();
  handler_ = std::move(handler);
  first_ = first;
  numerator_ = periodNumeratorNs;
  denominator_ = periodDenominator > 0 ? periodDenominator : 1;
  next_ = 0;
  late_ = 0;
  arm();
}

void PeriodicTimer::startHz(Instant first, double hz, Handler handler) {
  // Represent the period as 1e9 * 1000 / round(hz * 1000) ns: exact for
  // every rate with at most three decimals (59.94 Hz, 85 Hz, 103.3 Hz).
  const auto milliHz = static_cast<std::int64_t>(std::llround(hz * 1000.0));
  start(first, 1'000'000'000'000LL, milliHz > 0 ? milliHz : 1, std::move(handler));
}

void PeriodicTimer::arm() {
  const std::int64_t k = next_;
  const Instant scheduled = tickInstant(k);
  timer_.armAt(scheduled, [this, k, scheduled]() {
    next_ = k + 1;
    if (timer_.executor().now() - scheduled > tickInstant(1) - tickInstant(0)) ++late_;
    // Arm the next tick before the handler so a handler may call stop().
    arm();
    handler_(k, scheduled);
  });
}

}  // namespace director
