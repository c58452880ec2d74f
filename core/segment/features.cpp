// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements features.hpp: Chapter 5.4's featural analysis of a segmented example.
#include "core/segment/features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace director::segment {

PeriodicFeatures periodicFeatures(std::span<const double> x, double rateHz,
                                  const FeatureLimits& limits) {
  PeriodicFeatures out;
  const std::size_t n = x.size();
  if (n == 0 || rateHz <= 0.0) return out;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  out.mean = mean;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  out.amplitude = (*hi - *lo) / 2.0;

  const auto minLag = std::max<std::size_t>(2, static_cast<std::size_t>(
                                                   std::floor(limits.minPeriodSeconds * rateHz)));
  const std::size_t maxLag = std::min(
      n / 2, static_cast<std::size_t>(std::ceil(limits.maxPeriodSeconds * rateHz)) + 1);
  if (maxLag <= minLag + 1) return out;

  // Normalised autocorrelation of the mean-removed series, each lag by its
  // own overlap (so a peak is not biased toward short lags).
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = x[i] - mean;
  double r0 = 0.0;
  for (double v : d) r0 += v * v;
  r0 /= static_cast<double>(n);
  if (r0 <= 0.0) return out;
  std::vector<double> r(maxLag + 1, 0.0);
  for (std::size_t k = 0; k <= maxLag; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) s += d[i] * d[i + k];
    r[k] = s / static_cast<double>(n - k) / r0;
  }
  // The period: the highest peak after the correlation first goes
  // negative (a periodic signal decorrelates within half a period), taken
  // among the first peaks so a multiple of the period is not chosen: a
  // later peak replaces an earlier one only when clearly higher.
  std::size_t k = 1;
  while (k < maxLag && r[k] > 0.0) ++k;
  std::size_t best = 0;
  for (std::size_t j = std::max(k, minLag); j < maxLag; ++j) {
    if (r[j] >= r[j - 1] && r[j] >= r[j + 1] && r[j] >= limits.minStrength) {
      if (best == 0 || r[j] > r[best] + 0.1) best = j;
      if (best != 0 && j > 2 * best) break;
    }
  }
  if (best == 0) return out;
  // Parabolic interpolation of the peak for a sub-sample lag.
  const double a = r[best - 1], b = r[best], c = r[best + 1];
  const double den = a - 2.0 * b + c;
  const double shift = den != 0.0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0;
  const double lag = static_cast<double>(best) + shift;
  out.periodic = true;
  out.strength = b;
  out.periodSeconds = lag / rateHz;
  out.frequencyHz = 1.0 / out.periodSeconds;

  // Amplitude: a sinusoid at the found frequency fitted to each whole
  // cycle (least squares over exactly one period: a = 2/N Σ x cos, b = 2/N
  // Σ x sin); the median over the cycles.
  const double w = 2.0 * std::numbers::pi / lag;
  const auto cycleLen = static_cast<std::size_t>(std::llround(lag));
  std::vector<double> amplitudes;
  for (std::size_t start = 0; start + cycleLen <= n; start += cycleLen) {
    double sc = 0.0, ss = 0.0;
    for (std::size_t i = 0; i < cycleLen; ++i) {
      const double v = d[start + i];
      const double ph = w * static_cast<double>(i);
      sc += v * std::cos(ph);
      ss += v * std::sin(ph);
    }
    const double scale = 2.0 / static_cast<double>(cycleLen);
    amplitudes.push_back(std::hypot(sc * scale, ss * scale));
  }
  out.cycles = amplitudes.size();
  if (!amplitudes.empty()) {
    // The median after dropping the lowest third: cycles of rest before or
    // after the gesture inside a segment would pull a plain median down.
    std::sort(amplitudes.begin(), amplitudes.end());
    const std::size_t lower = amplitudes.size() / 3;
    const auto m = amplitudes.begin() + static_cast<std::ptrdiff_t>((lower + amplitudes.size()) / 2);
    out.amplitude = *m;
  }
  return out;
}

}  // namespace director::segment
