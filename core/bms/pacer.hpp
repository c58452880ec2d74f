// SPDX-License-Identifier: MIT
/// @file
/// @brief The stream scheduling rule (protocol § 7.1): which fresh model
///        updates a stream client at rate R receives.
///
/// A record is sent the moment an update is published if the update falls
/// in the client's period, so no record waits for a timer. The due instant
/// advances by exact periods (nthTick), so the long-run rate is exactly R;
/// a tolerance keeps the choice steady under jitter; a client that fell a
/// whole period behind is re-anchored, so a pause in the model is not
/// followed by a burst.
#pragma once

#include <cstdint>
#include <optional>

#include "core/time.hpp"

namespace director::bms {

class StreamPacer {
 public:
  /// Starts a new schedule: `rateMilliHz` > 0; `modelRateHz` is the model's
  /// nominal update rate (0 if unknown). The next update is admitted.
  void start(std::uint32_t rateMilliHz, double modelRateHz);
  /// Decides for the update with model instant `t` (non-decreasing): true
  /// if it is to be sent now (and the schedule advances).
  bool admit(Instant t);

  [[nodiscard]] Duration tolerance() const { return tolerance_; }
  /// The instant the next record is due (nullopt before the first).
  [[nodiscard]] std::optional<Instant> due() const;

 private:
  std::uint32_t rateMilliHz_ = 0;
  Duration tolerance_{};
  Duration period_{};  ///< rounded, only for comparisons
  bool started_ = false;
  Instant anchor_{};
  std::int64_t ticks_ = 0;  ///< due = anchor + ticks periods
};

}  // namespace director::bms
