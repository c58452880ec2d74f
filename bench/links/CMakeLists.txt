# Links and time (issue 2). Figures: docs/performance.md.
add_executable(bench_links sim_bench.cpp rfc2217_bench.cpp)
target_link_libraries(bench_links PRIVATE director::link benchmark::benchmark benchmark::benchmark_main)
director_apply_warnings(bench_links)

add_executable(bench_link_latency latency_bench.cpp)
target_link_libraries(bench_link_latency PRIVATE director::io)
director_apply_warnings(bench_link_latency)
