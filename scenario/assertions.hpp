// SPDX-License-Identifier: MIT
/// @file
/// @brief Judging a run: each check of the scenario becomes one or more
///        named CheckResults (one per device for per-device checks), with
///        the expectation and the measurement in words and numbers.
///
/// The rules (docs/scenarios.md § Assertions):
/// - rate: |delivered − nominal| ≤ tolerance · nominal, per device.
/// - loss: without faults on a device, every record the emulator emitted
///   whole was decoded (one may still be on the line at the end), and the
///   client received every body frame published after it subscribed. With
///   faults, the records lost lie between what the faults must cost (at
///   least one for a fault that destroys or delays bytes of a record) and
///   what they can explain (lossBound()).
/// - latency: the stage's percentile ≤ the bound, per device or for all.
/// - recovery: after each fault on the device, the first sample decoded
///   after it comes within the bound.
/// - angles: the largest |recovered − scripted| over the run ≤ the bound;
///   skipped when the subject is not scripted (a real rig).
/// - segment / command / commands / line-budget: as written.
#pragma once
#include "scenario/run_result.hpp"
#include "scenario/scenario_file.hpp"

namespace director::scenario {

struct JudgeOptions {
  /// False against a real rig: checks that need the scripted subject's
  /// truth (angles, segments, commands, loss by emitted count) are skipped.
  bool scriptedSubject = true;
};

/// Appends one CheckResult per check (and device) to result.checks.
void judge(const Scenario& scenario, RunResult& result, const JudgeOptions& options = {});

/// The most records `fault` can cost a device of `recordBytes` bytes per
/// record at `rateHz`, recovering within `recoverySeconds`: its row's
/// LossRule in the one fault table (core/device/faults.hpp).
[[nodiscard]] std::uint64_t lossBound(const FaultSpec& fault, double recordBytes, double rateHz,
                                      double recoverySeconds);

}  // namespace director::scenario
