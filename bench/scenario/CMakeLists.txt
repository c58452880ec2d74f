# bench/scenario/: whole-run figures for docs/performance.md § End to end
# (issue 9). Not CI gates. The real-time 60 s figure is a scenario run:
#   build/bin/director bench --realtime bench/scenario/full-rig-60s.yaml
add_executable(bench_scenario_replay replay_bench.cpp)
target_link_libraries(bench_scenario_replay PRIVATE director::scenario benchmark::benchmark)
target_compile_definitions(bench_scenario_replay PRIVATE
  DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
director_apply_warnings(bench_scenario_replay)
