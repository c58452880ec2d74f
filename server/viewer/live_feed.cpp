// SPDX-License-Identifier: MIT
/// @file
/// @brief A running system's body frames, animation frames, decisions, segments, utterances and
///        device status turned into viewer frames and strip events (live_feed.hpp).
#include "server/viewer/live_feed.hpp"

#include "server/bee/bee_link.hpp"

namespace director::viewer {

std::uint64_t LiveFeed::onAnimationFrame(const creatures::AnimationFrame& frame) {
  const EnergyView energy = energyOf(segmenter_);
  stageJson_.clear();
  if (remoteBee_ && !remoteBee_->latest().empty()) stageJson_.push_back(remoteBee_->latest());
  FrameInputs in;
  in.at = frame.at;
  in.body = body_ ? &*body_ : nullptr;
  in.energy = &energy;
  in.stage = &frame;
  in.stageJson = stageJson_;
  return viewer_.publishFrame(in);
}

void LiveFeed::onDecision(const control::Decision& decision) {
  for (const StripEvent& e : decisionEvents(decision)) viewer_.publishEvent(e);
}

void LiveFeed::onSegment(const segment::Segment& segment) {
  viewer_.publishEvent(segmentEvent(segment));
}

void LiveFeed::onUtterance(const control::Utterance& utterance, Instant at) {
  viewer_.publishEvent(utteranceEvent(utterance, at));
}

void LiveFeed::onStatus(Instant at, std::span<const DeviceStatusView> devices) {
  viewer_.publishStatus(at, devices);
}

}  // namespace director::viewer
