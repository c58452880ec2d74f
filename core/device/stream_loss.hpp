// SPDX-License-Identifier: MIT
/// @file
/// @brief Records lost from a periodic stream, estimated from arrival
///        times alone: the one loss-by-time estimate of every driver.
///
/// Stream records sit on the device's measurement grid; arrivals are late
/// by a latency that varies (a pty delivers in bursts, a loaded host reads
/// late). The least-delayed arrival fixes the grid's phase, the latest
/// arrival's grid index says how many records there should have been, and
/// the shortfall is what was lost. A late latest arrival would inflate the
/// estimate; the smallest shortfall of the last eight records is what is
/// reported (a loss shows eight records later). Segments restart every
/// kSegmentRecords records so that a device whose clock runs slightly off
/// its nominal rate does not drift into the count, and at deliberate
/// pauses, which are not losses.
#pragma once

#include <array>
#include <cstdint>

#include "core/time.hpp"

namespace director::device {

class StreamLossMeter {
 public:
  static constexpr std::uint64_t kSegmentRecords = 1000;

  /// The record period; zero (the default) counts nothing. A new period
  /// closes the current segment.
  void setPeriod(Duration period);
  [[nodiscard]] Duration period() const { return period_; }

  /// One record whose first byte arrived at `firstByte`.
  void record(Instant firstByte);
  /// A deliberate pause (or a change of rate): what the segment confirmed
  /// is kept, the grid starts again with the next record.
  void pause();
  /// Records known lost another way (an unanswered poll).
  void addLost(std::uint64_t n) { before_ += n; }

  /// Records lost so far (confirmed).
  [[nodiscard]] std::uint64_t lost() const { return before_ + segment_.live; }

 private:
  struct Segment {
    bool active = false;
    Instant phase{};                        ///< min over records j of (first byte - j * period)
    std::uint64_t n = 0;                    ///< records in the segment
    std::uint64_t live = 0;                 ///< records missed in the segment so far (confirmed)
    std::array<std::uint64_t, 8> recent{};  ///< shortfall at the last records (a ring)
  };
  Duration period_{};
  Segment segment_;
  std::uint64_t before_ = 0;  ///< closed segments and addLost()
};

}  // namespace director::device
