// SPDX-License-Identifier: MIT
/// @file
/// @brief The one time type of Director: integer nanoseconds on a steady
///        timeline.
///
/// Every instant in the system is an `Instant`: nanoseconds since the epoch
/// of a steady (monotonic) timeline. In virtual time the epoch is the start
/// of the run; in real time it is the epoch of CLOCK_MONOTONIC, so instants
/// taken by different processes on one machine are comparable. Nothing in
/// core/, drivers/ or emulators/ reads a clock: instants are handed in.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace director {

using Duration = std::chrono::nanoseconds;

/// 128-bit integer for exact products of instants and rates (a GCC/Clang
/// extension; `__extension__` keeps -Wpedantic quiet).
__extension__ typedef __int128 Int128;

/// Tag type for `Instant`. It deliberately has no `now()`: the only ways to
/// learn the time are `Executor::now()` and the instants passed to handlers.
struct Timeline {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = Duration;
  using time_point = std::chrono::time_point<Timeline, Duration>;
  static constexpr bool is_steady = true;
};

using Instant = Timeline::time_point;

/// Nanoseconds in a second, the unit of Duration and Instant.
inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
/// The start of a virtual run.
inline constexpr Instant kTimeZero{};

using namespace std::chrono_literals;

/// Seconds as a double, for reports and for maths on rates.
[[nodiscard]] constexpr double toSeconds(Duration d) {
  return static_cast<double>(d.count()) * 1e-9;
}
[[nodiscard]] constexpr double toSeconds(Instant t) {
  return toSeconds(t.time_since_epoch());
}

/// A duration of `seconds`, rounded to the nearest nanosecond.
[[nodiscard]] constexpr Duration fromSeconds(double seconds) {
  const double ns = seconds * 1e9;
  return Duration{static_cast<std::int64_t>(ns < 0 ? ns - 0.5 : ns + 0.5)};
}

/// The instant `n` whole periods after `start`, computed without
/// accumulating rounding error: `start + n * period`, where `period` is
/// given as a rational `numerator / denominator` seconds. Periodic work
/// uses this so that 100 Hz for an hour is exactly 360 000 ticks.
[[nodiscard]] constexpr Instant nthTick(Instant start, std::int64_t n,
                                        std::int64_t periodNumeratorNs,
                                        std::int64_t periodDenominator = 1) {
  // n * num / den with the division last; 128 bits keep n * num exact.
  const Int128 offset = static_cast<Int128>(n) * periodNumeratorNs / periodDenominator;
  return start + Duration{static_cast<std::int64_t>(offset)};
}

/// "12.345678901" (seconds with nanosecond digits), for logs and captures.
[[nodiscard]] std::string formatInstant(Instant t);
/// "1.5 ms", "250 us", "3.2 s": a human-readable duration.
[[nodiscard]] std::string formatDuration(Duration d);

}  // namespace director
