# bench/live/: `director live`'s CPU beside `director serve`'s, per process
# (issue 17; docs/performance.md § "Live system").
add_executable(bench_live_cpu live_cpu_bench.cpp)
target_link_libraries(bench_live_cpu PRIVATE Threads::Threads)
target_compile_definitions(bench_live_cpu PRIVATE
  DIRECTOR_BINARY="$<TARGET_FILE:director>"
  DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_live_cpu director)
director_apply_warnings(bench_live_cpu)
