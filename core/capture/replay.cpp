// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements replay.hpp: a device played back from a byte capture.
#include "core/capture/replay.hpp"

#include <algorithm>

namespace director::capture {
namespace {

bool endsWith(const bytes::Bytes& buffer, const bytes::Bytes& tail) {
  return !tail.empty() && buffer.size() >= tail.size() &&
         std::equal(tail.begin(), tail.end(), buffer.end() - static_cast<std::ptrdiff_t>(tail.size()));
}

}  // namespace

std::vector<CaptureReplay::Turn> CaptureReplay::turnsOf(const Capture& capture) {
  std::vector<Turn> turns(1);
  std::optional<Instant> anchor;  // the current turn's time origin
  bool hostSpeaking = false;
  for (const Event& e : capture.events) {
    if (!anchor) anchor = e.at;  // turn 0 counts from the capture's first event
    if (e.kind != EventKind::Bytes || e.data.empty()) continue;
    if (e.direction == link::Direction::HostToDevice) {
      if (!hostSpeaking) turns.push_back({});
      hostSpeaking = true;
      Turn& t = turns.back();
      t.trigger.insert(t.trigger.end(), e.data.begin(), e.data.end());
      t.lastWrite = e.data.size();
      anchor = e.at;
    } else {
      hostSpeaking = false;
      turns.back().output.emplace_back(e.at - *anchor, e.data);
    }
  }
  return turns;
}

CaptureReplay::CaptureReplay(Executor& executor, link::DeviceEnd& end, const Capture& capture,
                             ReplayMode mode)
    : executor_(executor), end_(end), mode_(mode), turns_(turnsOf(capture)), timer_(executor) {
  if (mode_ == ReplayMode::Timed) {
    // One turn: every device byte at its offset from the capture's start.
    Turn all;
    std::optional<Instant> first;
    for (const Event& e : capture.events) {
      if (!first) first = e.at;
      if (e.kind == EventKind::Bytes && e.direction == link::Direction::DeviceToHost &&
          !e.data.empty())
        all.output.emplace_back(e.at - *first, e.data);
    }
    turns_ = {std::move(all)};
  }
  for (const Turn& t : turns_) longestTrigger_ = std::max(longestTrigger_, t.trigger.size());
}

CaptureReplay::~CaptureReplay() {
  end_.onReceive(nullptr);
}

void CaptureReplay::start() {
  if (started_) return;
  started_ = true;
  end_.onReceive([this](std::span<const std::uint8_t> b, Instant at) { onHostBytes(b, at); });
  play(0, executor_.now());
}

void CaptureReplay::onHostBytes(std::span<const std::uint8_t> b, Instant at) {
  counters_.hostBytes += b.size();
  if (mode_ == ReplayMode::Timed) return;
  for (std::uint8_t byte : b) {
    hostBuffer_.push_back(byte);
    for (std::size_t t = nextTurn_; t < turns_.size(); ++t) {
      if (!endsWith(hostBuffer_, turns_[t].trigger)) continue;
      counters_.hostUnmatched += hostBuffer_.size() - turns_[t].trigger.size();
      counters_.turnsSkipped += t - nextTurn_;
      hostBuffer_.clear();
      nextTurn_ = t + 1;
      // The host wrote the trigger's last run this long before it was heard.
      const link::LineSettings line = end_.lineSettings();
      play(t, at - (line.charactersEnd(kTimeZero,
                                       static_cast<std::int64_t>(turns_[t].lastWrite)) -
                    kTimeZero));
      break;
    }
    if (hostBuffer_.size() > std::max<std::size_t>(longestTrigger_, 1) * 4) {
      const std::size_t keep = longestTrigger_;
      counters_.hostUnmatched += hostBuffer_.size() - keep;
      hostBuffer_.erase(hostBuffer_.begin(),
                        hostBuffer_.end() - static_cast<std::ptrdiff_t>(keep));
    }
  }
}

void CaptureReplay::play(std::size_t turn, Instant anchor) {
  if (playing_ < turns_.size()) {  // what the previous turn had left is cut short
    const auto& out = turns_[playing_].output;
    for (std::size_t i = nextOutput_; i < out.size() && turn != playing_; ++i)
      counters_.bytesDropped += out[i].second.size();
  }
  timer_.cancel();
  playing_ = turn;
  nextOutput_ = 0;
  anchor_ = anchor;
  ++counters_.turnsPlayed;
  done_ = false;
  writeNext();
}

void CaptureReplay::writeNext() {
  const auto& out = turns_[playing_].output;
  const link::LineSettings line = end_.lineSettings();
  while (nextOutput_ < out.size()) {
    const auto& [offset, data] = out[nextOutput_];
    // The capture stamps a run with its last byte's arrival: start it
    // earlier by its time on the line.
    const Duration onLine = line.charactersEnd(kTimeZero, static_cast<std::int64_t>(data.size())) -
                            kTimeZero;
    const Instant due = std::max(anchor_, anchor_ + offset - onLine);
    if (due > executor_.now()) {
      timer_.armAt(due, [this] { writeNext(); });
      return;
    }
    end_.write(data);
    counters_.bytesSent += data.size();
    ++nextOutput_;
  }
  checkFinished();
}

void CaptureReplay::checkFinished() {
  const bool last = mode_ == ReplayMode::Timed || nextTurn_ >= turns_.size();
  if (!last || done_) return;
  done_ = true;
  if (finished_) finished_();
}

}  // namespace director::capture
