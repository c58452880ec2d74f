// SPDX-License-Identifier: MIT
/// @file
/// @brief The client's feature level (thesis 4.1, footnote 8: "features such as eye fixations
///        and head nods"): events detected from the stream of body samples, above the raw,
///        velocity and acceleration levels (docs/bms-protocol.md § Feature level).
///
/// Pure and incremental: feed every sample in order (add()), get each feature once it is
/// complete; finish() closes a fixation still under way at the end of the stream.
///
/// - Fixation: dispersion threshold (I-DT, Salvucci & Goldberg 2000) on the eye's azimuth and
///   elevation: the longest run of samples whose dispersion — (max − min azimuth) + (max − min
///   elevation) — stays at or under maxDispersionDeg, reported when it lasted minFixation or
///   more, with its mean direction. A sample without the eye (NaN, stale: a blink or loss of
///   track) ends the run.
/// - Nod: the head's elevation (HED.neck.elevation: up is +) falls by at least minNodDeg from a
///   peak and rises again by at least minNodDeg from the trough, the whole within maxNod;
///   reported at the rise with the peak-to-trough amplitude. A slower dip is a posture change,
///   not a nod.
/// Samples must carry EYE (fixations) and HED (nods); parts they lack are simply not detected.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/bms/client_session.hpp"

namespace director::bms {

struct Feature {
  enum class Kind : std::uint8_t { Fixation, Nod };
  Kind kind = Kind::Fixation;
  Instant start{};  ///< model instants of the first and last sample in it
  Instant end{};
  double azimuthDeg = 0.0;    ///< fixation: mean direction
  double elevationDeg = 0.0;
  double amplitudeDeg = 0.0;  ///< nod: peak to trough; fixation: its dispersion
  std::size_t samples = 0;    ///< fixation: samples in it
};
[[nodiscard]] std::string_view featureKindName(Feature::Kind kind);  ///< "fixation", "nod"
/// "fixation 1.200-1.650 s (450 ms) azimuth 10.0 elevation -2.0 deg" / "nod 0.80-1.45 s 21.3 deg".
[[nodiscard]] std::string describe(const Feature& feature, Instant origin = kTimeZero);

struct FeatureConfig {
  Duration minFixation = std::chrono::milliseconds(100);
  double maxDispersionDeg = 1.5;
  double minNodDeg = 6.0;
  Duration maxNod = std::chrono::milliseconds(1200);
};

class FeatureDetector {
 public:
  explicit FeatureDetector(FeatureConfig config = {}) : config_(config) {}
  /// The features completed by this sample (raw values, any part mask).
  [[nodiscard]] std::vector<Feature> add(const BodySample& sample);
  /// The fixation under way, if it is long enough; then starts afresh.
  [[nodiscard]] std::vector<Feature> finish();

 private:
  struct Gaze {
    Instant at;
    double azimuth;
    double elevation;
  };
  void endFixation(std::vector<Feature>& out);
  void addGaze(const Gaze& g, std::vector<Feature>& out);
  void addHead(Instant at, double elevation, std::vector<Feature>& out);

  FeatureConfig config_;
  std::vector<Gaze> window_;
  // Nod: the peak before a dip, the trough of the dip.
  std::optional<std::pair<Instant, double>> peak_;
  std::optional<std::pair<Instant, double>> trough_;
};

}  // namespace director::bms
