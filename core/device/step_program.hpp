// SPDX-License-Identifier: MIT
/// @file
/// @brief The one init-step program type of the driver sessions: a list of
///        steps (act now, wait, or send a command and wait for its reply)
///        run one after the other on an Executor. The Flock and glove
///        sessions write their init sequences as such lists, one plan per
///        sequence of the docs' "Init sequences".
///
/// A step may act at once (write a command, set a line, call back), then
/// wait a fixed time, then act again (a drain: start dropping input, wait,
/// flush). An exchange step sends its command in `act` and waits up to
/// `timeout` for the reply the session hands to reply(); a reply's handler
/// and an action may return false to stop the program there (the steps
/// left stay queued until resume() or abort()). A required exchange that
/// times out ends the program and calls the failure handler; an optional
/// one calls its own onTimeout and goes on. `Reply` is the session's reply
/// type (the Flock's EXAMINE bytes, the glove codec's Reply).
///
/// Steps run from inside act(), onReply() and the handlers may start,
/// prepend, abort or resume the program: the loop re-reads its queue after
/// every callback.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/executor.hpp"

namespace director::device {

template <typename Reply>
struct Step {
  std::string what;  ///< for messages: "EXAMINE 19", "?K (hardware mask)"
  /// Done when the step starts (a write, a line, a call). False: stop here.
  std::function<bool()> act;
  Duration wait{};                  ///< then wait this long (a fixed wait, a drain)
  std::function<void()> afterWait;  ///< at the end of the wait
  bool exchange = false;            ///< act() sent a command: wait for its reply
  Duration timeout{};               ///< exchange: how long the reply may take
  bool optional = false;            ///< exchange: a timeout is not a failure
  /// Exchange: the reply. False: stop here.
  std::function<bool(const Reply&)> onReply;
  /// Exchange: called on a timeout (optional steps go on after it).
  std::function<void()> onTimeout;
  std::size_t bytesOut = 0;  ///< bytes act() writes, for duration estimates

  /// An action, going on after it.
  static Step call(std::function<void()> f, std::string what = {}) {
    Step s;
    s.what = std::move(what);
    s.act = [f = std::move(f)] {
      f();
      return true;
    };
    return s;
  }
  /// A fixed wait.
  static Step pause(Duration d, std::string what = {}) {
    Step s;
    s.what = std::move(what);
    s.wait = d;
    return s;
  }
};

template <typename Reply>
class StepProgram {
 public:
  using StepT = Step<Reply>;
  /// A required exchange timed out (the program has ended).
  using Failure = std::function<void(const StepT& step)>;
  /// Any exchange timed out, before the optional/required decision: the
  /// session may still resolve a pending reply here (calling reply()).
  using TimeoutCheck = std::function<void(const StepT& step)>;

  StepProgram(Executor& executor, Failure failure)
      : timer_(executor), failure_(std::move(failure)) {}
  StepProgram(const StepProgram&) = delete;
  StepProgram& operator=(const StepProgram&) = delete;

  void onTimeout(TimeoutCheck check) { timeoutCheck_ = std::move(check); }
  /// Called when the last step is done.
  void onDone(std::function<void()> done) { done_ = std::move(done); }

  /// Replaces whatever runs with `steps` and runs them.
  void start(std::vector<StepT> steps) {
    abort();
    append(std::move(steps));
    run();
  }
  void append(std::vector<StepT> steps) {
    for (StepT& s : steps) queue_.push_back(std::move(s));
  }
  /// Puts `steps` before the ones left (after the one under way).
  void prepend(std::vector<StepT> steps) {
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) queue_.push_front(std::move(*it));
  }
  /// Runs the steps left after a stop.
  void resume() { run(); }
  /// Forgets every step, the one under way too.
  void abort() {
    queue_.clear();
    active_.reset();
    timer_.cancel();
    ++generation_;
  }

  /// The reply to the exchange under way; false (ignored) when none
  /// awaits one (a late reply to a step given up on).
  bool reply(const Reply& r) {
    if (!active_ || !active_->exchange) return false;
    timer_.cancel();
    StepT step = std::move(*active_);
    active_.reset();
    const std::uint64_t gen = generation_;
    const bool go = !step.onReply || step.onReply(r);
    if (go && gen == generation_) run();
    return true;
  }

  /// A step is under way (waiting, or waiting for a reply).
  [[nodiscard]] bool busy() const { return active_.has_value(); }
  [[nodiscard]] bool awaitingReply() const { return active_ && active_->exchange; }
  [[nodiscard]] const StepT* current() const { return active_ ? &*active_ : nullptr; }
  [[nodiscard]] bool empty() const { return queue_.empty() && !active_; }
  /// Counts the steps that have waited so far: a step still under way
  /// keeps its number.
  [[nodiscard]] std::uint64_t stepSerial() const { return serial_; }

 private:
  void run() {
    if (running_) return;  // a callback of the loop below (re)started the program
    running_ = true;
    bool stopped = false;
    while (!active_ && !queue_.empty()) {
      StepT step = std::move(queue_.front());
      queue_.pop_front();
      const std::uint64_t gen = generation_;
      if (step.act && !step.act()) {
        stopped = gen == generation_;
        if (stopped) break;
        continue;  // it stopped, but after replacing the program: run the new one
      }
      if (gen != generation_) continue;  // the action replaced the program
      if (step.exchange) {
        const Duration timeout = step.timeout;
        active_ = std::move(step);
        ++serial_;
        armTimeout(timeout);
      } else if (step.wait > Duration::zero() || step.afterWait) {
        const Duration wait = step.wait;
        active_ = std::move(step);
        ++serial_;
        timer_.armAfter(wait, [this] { waited(); });
      }
    }
    running_ = false;
    if (!stopped && !active_ && queue_.empty() && done_) done_();
  }

  void waited() {
    StepT step = std::move(*active_);
    active_.reset();
    const std::uint64_t gen = generation_;
    if (step.afterWait) step.afterWait();
    if (gen == generation_) run();
  }

  void armTimeout(Duration timeout) {
    const std::uint64_t gen = generation_;
    const std::uint64_t serial = serial_;
    timer_.armAfter(timeout, [this, gen, serial] {
      if (gen != generation_ || !active_ || serial != serial_) return;
      if (timeoutCheck_) timeoutCheck_(*active_);
      // The check resolved the step (and the program may have gone on to
      // the next), or replaced the program.
      if (gen != generation_ || !active_ || serial != serial_) return;
      StepT step = std::move(*active_);
      active_.reset();
      if (step.onTimeout) step.onTimeout();
      if (gen != generation_) return;
      if (step.optional) {
        run();
        return;
      }
      queue_.clear();
      ++generation_;
      if (failure_) failure_(step);
    });
  }

  Timer timer_;
  Failure failure_;
  TimeoutCheck timeoutCheck_;
  std::function<void()> done_;
  std::deque<StepT> queue_;
  std::optional<StepT> active_;
  std::uint64_t generation_ = 0;  ///< bumped by abort(): callbacks of an older program stop
  std::uint64_t serial_ = 0;      ///< bumped each time a step starts waiting
  bool running_ = false;
};

}  // namespace director::device
