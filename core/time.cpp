// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements time.hpp: The one time type of Director.
#include "core/time.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace director {

std::string formatInstant(Instant t) {
  const std::int64_t ns = t.time_since_epoch().count();
  const std::int64_t magnitude = ns < 0 ? -ns : ns;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%s%lld.%09lld", ns < 0 ? "-" : "",
                static_cast<long long>(magnitude / 1'000'000'000),
                static_cast<long long>(magnitude % 1'000'000'000));
  return buffer;
}

std::string formatDuration(Duration d) {
  const double ns = static_cast<double>(d.count());
  const double magnitude = std::fabs(ns);
  char buffer[40];
  if (magnitude >= 1e9) {
    std::snprintf(buffer, sizeof buffer, "%.3f s", ns * 1e-9);
  } else if (magnitude >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%.3f ms", ns * 1e-6);
  } else if (magnitude >= 1e3) {
    std::snprintf(buffer, sizeof buffer, "%.3f us", ns * 1e-3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lld ns", static_cast<long long>(d.count()));
  }
  return buffer;
}

}  // namespace director
