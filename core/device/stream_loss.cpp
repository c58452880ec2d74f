// SPDX-License-Identifier: MIT
/// @file
/// @brief StreamLossMeter: the arrival-grid loss estimate (stream_loss.hpp).
#include "core/device/stream_loss.hpp"

#include <algorithm>
#include <cmath>

namespace director::device {

void StreamLossMeter::setPeriod(Duration period) {
  if (period == period_) return;
  pause();
  period_ = period;
}

void StreamLossMeter::record(Instant firstByte) {
  const std::int64_t period = period_.count();
  Segment& s = segment_;
  if (period <= 0) return;
  if (!s.active) {
    s = {true, firstByte, 1, 0, {}};
    return;
  }
  const auto j = static_cast<std::int64_t>(s.n++);
  s.phase = std::min(s.phase, firstByte - Duration{j * period});
  const auto index = std::llround(static_cast<double>((firstByte - s.phase).count()) /
                                  static_cast<double>(period));
  // Lateness only ever adds to the shortfall, so the loss is at most the
  // smallest shortfall of the last few records: a late record inflates
  // nothing, a real loss is confirmed once as many records have come.
  s.recent[static_cast<std::size_t>(j) % s.recent.size()] =
      index > j ? static_cast<std::uint64_t>(index - j) : 0;
  if (s.n > s.recent.size()) s.live = *std::min_element(s.recent.begin(), s.recent.end());
  // Restart only at a quiet moment (no loss waiting to be confirmed).
  const bool settled =
      std::all_of(s.recent.begin(), s.recent.end(), [&](std::uint64_t v) { return v == s.live; });
  if (s.n >= kSegmentRecords && settled) {
    before_ += s.live;
    s = {true, firstByte, 1, 0, {}};
  }
}

void StreamLossMeter::pause() {
  before_ += segment_.live;
  segment_ = {};
}

}  // namespace director::device
