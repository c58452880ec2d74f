# Segmenter cost per sample, animation frames per second, controller cost
# per body frame (issue 8). Figures: docs/performance.md.
add_executable(bench_segment segment_bench.cpp)
target_link_libraries(bench_segment PRIVATE director::controller director::creatures director::segment
                      benchmark::benchmark)
director_apply_warnings(bench_segment)
