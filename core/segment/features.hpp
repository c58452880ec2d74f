// SPDX-License-Identifier: MIT
/// @file
/// @brief Chapter 5.4's featural analysis of a segmented example: the
///        period of a periodic gesture by autocorrelation, its frequency
///        and amplitude, so a motor program's parameters (and its period)
///        can be taken from the director's example.
///
/// Thesis 5.4: "if the command was 'bounce' the amplitude and frequency of
/// the director's up and down gesture could be extracted, normalized and
/// used as the displacement and frequency parameters to the bounce motor
/// program. Alternatively, the motor program's period could be scaled to
/// match that of the director's example by extracting its period (using
/// autocorrelation)." The normalisation onto each motor program is the
/// controller's (docs/director.md § How each parameter is derived).
#pragma once

#include <cstddef>
#include <span>

namespace director::segment {

struct PeriodicFeatures {
  bool periodic = false;     ///< an autocorrelation peak of at least minStrength was found
  double periodSeconds = 0;  ///< the lag of that peak (sub-sample, parabolic)
  double frequencyHz = 0;    ///< 1 / periodSeconds
  /// Half the peak-to-peak swing of one cycle, in the series' unit: the
  /// median over the whole cycles of the amplitude of a sinusoid at the
  /// found frequency fitted to that cycle (robust to noise and to the rest
  /// at either end of a segment). For rest + A·(1 − cos 2πft) it is A.
  double amplitude = 0;
  double mean = 0;       ///< mean of the series
  double strength = 0;   ///< the normalised autocorrelation at the period (≤ 1)
  std::size_t cycles = 0;  ///< whole cycles in the series
};

struct FeatureLimits {
  double minPeriodSeconds = 0.1;  ///< 10 Hz: nothing a director's hand does faster
  double maxPeriodSeconds = 4.0;  ///< at most half the series is searched too
  double minStrength = 0.3;       ///< autocorrelation a periodic example reaches
};

/// Features of `samples` taken at `rateHz` (uniform; Segment::uniform).
/// Not periodic (periodic = false, period 0) when the series is shorter
/// than two minimal periods or no autocorrelation peak reaches minStrength;
/// amplitude is then half the series' range.
[[nodiscard]] PeriodicFeatures periodicFeatures(std::span<const double> samples, double rateHz,
                                                const FeatureLimits& limits = {});

}  // namespace director::segment
