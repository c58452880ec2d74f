// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements playback.hpp: A recording served as if it were live.
#include "server/playback.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/bms/values.hpp"

namespace director::server {
namespace {

std::optional<std::int64_t> headerInt(const framing::TextHeader& header, const std::string& key) {
  const auto found = header.find(key);
  if (found == header.end()) return std::nullopt;
  std::int64_t v = 0;
  const auto& text = found->second;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace

std::unique_ptr<PlaybackSource> PlaybackSource::open(Executor& executor,
                                                     const std::filesystem::path& path,
                                                     PlaybackOptions options, Status& status) {
  auto reader = RecordingReader::open(path, status);
  if (!reader) return nullptr;
  bms::RecordingEntry first;
  if (!reader->next(first) || !std::holds_alternative<bms::Calibration>(first.message)) {
    status = {Errc::InvalidArgument,
              path.string() + ": the recording does not start with a CALIBRATION" +
                  (reader->problem() ? " (" + *reader->problem() + ")" : "")};
    return nullptr;
  }
  std::unique_ptr<PlaybackSource> source(new PlaybackSource(executor, std::move(reader), options));
  source->calibration_ = std::get<bms::Calibration>(first.message);
  const framing::TextHeader& header = source->reader_->header();
  bms::SourceInfo& info = source->info_;
  info.ranges = bms::rangesOf(source->calibration_);
  info.available = source->calibration_.config.mask;
  if (auto it = header.find("rig"); it != header.end()) info.rig = it->second;
  if (auto it = header.find("subject"); it != header.end()) info.subject = it->second;
  source->recordedMidnight_ = Instant{Duration{headerInt(header, "midnight-at").value_or(0)}};
  // The recording's update rate: the model's, or the recorder's stream rate
  // if that was lower (it is the F of the stream scheduling rule).
  double rateHz =
      bms::toHz(static_cast<std::uint32_t>(headerInt(header, "model-rate-mhz").value_or(0)));
  const auto& config = source->calibration_.config;
  if (config.mode == bms::Mode::Stream && config.rateMilliHz > 0) {
    const double streamHz = bms::toHz(config.rateMilliHz);
    rateHz = rateHz > 0 ? std::min(rateHz, streamHz) : streamHz;
  }
  info.nominalRateHz = rateHz;
  info.replayTimeline =
      options.speed != 1.0;  // model time runs at the recording's pace, not the clock's
  if (!source->readNext()) {
    status = {Errc::InvalidArgument,
              path.string() + ": the recording holds no body data" +
                  (source->reader_->problem() ? " (" + *source->reader_->problem() + ")" : "")};
    return nullptr;
  }
  status = Status::ok();
  return source;
}

PlaybackSource::PlaybackSource(Executor& executor, std::unique_ptr<RecordingReader> reader,
                               PlaybackOptions options)
    : executor_(executor), reader_(std::move(reader)), options_(options), timer_(executor) {
  if (!(options_.speed >= 0) || !std::isfinite(options_.speed)) options_.speed = 0;
}

bool PlaybackSource::readNext() {
  pending_.reset();
  bms::RecordingEntry entry;
  while (reader_->next(entry)) {
    if (std::holds_alternative<bms::ErrorMessage>(entry.message))
      return false;  // the session ended there
    auto* record = std::get_if<bms::DataRecord>(&entry.message);
    if (record == nullptr) continue;  // a later CALIBRATION: each DATA says its own mask
    if (lastRecordedFrame_ && *lastRecordedFrame_ == record->frameSequence)
      continue;  // a repeated POLL answer
    lastRecordedFrame_ = record->frameSequence;
    pending_ = std::move(*record);
    return true;
  }
  return false;
}

void PlaybackSource::start() {
  if (started_) return;
  started_ = true;
  startedAt_ = executor_.now();
  passStart_ = startedAt_;
  firstRecorded_ = pending_->modelUpdatedAt;
  // § 6: time-stamps keep the recording's time of day.
  info_.midnightAt = recordedMidnight_ + (passStart_ - firstRecorded_);
  schedule();
}

void PlaybackSource::schedule() {
  if (!pending_) return;
  if (options_.speed > 0) {
    const Duration offset = pending_->modelUpdatedAt - firstRecorded_;
    const Instant due = startedAt_ + fromSeconds(toSeconds(offset) / options_.speed);
    lastDue_ = std::max(due, lastDue_);
    timer_.armAt(lastDue_, [this] { publishPending(); });
    return;
  }
  if (ready_ && !ready_()) {
    waiting_ = true;
    return;
  }
  timer_.armAt(executor_.now(), [this] { publishPending(); });
}

void PlaybackSource::resume() {
  if (!waiting_ || finished_) return;
  if (ready_ && !ready_()) return;
  waiting_ = false;
  timer_.armAt(executor_.now(), [this] { publishPending(); });
}

void PlaybackSource::publishPending() {
  if (!pending_) return;
  const bms::DataRecord& r = *pending_;
  body::BodyFrame frame = bms::frameOf(r);
  std::uint64_t sequence = sequenceOffset_ + r.frameSequence;
  if (published_ > 0 && sequence <= lastSequence_) {  // sequences only rise (FrameSource contract)
    sequenceOffset_ += lastSequence_ + 1 - sequence;
    sequence = lastSequence_ + 1;
  }
  frame.sequence = sequence;
  frame.updatedAt = std::max(lastModel_, passStart_ + (r.modelUpdatedAt - firstRecorded_));
  // Parts the recording has but this record lacks are stale (and NaN).
  frame.stale = r.stale | (info_.available & ~r.mask);
  lastSequence_ = sequence;
  lastModel_ = frame.updatedAt;
  latest_ = std::move(frame);
  ++published_;
  notify(*latest_);

  if (readNext()) {
    schedule();
    return;
  }
  if (!options_.loop || reader_->damaged()) {
    finish();
    return;
  }
  // Loop: the next pass starts one update period after the last update.
  lastRecordedFrame_.reset();
  if (!reader_->rewind() || !readNext()) {  // readNext skips the CALIBRATION
    finish();
    return;
  }
  const Duration gap = info_.nominalRateHz > 0 ? fromSeconds(1.0 / info_.nominalRateHz)
                                               : std::chrono::milliseconds(10);
  firstRecorded_ = pending_->modelUpdatedAt;
  passStart_ = lastModel_ + gap;
  startedAt_ =
      lastDue_ + (options_.speed > 0 ? fromSeconds(toSeconds(gap) / options_.speed) : Duration{});
  schedule();
}

void PlaybackSource::finish() {
  if (finished_) return;
  finished_ = true;
  timer_.cancel();
  if (endHandler_) endHandler_(reader_->problem());
}

}  // namespace director::server
