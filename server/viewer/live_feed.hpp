// SPDX-License-Identifier: MIT
/// @file
/// @brief A running system's view: what `director live` (or a test, or a
///        benchmark) calls from its own sinks to keep the viewer showing
///        the subject, the segmenter, the creatures and the strip.
///
/// The system keeps its sinks (it logs decisions itself, say) and calls:
///
/// | from | call |
/// | --- | --- |
/// | each body-model update | onBodyFrame(frame) (after mc.onBodyFrame) |
/// | the Animator's frame sink (60 Hz) | onAnimationFrame(frame): publishes one viewer frame |
/// | the controller's decision sink | onDecision(decision) |
/// | the controller's segment sink | onSegment(segment) |
/// | each utterance the speech source delivers | onUtterance(utterance) |
/// | its status timer (1 Hz) | onStatus(devices) |
///
/// A frame carries the latest body frame, the segmenter's state (energy
/// colouring, plots), this process's animation frame and, when the bee runs
/// in a `director bee` process, that bee's newest frame (setRemoteBee).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/viewer/viewer_server.hpp"

namespace director::beeserver {
class BeeFrameFeed;
}

namespace director::viewer {

class LiveFeed {
 public:
  /// `segmenter` is the one whose streams colour the subject (the
  /// controller's: `mc.segmenter()`); both must outlive the feed.
  LiveFeed(ViewerServer& viewer, const segment::Segmenter& segmenter)
      : viewer_(viewer), segmenter_(segmenter) {}

  void onBodyFrame(const body::BodyFrame& frame) { body_ = frame; }
  /// Publishes one viewer frame; returns its sequence.
  std::uint64_t onAnimationFrame(const creatures::AnimationFrame& frame);
  void onDecision(const control::Decision& decision);
  void onSegment(const segment::Segment& segment);
  void onUtterance(const control::Utterance& utterance, Instant at);
  void onStatus(Instant at, std::span<const DeviceStatusView> devices);
  /// The bee's frames from a `director bee` process (nullptr: none).
  void setRemoteBee(const beeserver::BeeFrameFeed* bee) { remoteBee_ = bee; }

  [[nodiscard]] const std::optional<body::BodyFrame>& latestBody() const { return body_; }

 private:
  ViewerServer& viewer_;
  const segment::Segmenter& segmenter_;
  const beeserver::BeeFrameFeed* remoteBee_ = nullptr;
  std::optional<body::BodyFrame> body_;
  std::vector<std::string> stageJson_;
};

}  // namespace director::viewer
