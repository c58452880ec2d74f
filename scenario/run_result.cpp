// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements run_result.hpp: Everything a bench run measured and decided, as plain data.
#include "scenario/run_result.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace director::scenario {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  // Nearest rank: the smallest value with at least p % of the values at or below it.
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const auto i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size())));
  return values[i - 1];
}

Distribution distributionOf(std::vector<double> values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  d.p50 = percentile(values, 50.0);
  d.p90 = percentile(values, 90.0);
  d.p99 = percentile(values, 99.0);
  d.max = values.back();
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return d;
}

bool RunResult::passed() const { return failures() == 0; }

std::size_t RunResult::failures() const {
  return static_cast<std::size_t>(std::count_if(
      checks.begin(), checks.end(), [](const CheckResult& c) { return !c.pass && !c.skipped; }));
}

const DeviceFigures* RunResult::device(const std::string& name) const {
  for (const auto& d : devices)
    if (d.name == name) return &d;
  return nullptr;
}

}  // namespace director::scenario
