// SPDX-License-Identifier: MIT
/// @file
/// @brief The DataView player: the recording's frames on the playback clock,
///        play/pause/seek/speed/loop requests, and the attention model's per-segment energy turned
///        into red intensities (dataview.hpp).
#include "server/viewer/dataview.hpp"

#include <algorithm>
#include <cmath>

#include "core/scheduler.hpp"
#include "server/playback.hpp"

namespace director::viewer {

double LoadedRecording::seconds(std::size_t frame) const {
  return frame < frames.size() ? toSeconds(frames[frame].updatedAt) : 0.0;
}

double LoadedRecording::durationS() const {
  return frames.empty() ? 0.0 : seconds(frames.size() - 1);
}

double LoadedRecording::periodS() const {
  return frames.size() < 2 ? 0.0 : durationS() / static_cast<double>(frames.size() - 1);
}

Status loadRecording(const std::filesystem::path& path, LoadedRecording& out,
                     std::size_t maxFrames) {
  // The recording as a BMS client would see it: PlaybackSource decodes it,
  // as fast as possible, on a virtual clock (no waiting).
  VirtualScheduler clock;
  Status status;
  auto source = server::PlaybackSource::open(clock, path, {0.0, false}, status);
  if (!source) return status;
  out = LoadedRecording{};
  out.file = path.filename().string();
  out.info = source->info();
  bool tooLong = false;
  std::optional<Instant> first;
  const bms::Subscription subscription = source->subscribe([&](const body::BodyFrame& f) {
    if (out.frames.size() >= maxFrames) {
      tooLong = true;
      return;
    }
    if (!first) first = f.updatedAt;
    out.frames.push_back(f);
    out.frames.back().updatedAt = kTimeZero + (f.updatedAt - *first);
  });
  bool ended = false;
  source->setEndHandler([&](const std::optional<std::string>& problem) {
    ended = true;
    out.problem = problem;
  });
  source->start();
  while (!ended && !tooLong && clock.runNext()) {
  }
  if (tooLong)
    return {Errc::InvalidArgument, path.string() + ": more than " + std::to_string(maxFrames) +
                                       " updates (DataView holds a recording in memory)"};
  if (source->damaged())
    return {Errc::InvalidArgument,
            path.string() + ": " + out.problem.value_or("damaged recording")};
  return Status::ok();
}

EnergyTrack computeEnergyTrack(const LoadedRecording& recording, segment::AttentionModel model) {
  EnergyTrack track;
  track.model = model;
  segment::SegmenterConfig config;
  config.model = model;
  segment::Segmenter segmenter(config);
  track.threshold = config.thresholdValue();
  segment::SegmenterListener listener;
  listener.kept = [&](const segment::Segment& s) {
    track.segments.push_back({s.id, s.pair, toSeconds(s.start), toSeconds(s.end), s.peakEnergy});
  };
  segmenter.setListener(listener);
  track.at.reserve(recording.frames.size());
  for (const body::BodyFrame& f : recording.frames) {
    segmenter.push(f);
    track.at.push_back(energyOf(segmenter));
  }
  if (!recording.frames.empty()) segmenter.flush(recording.frames.back().updatedAt);
  return track;
}

DataViewPlayer::DataViewPlayer(Executor& executor, LoadedRecording recording,
                               DataViewOptions options, DataViewSinks sinks)
    : executor_(executor),
      recording_(std::move(recording)),
      options_(options),
      sinks_(std::move(sinks)),
      timer_(executor) {}

const EnergyTrack& DataViewPlayer::track() {
  auto it = tracks_.find(options_.model);
  if (it == tracks_.end())
    it = tracks_.emplace(options_.model, computeEnergyTrack(recording_, options_.model)).first;
  return it->second;
}

void DataViewPlayer::start() {
  anchor(0.0);
  selectModel(options_.model);
  publishState();
  publishFrame();
  timer_.startHz(executor_.now() + fromSeconds(1.0 / options_.rateHz), options_.rateHz,
                 [this](std::int64_t, Instant at) { tick(at); });
}

void DataViewPlayer::stop() {
  timer_.stop();
}

double DataViewPlayer::position() const {
  if (!options_.playing) return anchorPosition_;
  return anchorPosition_ + options_.speed * toSeconds(executor_.now() - anchoredAt_);
}

std::size_t DataViewPlayer::frameIndex() const {
  const auto& frames = recording_.frames;
  if (frames.empty()) return 0;
  const Instant at = kTimeZero + fromSeconds(std::max(0.0, position()));
  // The last update at or before the position.
  const auto it =
      std::upper_bound(frames.begin(), frames.end(), at,
                       [](Instant t, const body::BodyFrame& f) { return t < f.updatedAt; });
  return it == frames.begin() ? 0 : static_cast<std::size_t>(it - frames.begin()) - 1;
}

void DataViewPlayer::anchor(double positionS) {
  anchorPosition_ = std::clamp(positionS, 0.0, recording_.durationS());
  anchoredAt_ = executor_.now();
}

void DataViewPlayer::tick(Instant) {
  if (options_.playing) {
    const double duration = recording_.durationS();
    const double p = position();
    if (p > duration) {
      if (options_.loop) {
        // Start again one update period after the last update.
        const double lap = duration + recording_.periodS();
        anchor(lap > 0 ? std::fmod(p, lap) : 0.0);
      } else {
        anchor(duration);
        options_.playing = false;
      }
      publishState();
    } else if (executor_.now() - lastStatePublished_ >= std::chrono::milliseconds(250)) {
      publishState();
    }
    publishFrame();
  }
}

void DataViewPlayer::publishFrame() {
  if (!sinks_.frame || recording_.frames.empty()) return;
  const std::size_t i = frameIndex();
  const EnergyTrack& t = track();
  FrameInputs in;
  in.at = recording_.frames[i].updatedAt;
  in.body = &recording_.frames[i];
  in.energy = &t.at[i];
  in.position = position();
  ++published_;
  sinks_.frame(in);
}

DataViewState DataViewPlayer::state() const {
  DataViewState s;
  s.file = recording_.file;
  s.durationS = recording_.durationS();
  s.frames = recording_.frames.size();
  s.playing = options_.playing;
  s.positionS = position();
  s.speed = options_.speed;
  s.loop = options_.loop;
  s.model = options_.model;
  segment::SegmenterConfig config;
  config.model = options_.model;
  s.threshold = config.thresholdValue();
  return s;
}

void DataViewPlayer::publishState() {
  lastStatePublished_ = executor_.now();
  if (sinks_.state) sinks_.state(state());
}

void DataViewPlayer::selectModel(segment::AttentionModel model) {
  options_.model = model;
  const EnergyTrack& t = track();
  if (!sinks_.track) return;
  // The four streams over the whole recording, at most kTrackPoints of
  // them: each the largest value of its stretch, so no peak is lost.
  TrackView view;
  view.model = t.model;
  view.threshold = t.threshold;
  view.segments = t.segments;
  const std::size_t n = t.at.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kTrackPoints - 1) / kTrackPoints);
  for (std::size_t i = 0; i < n; i += stride) {
    view.t.push_back(recording_.seconds(i));
    for (std::size_t p = 0; p < segment::kJointPairCount; ++p) {
      double peak = 0.0;
      for (std::size_t k = i; k < std::min(n, i + stride); ++k)
        peak = std::max(peak, t.at[k].sample.filtered[p]);
      view.streams[p].push_back(peak);
    }
  }
  sinks_.track(view);
}

Status DataViewPlayer::control(const Request& r) {
  switch (r.type) {
    case Request::Type::Play:
      if (!options_.playing) {
        // Play at the end starts again from the beginning.
        anchor(position() >= recording_.durationS() ? 0.0 : position());
        options_.playing = true;
      }
      break;
    case Request::Type::Pause:
      anchor(position());
      options_.playing = false;
      break;
    case Request::Type::Seek:
      if (r.number > recording_.durationS() + 1e-9)
        return {Errc::InvalidArgument, "seek: " + std::to_string(r.number) +
                                           " s is past the end of the recording (" +
                                           std::to_string(recording_.durationS()) + " s)"};
      anchor(r.number);
      break;
    case Request::Type::Speed:
      anchor(position());
      options_.speed = r.number;
      break;
    case Request::Type::Loop:
      options_.loop = r.on;
      break;
    case Request::Type::Model:
      selectModel(r.model);
      break;
    case Request::Type::Utterance:
      return {Errc::Unsupported, "utterance: DataView plays a recording and takes no speech"};
  }
  publishState();
  publishFrame();
  return Status::ok();
}

}  // namespace director::viewer
