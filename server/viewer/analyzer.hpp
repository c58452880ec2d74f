// SPDX-License-Identifier: MIT
/// @file
/// @brief The analyzer (thesis 3.4.1, docs/analyzer.md): a recording's body
///        parts (speed, kinetic energy) and joints (angle, kinetic energy)
///        over a region of time, segmented there by the real segmenter
///        (core/segment) with the settings a page chose; and the analyzer's
///        request/reply protocol ("director-analyzer" v1) over the viewer's
///        web server.
///
/// analyze() is pure: it runs segment::Segmenter over the region's frames
/// (started fresh at the region's first frame, flushed at its last, as
/// segmentRecording does) and samples every series at most `points` times:
/// speeds, energies and streams by each bucket's maximum (a short burst
/// stays visible), angles by the bucket's first frame. A part or joint
/// whose device delivered nothing fresh is NaN (null in JSON, a gap in the
/// plots).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/segment/segmenter.hpp"
#include "core/status.hpp"
#include "server/viewer/dataview.hpp"
#include "server/viewer/web_server.hpp"

namespace director::viewer {

inline constexpr std::string_view kAnalyzerProtocol = "director-analyzer";
inline constexpr int kAnalyzerVersion = 1;
/// The default `director analyze --view` port (the viewer's is 8700).
inline constexpr std::uint16_t kDefaultAnalyzerPort = 8701;
/// Most samples per series a request may ask for.
inline constexpr std::size_t kMaxAnalysisPoints = 20000;

/// The body parts the analyzer plots: a landmark point moving with each.
inline constexpr std::size_t kAnalyzerPartCount = 8;
/// "left.upperarm", ..., "head", "torso".
[[nodiscard]] std::string_view analyzerPartName(std::size_t part);
/// The joints: the eight the segmenter reads (pairChannelName order: left
/// shoulder, elbow, wrist, finger, then right).
inline constexpr std::size_t kAnalyzerJointCount = 2 * segment::kJointPairCount;
[[nodiscard]] std::string_view analyzerJointName(std::size_t joint);

/// A segment in recording seconds (DataView's SegmentView), kept or
/// discarded.
struct AnalyzedSegment : SegmentView {
  bool kept = false;
  bool truncated = false;
};

struct Analysis {
  segment::SegmenterConfig config;
  double fromS = 0.0;
  double toS = 0.0;
  std::size_t frames = 0;  ///< frames in the region
  std::vector<double> t;   ///< seconds into the recording, one per sample
  /// Per part: speed (cm/s) over the velocity span, and kinetic energy
  /// ½·m·(v / 10 cm/s)² with m normalised to the upper arm (the position
  /// model's unit, docs/segmenter.md).
  std::array<std::vector<double>, kAnalyzerPartCount> speed, partEnergy;
  /// Per joint: angle (degrees) and kinetic energy ½·m·d²·(θ̇ / 10 °/s)²
  /// (the kinetic-energy model's per-joint value, with the settings' m·d²).
  std::array<std::vector<double>, kAnalyzerJointCount> angle, jointEnergy;
  /// The selected model's four filtered streams (what is thresholded).
  std::array<std::vector<double>, segment::kJointPairCount> streams;
  std::vector<AnalyzedSegment> segments;  ///< kept and discarded, by id
  [[nodiscard]] std::size_t keptCount() const;
};

/// Segments and samples [fromS, toS] of `recording`; InvalidArgument when
/// the region holds fewer than two frames or `points` is out of range.
[[nodiscard]] Status analyze(const LoadedRecording& recording,
                             const segment::SegmenterConfig& config, double fromS, double toS,
                             std::size_t points, Analysis* out);

/// The settings as the page shows them: every field of the segmenter file,
/// threshold and minimum length resolved (docs/analyzer.md § Settings).
[[nodiscard]] std::string settingsJson(const segment::SegmenterConfig& config);
/// An analysis as the `analysis` part of a reply (JSON object text).
[[nodiscard]] std::string analysisJson(const Analysis& analysis);

struct AnalyzerOptions {
  /// The settings the page starts with.
  segment::SegmenterConfig settings;
  /// Where Save writes and Load reads unless the page names another file.
  std::filesystem::path segmenterFile;
};

/// One recording's analyzer: answers the page's requests (docs/analyzer.md
/// § Protocol). Pure but for `save` and `load`, which write and read the
/// segmenter file the request names.
class AnalyzerSession {
 public:
  AnalyzerSession(LoadedRecording recording, AnalyzerOptions options);
  /// The first message on every connection.
  [[nodiscard]] std::string hello() const;
  /// One request, its reply (always one: ok with the payload, or the reason).
  [[nodiscard]] std::string handle(std::string_view request);
  [[nodiscard]] const LoadedRecording& recording() const { return recording_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }

 private:
  LoadedRecording recording_;
  AnalyzerOptions options_;
  std::uint64_t requests_ = 0;
  std::uint64_t refused_ = 0;
};

/// The analyzer on the web server: the page (/analyzer.html) and the
/// request/reply socket (/stream). Every handler runs on the runner's thread.
class AnalyzerServer {
 public:
  AnalyzerServer(io::RealtimeRunner& runner, WebServerConfig web, AnalyzerSession& session);
  Status start() { return web_.start(); }
  void stop() { web_.stop(); }
  /// "http://127.0.0.1:8701/analyzer.html" once started.
  [[nodiscard]] std::string url() const { return web_.url() + "analyzer.html"; }
  [[nodiscard]] WebServerStats stats() const { return web_.stats(); }

 private:
  WebServer web_;
  AnalyzerSession& session_;
};

/// `director analyze --report DIR`: the same plots as a static page in DIR
/// (index.html, the data as analysis.js, the plotting scripts and uPlot
/// copied from `webRoot`), opened from disk with no server.
[[nodiscard]] Status writeAnalyzerReport(const std::filesystem::path& dir,
                                         const std::filesystem::path& webRoot,
                                         const LoadedRecording& recording,
                                         const Analysis& analysis);

}  // namespace director::viewer
