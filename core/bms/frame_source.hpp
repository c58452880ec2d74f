// SPDX-License-Identifier: MIT
/// @file
/// @brief Where the Body Model Server gets its body frames: the live body
///        model (`director serve`) or a recording (`director play`).
///
/// The server knows nothing about devices. It reads the newest frame, is
/// told when a new one is published, and reads the calibration ranges and
/// a few facts about the source as data. Everything happens on the
/// executor's thread: publish() and the listeners run there.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/bms/values.hpp"
#include "core/body/skeleton.hpp"
#include "core/time.hpp"

namespace director::bms {

/// What a source tells every client (WELCOME and CALIBRATION).
struct SourceInfo {
  /// Calibration ranges (3.2.3): joint angles from the body model, positions
  /// from the rig's tracker volume.
  Ranges ranges;
  /// The model's nominal update rate (the stream scheduling rule's F, § 7.1);
  /// 0 if unknown.
  double nominalRateHz = 0.0;
  /// Parts this source can supply; a client asking for others is refused.
  body::PartMask available = body::kMaskAll;
  /// The instant time-stamps count from (protocol § 6). A live server sets
  /// it from the wall clock at start; a recording from its own header.
  Instant midnightAt{};
  /// True when frames' updatedAt is not the server's steady clock (a
  /// recording played faster or slower than 1×): clients then know that
  /// "received − updated" is not a latency (WELCOME flag, protocol § 4.1).
  bool replayTimeline = false;
  std::string rig;      ///< rig name, for WELCOME and recordings
  std::string subject;  ///< whose calibration the model uses
};

class FrameSource;

/// Keeps a listener registered while it lives (move-only).
class Subscription {
 public:
  Subscription() = default;
  Subscription(FrameSource* source, std::uint64_t id) : source_(source), id_(id) {}
  Subscription(Subscription&& other) noexcept { *this = std::move(other); }
  Subscription& operator=(Subscription&& other) noexcept;
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  ~Subscription() { reset(); }
  void reset();

 private:
  FrameSource* source_ = nullptr;
  std::uint64_t id_ = 0;
};

/// The interface `director serve` (body model) and `director play`
/// (recording) implement. Contract:
/// - latest() is the newest published frame (nullptr before the first);
///   frame.sequence increases by at least 1 per publication, and
///   frame.updatedAt is the model instant of the update (never decreasing).
/// - every listener is called once per new frame, on the executor's thread,
///   after latest() already returns it; listeners may subscribe or
///   unsubscribe (themselves or others) from inside the call.
/// - info() may change between sessions (it is read at each HELLO and
///   CONFIGURE); it must outlive the call.
/// - the source outlives every Subscription it handed out.
class FrameSource {
 public:
  using Listener = std::function<void(const body::BodyFrame&)>;
  virtual ~FrameSource() = default;

  [[nodiscard]] virtual const body::BodyFrame* latest() const = 0;
  [[nodiscard]] virtual const SourceInfo& info() const = 0;
  [[nodiscard]] Subscription subscribe(Listener listener);

 protected:
  /// Calls every listener with `frame` (for implementations).
  void notify(const body::BodyFrame& frame);

 private:
  friend class Subscription;
  void unsubscribe(std::uint64_t id) { listeners_.erase(id); }

  std::map<std::uint64_t, Listener> listeners_;
  std::uint64_t nextId_ = 1;
};

/// The ready-made source: whoever produces frames calls publish().
/// `director serve` feeds it from the body model's update cycle,
/// `director play` from a recording, tests from synthetic frames.
class FrameHub final : public FrameSource {
 public:
  explicit FrameHub(SourceInfo info = {}) : info_(std::move(info)) {}

  /// Makes `frame` the latest and tells every listener.
  void publish(const body::BodyFrame& frame);
  void setInfo(SourceInfo info) { info_ = std::move(info); }

  [[nodiscard]] const body::BodyFrame* latest() const override {
    return latest_ ? &*latest_ : nullptr;
  }
  [[nodiscard]] const SourceInfo& info() const override { return info_; }
  [[nodiscard]] std::uint64_t published() const { return published_; }

 private:
  SourceInfo info_;
  std::optional<body::BodyFrame> latest_;
  std::uint64_t published_ = 0;
};

}  // namespace director::bms
