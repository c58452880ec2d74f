# Flock of Birds benchmarks (figures in docs/performance.md).
add_executable(bench_fob fob_bench.cpp)
target_link_libraries(bench_fob PRIVATE director::fob_driver director::fob_emulator director::link
                      director::rig
                      benchmark::benchmark)
director_apply_warnings(bench_fob)

# The decoder's libFuzzer target is tests/fuzz/fob_decoder.cpp (the fuzz preset).
