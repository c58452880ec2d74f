// SPDX-License-Identifier: MIT
/// @file
/// @brief A whole director in virtual time for scenario tests: body frames and timed words in,
///        decisions, bee commands and animation frames out.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/director/controller.hpp"
#include "core/scheduler.hpp"
#include "core/segment/synthetic.hpp"

namespace director::control::testing {

inline Instant at(double seconds) {
  return kTimeZero + fromSeconds(seconds);
}

struct Rig {
  VirtualScheduler scheduler;
  creatures::Bee bee;
  InProcessBee link{bee};
  creatures::Animator animator;
  MasterController controller;
  std::vector<body::BodyFrame> frames;
  std::vector<creatures::AnimationFrame> animation;
  std::unique_ptr<TranscriptPlayer> speech;
  bool keepAnimation = false;

  explicit Rig(ControllerConfig config = {}) : controller(scheduler, link, std::move(config)) {
    animator.add(bee);
    controller.attach(animator);
    animator.setFrameSink([this](const creatures::AnimationFrame& f) {
      if (keepAnimation) animation.push_back(f);
    });
  }

  /// Body frames: a synthetic stream delivered at its instants.
  void body(std::vector<segment::SyntheticGesture> gestures, double seconds,
            std::uint64_t seed = 3) {
    segment::SyntheticStream s;
    s.length = fromSeconds(seconds);
    s.seed = seed;
    s.gestures = std::move(gestures);
    frames = segment::synthesise(s);
  }

  /// Words: a transcript, recognised 300 ms after each utterance ends.
  void words(std::string_view transcript) {
    Status status;
    auto utterances = parseTranscript(transcript, status);
    ASSERT_TRUE(status) << status.toString();
    speech = std::make_unique<TranscriptPlayer>(scheduler, std::move(utterances));
    controller.listen(*speech);
  }

  /// Words as a recogniser delivered them (each at its own instant).
  void heard(std::vector<TimedUtterance> utterances) {
    speech = std::make_unique<TranscriptPlayer>(scheduler, std::move(utterances));
    controller.listen(*speech);
  }

  void run(double seconds) {
    for (const auto& f : frames) {
      scheduler.scheduleAt(f.updatedAt, [this, &f] { controller.onBodyFrame(f); });
    }
    if (speech) speech->start();
    animator.start(scheduler, kTimeZero);
    scheduler.runUntil(at(seconds));
  }

  [[nodiscard]] std::vector<const Decision*> kind(DecisionKind k) const {
    std::vector<const Decision*> out;
    for (const auto& d : controller.decisions()) {
      if (d.kind == k) out.push_back(&d);
    }
    return out;
  }
  /// Every bee line sent, in order (data lines excluded).
  [[nodiscard]] std::vector<std::string> sent() const {
    std::vector<std::string> out;
    for (const auto& d : controller.decisions())
      out.insert(out.end(), d.sent.begin(), d.sent.end());
    return out;
  }
};

}  // namespace director::control::testing
