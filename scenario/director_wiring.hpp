// SPDX-License-Identifier: MIT
/// @file
/// @brief The master controller, the bee and the scenario's words, wired as
///        `director direct` wires them, recording every decision, segment
///        and bee command into a RunResult.
#pragma once

#include <memory>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/director/controller.hpp"
#include "core/director/utterance.hpp"
#include "scenario/run_result.hpp"
#include "scenario/scenario_load.hpp"

namespace director::scenario {

struct DirectorWiring {
  /// Words count from `origin` (scenario time 0).
  DirectorWiring(Executor& executor, const LoadedScenario& l, Instant origin, RunResult& r);
  ~DirectorWiring();
  DirectorWiring(const DirectorWiring&) = delete;
  DirectorWiring& operator=(const DirectorWiring&) = delete;

  creatures::Bee bee;
  control::InProcessBee link;
  creatures::Animator animator;
  control::MasterController mc;
  std::unique_ptr<control::TranscriptPlayer> speech;
};

}  // namespace director::scenario
