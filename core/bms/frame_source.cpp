// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements frame_source.hpp: Where the Body Model Server gets its body frames.
#include "core/bms/frame_source.hpp"

#include <utility>

namespace director::bms {

Subscription& Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    reset();
    source_ = std::exchange(other.source_, nullptr);
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

void Subscription::reset() {
  if (source_ != nullptr) source_->unsubscribe(id_);
  source_ = nullptr;
  id_ = 0;
}

Subscription FrameSource::subscribe(Listener listener) {
  const std::uint64_t id = nextId_++;
  listeners_.emplace(id, std::move(listener));
  return Subscription(this, id);
}

void FrameSource::notify(const body::BodyFrame& frame) {
  // Listeners may (un)subscribe during the call: walk by id, and call a
  // copy so a listener that removes itself is not destroyed while running.
  // Listeners added during the walk (higher ids) hear this frame too.
  for (auto it = listeners_.begin(); it != listeners_.end();) {
    const std::uint64_t id = it->first;
    const Listener listener = it->second;
    listener(frame);
    it = listeners_.upper_bound(id);
  }
}

void FrameHub::publish(const body::BodyFrame& frame) {
  latest_ = frame;
  ++published_;
  notify(*latest_);
}

}  // namespace director::bms
