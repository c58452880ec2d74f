// SPDX-License-Identifier: MIT
/// @file
/// @brief The recogniser as a control::SpeechSource for a real-time event
///        loop: audio is pushed from any thread (a capture thread, a file
///        played on the wall clock), decoded on a worker thread of its
///        own, and each utterance is handed to the loop through `post`
///        (e.g. io::RealtimeRunner::postFromAnyThread), so the loop never
///        blocks on decoding.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "core/director/utterance.hpp"
#include "speech/recogniser.hpp"

namespace director::speech {

class LiveSpeech final : public control::SpeechSource {
 public:
  using Post = std::function<void(std::function<void()>)>;
  /// `origin`: the rig-time instant of the stream's first sample.
  LiveSpeech(std::unique_ptr<Recogniser> recogniser, Post post, Instant origin);
  ~LiveSpeech() override;  ///< stops the worker (audio not yet decoded is dropped)
  LiveSpeech(const LiveSpeech&) = delete;
  LiveSpeech& operator=(const LiveSpeech&) = delete;

  /// Runs on the loop's thread (through post) for each utterance.
  void setHandler(Handler handler) override { handler_ = std::move(handler); }
  /// Also on the loop's thread: the stream instant the recogniser decided at.
  void setHeardHandler(std::function<void(const control::Utterance&, Instant)> h) {
    heard_ = std::move(h);
  }
  /// 16 kHz mono samples, from any thread, in stream order.
  void push(std::span<const std::int16_t> samples);
  /// End of the stream: the last utterance is finished and posted; then
  /// `done` is posted.
  void finish(std::function<void()> done = {});

 private:
  void run();

  std::unique_ptr<Recogniser> recogniser_;
  Post post_;
  Handler handler_;
  std::function<void(const control::Utterance&, Instant)> heard_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::vector<std::int16_t>> queue_;
  bool finishing_ = false;
  bool stopping_ = false;
  std::function<void()> done_;
  std::thread worker_;
};

}  // namespace director::speech
