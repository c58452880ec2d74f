// SPDX-License-Identifier: MIT
/// @file
/// @brief DataView (thesis 3.4.2): a body-data recording played on the
///        graphical body, its segments coloured with intensities of red by
///        the selected attention model's energy, with play, pause, seek,
///        speed and loop.
///
/// The recording is read once, through the same PlaybackSource that serves
/// recordings to BMS clients (so it decodes exactly as they see it), into
/// memory: about 1.2 KB per update, 70 MB for ten minutes at 100 Hz. Seeking
/// needs the whole file at hand, and every attention model's streams are
/// the online segmenter run over all of it (computed when the model is
/// first selected, then kept), so the colour of any frame is the one the
/// live segmenter would have shown at that instant.
///
/// The player is pure logic on an Executor (virtual time in tests, the
/// runner in `director view`): position(t) = anchor + speed·(t − anchored
/// at); a 60 Hz timer publishes the frame at the position (the last update
/// at or before it) through the sinks. The end of the recording pauses it,
/// or with loop starts it again one update period later.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/bms/frame_source.hpp"
#include "core/executor.hpp"
#include "core/segment/segmenter.hpp"
#include "server/viewer/stream.hpp"

namespace director::viewer {

/// A recording in memory: every update, its time from the first.
struct LoadedRecording {
  std::string file;
  bms::SourceInfo info;
  /// The frames with updatedAt rebased so the first update is at kTimeZero
  /// (times are seconds into the recording).
  std::vector<body::BodyFrame> frames;
  std::optional<std::string> problem;  ///< how the file ended, if not cleanly (torn tail)
  [[nodiscard]] double durationS() const;
  [[nodiscard]] double seconds(std::size_t frame) const;
  /// The mean update period (0 for fewer than two updates).
  [[nodiscard]] double periodS() const;
};

/// Reads a recording (docs/bodydata-format.md). InvalidArgument for a file
/// that is not a recording or holds no body data, or more than maxFrames
/// updates; IoError if it cannot be read. A torn tail is not an error: the
/// complete updates are kept and `problem` says where it stopped.
[[nodiscard]] Status loadRecording(const std::filesystem::path& path, LoadedRecording& out,
                                   std::size_t maxFrames = 3'000'000);

/// One attention model over a whole recording: the segmenter's state after
/// each frame, and the segments it kept.
struct EnergyTrack {
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
  double threshold = 0.0;
  std::vector<EnergyView> at;  ///< one per frame
  std::vector<SegmentView> segments;
};
[[nodiscard]] EnergyTrack computeEnergyTrack(const LoadedRecording& recording,
                                             segment::AttentionModel model);

struct DataViewOptions {
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
  double speed = 1.0;
  bool loop = false;
  bool playing = true;  ///< start playing at once
  double rateHz = 60.0;
};

/// Where the player's output goes (the viewer server in `director view`).
struct DataViewSinks {
  std::function<void(const FrameInputs&)> frame;
  std::function<void(const DataViewState&)> state;
  std::function<void(const TrackView&)> track;
};

class DataViewPlayer {
 public:
  DataViewPlayer(Executor& executor, LoadedRecording recording, DataViewOptions options,
                 DataViewSinks sinks);
  DataViewPlayer(const DataViewPlayer&) = delete;
  DataViewPlayer& operator=(const DataViewPlayer&) = delete;

  /// Publishes the segment list, the state and the first frame, and starts
  /// the 60 Hz timer.
  void start();
  void stop();
  /// A page's control request (play, pause, seek, speed, loop, model);
  /// Unsupported for an utterance.
  Status control(const Request& request);

  [[nodiscard]] DataViewState state() const;
  [[nodiscard]] double position() const;
  [[nodiscard]] std::size_t frameIndex() const;  ///< the update shown at position()
  [[nodiscard]] const LoadedRecording& recording() const { return recording_; }
  [[nodiscard]] const EnergyTrack& track();
  [[nodiscard]] std::uint64_t framesPublished() const { return published_; }

 private:
  void tick(Instant now);
  void anchor(double positionS);
  void publishFrame();
  void publishState();
  void selectModel(segment::AttentionModel model);

  Executor& executor_;
  LoadedRecording recording_;
  DataViewOptions options_;
  DataViewSinks sinks_;
  std::map<segment::AttentionModel, EnergyTrack> tracks_;
  PeriodicTimer timer_;
  double anchorPosition_ = 0.0;
  Instant anchoredAt_{};
  Instant lastStatePublished_{};
  std::uint64_t published_ = 0;
};

}  // namespace director::viewer
