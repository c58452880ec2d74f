// SPDX-License-Identifier: MIT
/// @file
/// @brief A live-like system for the viewer's tests and benchmark: the
///        emulated subject performing a motion script in real time, its
///        body frames (the forward model's exact frames, at 100 Hz) through
///        the master controller, the bee in process and the 60 Hz animation
///        engine, all shown by a ViewerServer through a LiveFeed — the
///        wiring `director live` does, without the devices.
///
/// Typed utterances reach `typed` (the "server callback" the tests check)
/// and become utterances for the controller: the words spread over the
/// 0.3 s before they arrived.
#pragma once

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/body/kinematics.hpp"
#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/director/controller.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"
#include "io/runner.hpp"
#include "server/viewer/live_feed.hpp"

namespace director::viewer::testing {

struct LiveLikeOptions {
  std::string motion = "flap-arms";  ///< a built-in motion
  double bodyRateHz = 100.0;
  bool beeMode = true;  ///< start in bee mode ("direct a bee" said)
};

class LiveLike {
 public:
  LiveLike(io::RealtimeRunner& runner, ViewerServer& viewer, LiveLikeOptions options = {})
      : runner_(runner),
        viewer_(viewer),
        options_(options),
        subject_(makeSubject(options.motion, runner.now())),
        link_(bee_),
        controller_(runner, link_, config(options)),
        feed_(viewer, controller_.segmenter()),
        bodyTimer_(runner),
        statusTimer_(runner) {
    animator_.add(bee_);
    controller_.attach(animator_);
    controller_.setDecisionSink([this](const control::Decision& d) {
      decisions.push_back(d);
      feed_.onDecision(d);
    });
    controller_.setSegmentSink([this](const segment::Segment& s) { feed_.onSegment(s); });
    animator_.setFrameSink(
        [this](const creatures::AnimationFrame& f) { feed_.onAnimationFrame(f); });
    viewer_.setUtteranceHandler([this](const TypedUtterance& t) { return onTyped(t); });
  }

  void start() {
    const Instant first = runner_.now();
    bodyTimer_.startHz(first, options_.bodyRateHz, [this](std::int64_t, Instant at) { body(at); });
    animator_.start(runner_, first);
    statusTimer_.startHz(first + std::chrono::seconds(1), 1.0,
                         [this](std::int64_t, Instant at) { status(at); });
  }
  void stop() {
    bodyTimer_.stop();
    animator_.stop();
    statusTimer_.stop();
  }

  /// What the page typed, as the callback received it.
  std::vector<TypedUtterance> typed;
  std::vector<control::Decision> decisions;
  std::uint64_t bodyFrames = 0;

  creatures::Bee& bee() { return bee_; }
  control::MasterController& controller() { return controller_; }
  /// The last body frame published (the subject as the model reports it).
  const std::optional<body::BodyFrame>& latestBody() const { return feed_.latestBody(); }

 private:
  static motion::ScriptedSubject makeSubject(const std::string& name, Instant start) {
    motion::MotionScript script;
    const auto text = motion::builtinScriptText(name);
    if (!text || !motion::MotionScript::parse(*text, &script)) script = motion::idleMotion();
    return motion::ScriptedSubject::nominal(body::defaultRig(), std::move(script), start);
  }
  static control::ControllerConfig config(const LiveLikeOptions& o) {
    control::ControllerConfig c;
    c.startInBeeMode = o.beeMode;
    return c;
  }

  void body(Instant at) {
    const body::Posture p = subject_.postureAt(at);
    body::BodyFrame f;
    body::fillFrame(body::canonicalPosture(p), subject_.model().pose(p), f);
    f.sequence = ++bodyFrames;
    f.updatedAt = at;
    controller_.onBodyFrame(f);
    feed_.onBodyFrame(f);
  }

  void status(Instant at) {
    // The source's own delivered rate: body frames over the last second.
    DeviceStatusView s;
    s.name = "emulated-subject";
    s.state = "streaming";
    s.rateHz = static_cast<double>(bodyFrames - lastCount_);
    s.nominalHz = options_.bodyRateHz;
    s.counters.records = bodyFrames;
    lastCount_ = bodyFrames;
    feed_.onStatus(at, std::span<const DeviceStatusView>(&s, 1));
  }

  Status onTyped(const TypedUtterance& t) {
    typed.push_back(t);
    control::Utterance u;
    std::istringstream words(t.text);
    std::vector<std::string> list;
    for (std::string w; words >> w;) list.push_back(w);
    const Duration each = std::chrono::milliseconds(300) / std::max<std::size_t>(1, list.size());
    Instant at = t.receivedAt - std::chrono::milliseconds(300);
    for (const std::string& w : list) {
      u.words.push_back({w, at, at + each});
      at += each;
    }
    u.start = u.words.empty() ? t.receivedAt : u.words.front().start;
    u.end = t.receivedAt;
    feed_.onUtterance(u, t.receivedAt);
    controller_.onUtterance(u);
    return Status::ok();
  }

  io::RealtimeRunner& runner_;
  ViewerServer& viewer_;
  LiveLikeOptions options_;
  motion::ScriptedSubject subject_;
  creatures::Bee bee_;
  control::InProcessBee link_;
  creatures::Animator animator_;
  control::MasterController controller_;
  LiveFeed feed_;
  PeriodicTimer bodyTimer_;
  PeriodicTimer statusTimer_;
  std::uint64_t lastCount_ = 0;
};

}  // namespace director::viewer::testing
