# bench/body/: the body model's update cycle and the forward model (issue 6).
# Figures: docs/performance.md § "Body model (issue 6)".
add_executable(bench_body body_bench.cpp)
target_link_libraries(bench_body PRIVATE director::body director::motion benchmark::benchmark)
director_apply_warnings(bench_body)
