// SPDX-License-Identifier: MIT
/// @file
/// @brief Running a scenario: the rig (rig/), a BMS client, the segmenter,
///        the master controller and the bee, with the scenario's motion,
///        words and faults; every figure collected into a RunResult and
///        judged (assertions.hpp).
///
/// Pipeline (docs/scenarios.md § What runs):
///
///   emulators ─ links ─ DeviceLayer ─ frames ─ BMS server session ─ bytes ─ BMS client session
///       ─ body frames ─ MasterController (segmenter, rules) ─ InProcessBee
///
/// - virtual: rig::SimRig on a VirtualScheduler (SimWires); the BMS server
///   and client are the sans-I/O sessions of core/bms joined by an
///   in-memory byte path, so the client decodes the same DATA records a
///   TCP client would. Deterministic: same scenario and seed, same result
///   (apart from RunResult::wall).
/// - realtime: rig::LiveRig on an io::RealtimeRunner (ptys for emulated
///   devices, the real ports otherwise) with its BMS server on a free local
///   port and the TCP client of server/.
///
/// Scenario time 0 is the instant the whole rig is streaming (every device
/// delivered, a frame without stale parts): the motion script, the
/// utterances and the faults count from there.
#pragma once
#include <functional>
#include <optional>

#include "scenario/run_result.hpp"
#include "scenario/scenario_load.hpp"

namespace director::scenario {

enum class RunMode : std::uint8_t { Virtual, Realtime, AgainstRig };

struct RunOptions {
  RunMode mode = RunMode::Virtual;
  std::optional<std::uint64_t> seed;  ///< overrides the scenario's
  /// Called about once per second of scenario time with the figures so far.
  std::function<void(const RunResult& partial, double elapsedSeconds)> progress;
};

/// Runs the scenario. A Status error for a run that could not be built (a
/// fault naming an unknown device, a link that would not open, a rig that
/// never streamed); otherwise the result, judged (`checks` filled).
[[nodiscard]] Status runScenario(const LoadedScenario& scenario, const RunOptions& options,
                                 RunResult* out);

}  // namespace director::scenario
