// SPDX-License-Identifier: MIT
/// @file
/// @brief Virtual-time replay speed of the whole pipeline: emulators, SimWires, drivers, device
///        layer and body model, BMS server and client sessions, segmenter, master controller and
///        bee — seconds of scenario per second of CPU, for a scenario file of scenarios/.
///        build/bin/bench_scenario_replay [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include "scenario/runner.hpp"

namespace {

using namespace director;

void replay(benchmark::State& state, const char* file) {
  scenario::LoadedScenario loaded;
  const Status s = scenario::loadScenario(std::string(DIRECTOR_SOURCE_DIR) + "/scenarios/" + file, &loaded);
  if (!s) {
    state.SkipWithError(s.reason().c_str());
    return;
  }
  double scenarioSeconds = 0, cpu = 0;
  for (auto _ : state) {
    scenario::RunResult r;
    const Status run = scenario::runScenario(loaded, scenario::RunOptions{}, &r);
    if (!run || !r.passed()) {
      state.SkipWithError(run ? "a check failed" : run.reason().c_str());
      return;
    }
    scenarioSeconds += r.durationSeconds;
    cpu += r.wall.cpuSeconds;
    benchmark::DoNotOptimize(r.bodyFrames);
  }
  state.counters["scenario_s_per_cpu_s"] = cpu > 0 ? scenarioSeconds / cpu : 0.0;
  state.counters["scenario_s"] = loaded.scenario.durationSeconds;
}

BENCHMARK_CAPTURE(replay, default_40s_full_rig, "default.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replay, gloves_alone_8s, "gloves-alone.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(replay, flock_alone_8s, "flock-alone.yaml")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
