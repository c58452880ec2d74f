// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements live_speech.hpp: The recogniser as a control::SpeechSource for a real-time
///        event loop.
#include "speech/live_speech.hpp"

namespace director::speech {

LiveSpeech::LiveSpeech(std::unique_ptr<Recogniser> recogniser, Post post, Instant origin)
    : recogniser_(std::move(recogniser)), post_(std::move(post)) {
  recogniser_->setHandler([this](const control::Utterance& u, Instant at) {
    post_([this, u, at] {
      if (heard_) heard_(u, at);
      if (handler_) handler_(u);
    });
  });
  recogniser_->start(origin);
  worker_ = std::thread([this] { run(); });
}

LiveSpeech::~LiveSpeech() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void LiveSpeech::push(std::span<const std::int16_t> samples) {
  {
    std::lock_guard lock(mutex_);
    queue_.emplace_back(samples.begin(), samples.end());
  }
  wake_.notify_one();
}

void LiveSpeech::finish(std::function<void()> done) {
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
    done_ = std::move(done);
  }
  wake_.notify_one();
}

void LiveSpeech::run() {
  while (true) {
    std::vector<std::int16_t> chunk;
    bool finish = false;
    std::function<void()> done;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || finishing_ || !queue_.empty(); });
      if (stopping_) return;
      if (!queue_.empty()) {
        chunk = std::move(queue_.front());
        queue_.pop_front();
      } else if (finishing_) {
        finish = true;
        finishing_ = false;
        done = std::move(done_);
      }
    }
    if (!chunk.empty()) recogniser_->feed(chunk);
    if (finish) {
      recogniser_->finish();
      if (done) post_(std::move(done));
    }
  }
}

}  // namespace director::speech
