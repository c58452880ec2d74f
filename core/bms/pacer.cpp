// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements pacer.hpp: The stream scheduling rule (protocol § 7.1).
#include "core/bms/pacer.hpp"

#include <algorithm>

namespace director::bms {
namespace {
// The period of rate r mHz is 1e12 / r ns, kept as that fraction (nthTick).
constexpr std::int64_t kPeriodNumerator = 1'000'000'000'000;
}  // namespace

void StreamPacer::start(std::uint32_t rateMilliHz, double modelRateHz) {
  rateMilliHz_ = std::max<std::uint32_t>(rateMilliHz, 1);
  period_ = Duration{kPeriodNumerator / rateMilliHz_};
  // § 7.1: a client at least as fast as the model wants every update, and
  // may run up to one model period ahead of its schedule, so updates that
  // come close together (devices updating on sample) all go out
  // (tau = max(P, F)); a slower one chooses among updates F apart
  // (tau = F / 2); with no model rate, tau = P / 4.
  if (modelRateHz > 0) {
    const Duration model = fromSeconds(1.0 / modelRateHz);
    tolerance_ = period_ <= model ? std::max(period_, model) : model / 2;
  } else {
    tolerance_ = period_ / 4;
  }
  started_ = false;
  ticks_ = 0;
}

std::optional<Instant> StreamPacer::due() const {
  if (!started_) return std::nullopt;
  return nthTick(anchor_, ticks_, kPeriodNumerator, rateMilliHz_);
}

bool StreamPacer::admit(Instant t) {
  if (!started_) {  // rule 1: the first update of a schedule
    started_ = true;
    anchor_ = t;
    ticks_ = 1;
    return true;
  }
  const Instant due = nthTick(anchor_, ticks_, kPeriodNumerator, rateMilliHz_);
  if (t < due - tolerance_) return false;  // rule 3
  if (t >= due + period_) {                // rule 2, a whole period behind: re-anchor
    anchor_ = t;
    ticks_ = 1;
  } else {
    ++ticks_;
  }
  return true;
}

}  // namespace director::bms
