// SPDX-License-Identifier: MIT
/// @file
/// @brief A calibration procedure of thesis 3.2.2 e (gloves, body, eye) run with a person on a
///        rig: step by step, each pose prompted, settled into, held and checked for stillness,
///        repeated when it was not held still, then measured by the library's calibrators
///        (core/body/calibration_procedures.hpp) into the subject file the rig loads.
///
/// Pure: the rig's body inputs come in through add(), time from the executor; what the user
/// should see goes out as Progress through one handler (`director calibrate` draws it on the
/// terminal). The calibrators measure a plan on a fixed timeline; the session maps each
/// accepted hold onto its step's hold window in that timeline, so a step may be repeated, or
/// wait for the user to say "ready", without the calibrators knowing.
///
/// Stillness over a hold (the spread must stay at or under the procedure's limit):
/// - gloves: the largest standard deviation of any modelled sensor, counts (limit 3);
/// - body: the largest standard deviation of any bird's position, cm (limit 1);
/// - eye: the spread (median absolute deviation) of the pupil-minus-CR offset, pixels
///   (limit EyeCalibrator::kMaxSpreadPx).
/// A step is tried at most kMaxAttempts times; a hold with too few samples counts as not
/// held (the device delivered nothing).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/body/calibration_procedures.hpp"
#include "core/executor.hpp"
#include "rig/device_layer.hpp"
#include "rig/rig_file.hpp"

namespace director::rig {

enum class Procedure : std::uint8_t { Gloves, Body, Eye };
[[nodiscard]] std::string_view procedureName(Procedure p);  ///< "glove", "body", "eye"
[[nodiscard]] std::optional<Procedure> parseProcedure(std::string_view name);
[[nodiscard]] body::CalibrationPlan planOf(Procedure p);

class CalibrationSession {
 public:
  static constexpr int kMaxAttempts = 3;
  static constexpr std::size_t kMinHoldSamples = 10;

  struct Progress {
    enum class Phase : std::uint8_t {
      WaitingForReady,  ///< the step is prompted; ready() starts it
      Settling,         ///< getting into the pose: samples ignored
      Holding,          ///< samples measured
      NotStill,         ///< the hold moved too much: the step starts again
      Accepted,         ///< the hold was still
      Finished,         ///< every step done and the calibration computed (or failed: status)
    };
    Phase phase = Phase::WaitingForReady;
    std::size_t step = 0;  ///< 0-based
    std::size_t steps = 0;
    std::string name;
    std::string instruction;
    int attempt = 1;
    double fraction = 0.0;     ///< of the settle or hold, 0..1
    std::string liveLabel;     ///< what `live` is: "mean raw", "wrist span cm", "P-CR px"
    double live = 0.0;         ///< the newest value of it
    double spread = 0.0;       ///< over the hold so far
    double spreadLimit = 0.0;
    Status status;             ///< Finished: the calibration's outcome
  };
  using ProgressHandler = std::function<void(const Progress&)>;

  /// `base`: the subject the result starts from (its other parts are kept).
  /// With `waitForReady`, each step waits for ready(); otherwise it starts
  /// at once (an emulated subject performing the plan on its timeline).
  CalibrationSession(Executor& executor, Procedure procedure, const RigFile& rig,
                     body::SubjectCalibration base, bool waitForReady);
  ~CalibrationSession();
  CalibrationSession(const CalibrationSession&) = delete;
  CalibrationSession& operator=(const CalibrationSession&) = delete;

  void onProgress(ProgressHandler handler) { progress_ = std::move(handler); }
  /// Begins the first step now.
  void start();
  /// The user is in position: the waiting step starts settling.
  void ready();
  /// A body input from the rig (DeviceLayer::onBodyInput). Progress goes
  /// out at each phase change and every 50 ms while a step runs.
  void add(const BodyInput& input);

  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] const body::SubjectCalibration& result() const { return result_; }
  [[nodiscard]] const body::CalibrationPlan& plan() const { return plan_; }
  /// The instant the plan's timeline starts (what an emulated subject performing the plan
  /// must take as its script's time 0); set by start().
  [[nodiscard]] Instant timelineStart() const { return timelineStart_; }
  /// Attempts per step so far.
  [[nodiscard]] const std::vector<int>& attempts() const { return attempts_; }

 private:
  struct HeldInput {
    std::string device;
    int unit = 0;
    std::variant<body::BirdSample, body::GloveSample, body::EyeSample> sample;
  };
  struct Held;  // samples of the current hold
  void beginStep(std::size_t step);
  void beginSettle();
  void beginHold();
  void endHold();
  void finish();
  void tick();
  void report(Progress::Phase phase, double fraction);
  [[nodiscard]] double spreadNow() const;

  Executor& executor_;
  Procedure procedure_;
  RigFile rig_;
  body::SubjectCalibration base_;
  body::CalibrationPlan plan_;
  bool waitForReady_;
  Instant timelineStart_{};
  std::size_t step_ = 0;
  Progress::Phase phase_ = Progress::Phase::WaitingForReady;
  Instant phaseStart_{};
  std::vector<int> attempts_;
  std::unique_ptr<Held> held_;
  std::vector<HeldInput> accepted_;  ///< re-stamped onto the plan's timeline
  double live_ = 0.0;
  Timer transition_;  ///< the end of the settle or hold, at its exact instant
  Timer ticker_;      ///< progress while settling or holding
  ProgressHandler progress_;
  bool finished_ = false;
  Status status_;
  body::SubjectCalibration result_;
};

}  // namespace director::rig
