// SPDX-License-Identifier: MIT
/// @file
/// @brief Synthetic body-frame streams with known gestures: the thesis's
///        flaps (arms, wrists, fingers), an elbow swing and idle with
///        noise, for the segmenter's and director's tests and benchmarks.
///
/// A stand-in for recorded data with ground truth: each gesture moves its
/// pair's angle(s) as rest + A·(1 − cos 2πf(t − t0)) over [t0, t0 + L),
/// so it starts and ends at rest with zero velocity; every angle carries
/// Gaussian jitter; the shoulders breathe. Positions of the arm points
/// follow the angles through a planar arm (upper arm 30 cm, forearm 27 cm,
/// hand 18 cm) so the position attention model has landmarks to read.
#pragma once

#include <cstdint>
#include <vector>

#include "core/body/skeleton.hpp"
#include "core/segment/attention.hpp"
#include "core/time.hpp"

namespace director::segment {

struct SyntheticGesture {
  JointPair pair = JointPair::Shoulder;
  Instant start{};
  Duration length = std::chrono::seconds(4);
  double frequencyHz = 1.0;
  double amplitudeDeg = 30.0;  ///< half the peak-to-peak swing
  bool left = true;
  bool right = true;
};

/// A whole-body vertical bob (knees bending, chapter 5.1's "vertical
/// activity"): every point's height moves by A·(1 − cos 2πf(t − t0))
/// over [t0, t0 + L); joint angles are unchanged.
struct SyntheticBounce {
  Instant start{};
  Duration length = std::chrono::seconds(4);
  double frequencyHz = 1.0;
  double amplitudeCm = 5.0;  ///< half the peak-to-peak travel
};

struct SyntheticStream {
  double rateHz = 100.0;
  Instant start{};
  Duration length = std::chrono::seconds(10);
  double noiseDeg = 0.3;      ///< Gaussian jitter on every angle (σ)
  double breathingDeg = 1.0;  ///< shoulder elevation swing at 0.25 Hz
  std::uint64_t seed = 1;
  std::vector<SyntheticGesture> gestures;
  std::vector<SyntheticBounce> bounces;
};

/// The rest posture: arms hanging slightly away from the body, elbows a
/// little bent, hands relaxed.
[[nodiscard]] body::BodyFrame restFrame();

[[nodiscard]] std::vector<body::BodyFrame> synthesise(const SyntheticStream& stream);

/// The mean unfiltered kinetic energy (units of SegmenterConfig) that a
/// gesture of `g` puts into its pair's stream in steady state, through a
/// velocity difference over `spanSeconds`: per moving side
/// ½·m·d²·(2πfA·sinc(f·span)/unit)²/2.
[[nodiscard]] double steadyEnergy(const SyntheticGesture& g, double inertia,
                                  double spanSeconds = 0.1, double unitDegPerS = 10.0);

}  // namespace director::segment
