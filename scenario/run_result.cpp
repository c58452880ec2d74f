// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements run_result.hpp: Everything a bench run measured and decided, as plain data.
#include "scenario/run_result.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace director::scenario {

namespace {

// The nearest rank of the p-th percentile among n values, 1-based: the
// smallest value with at least p % of the values at or below it.
std::size_t nearestRank(double p, std::size_t n) {
  const double rank = std::ceil(p / 100.0 * static_cast<double>(n));
  return static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(n)));
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  // A selection, not a sort: O(n), and a report asks for a handful.
  const auto k = values.begin() + static_cast<std::ptrdiff_t>(nearestRank(p, values.size()) - 1);
  std::nth_element(values.begin(), k, values.end());
  return *k;
}

Distribution distributionOf(std::vector<double> values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  // Select the ranks from the highest down, each within what is left below
  // the previous one: p99 and p90 cost little once p100 and p99 are placed.
  auto end = values.end();
  const auto max = std::max_element(values.begin(), end);
  d.max = *max;
  for (auto [p, out] : {std::pair{99.0, &d.p99}, std::pair{90.0, &d.p90}, std::pair{50.0, &d.p50}}) {
    const auto k = values.begin() + static_cast<std::ptrdiff_t>(nearestRank(p, values.size()) - 1);
    std::nth_element(values.begin(), k, end);
    *out = *k;
    end = k + 1;
  }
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
