// SPDX-License-Identifier: MIT
/// @file
/// @brief A recording served as if it were live: a bms::FrameSource that
///        publishes a body-data file's updates on their original rhythm, at
///        1×, n× or as fast as its consumers take them.
///
/// `director play` puts one behind the same BodyModelServer that serves
/// the live body model, and the client library's data-file mode puts one
/// behind an in-process session, so every consumer sees a recording exactly
/// as it would see the live server.
///
/// Model time (the frames' `updatedAt`) is the recording's own timeline,
/// shifted so the first update is at start(): it does not depend on the
/// speed, so the stream scheduling rule (protocol § 7.1) picks the same
/// records at every speed; only the wall-clock pace changes. At 1× model
/// time is the steady clock, so latencies measured against it are real.
/// Time-stamps keep the recording's time of day (SourceInfo::midnightAt).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "core/bms/frame_source.hpp"
#include "core/executor.hpp"
#include "server/recording_file.hpp"

namespace director::server {

struct PlaybackOptions {
  double speed = 1.0;  ///< 1 as recorded, n n× faster, 0 as fast as possible
  bool loop = false;   ///< start again after the last update
};

class PlaybackSource final : public bms::FrameSource {
 public:
  /// Opens the recording and reads its header and calibration.
  /// InvalidArgument if it is not a recording or has no CALIBRATION.
  static std::unique_ptr<PlaybackSource> open(Executor& executor, const std::filesystem::path& path,
                                              PlaybackOptions options, Status& status);

  /// Starts publishing: the first update at now().
  void start();
  /// As fast as possible: publish the next update only once `ready()` is
  /// true; the owner calls resume() when it may have become true (e.g. the
  /// server drained its queues). Without a gate, one update per task.
  void setReady(std::function<bool()> ready) { ready_ = std::move(ready); }
  void resume();
  /// Called once when the recording is over (never with loop): nullopt at
  /// a clean end, otherwise why it stopped early (torn tail, damage).
  using EndHandler = std::function<void(const std::optional<std::string>& problem)>;
  void setEndHandler(EndHandler handler) { endHandler_ = std::move(handler); }

  [[nodiscard]] const body::BodyFrame* latest() const override {
    return latest_ ? &*latest_ : nullptr;
  }
  [[nodiscard]] const bms::SourceInfo& info() const override { return info_; }
  [[nodiscard]] const framing::TextHeader& header() const { return reader_->header(); }
  [[nodiscard]] const bms::Calibration& calibration() const { return calibration_; }
  [[nodiscard]] std::uint64_t published() const { return published_; }
  [[nodiscard]] bool finished() const { return finished_; }
  /// The recording stopped at damage (not a torn tail).
  [[nodiscard]] bool damaged() const { return reader_->damaged(); }

 private:
  PlaybackSource(Executor& executor, std::unique_ptr<RecordingReader> reader,
                 PlaybackOptions options);
  /// Reads ahead to the next DATA entry with a new update; false at the end.
  bool readNext();
  void schedule();
  void publishPending();
  void finish();

  Executor& executor_;
  std::unique_ptr<RecordingReader> reader_;
  PlaybackOptions options_;
  bms::SourceInfo info_;
  bms::Calibration calibration_;
  Instant recordedMidnight_{};
  Timer timer_;
  std::function<bool()> ready_;
  EndHandler endHandler_;
  std::optional<bms::DataRecord> pending_;  ///< the next update to publish
  std::optional<body::BodyFrame> latest_;
  Instant firstRecorded_{};           ///< recorded instant of this pass's first update
  Instant startedAt_{};               ///< steady instant this pass's first update is due
  Instant passStart_{};               ///< model time of this pass's first update
  Instant lastModel_{};               ///< model time of the latest update
  Instant lastDue_{};                 ///< steady instant the latest update was due
  std::uint64_t sequenceOffset_ = 0;  ///< added per loop so sequences keep rising
  std::uint64_t lastSequence_ = 0;
  std::optional<std::uint32_t> lastRecordedFrame_;
  std::uint64_t published_ = 0;
  bool started_ = false;
  bool waiting_ = false;  ///< as fast as possible, waiting for ready()
  bool finished_ = false;
};

}  // namespace director::server
