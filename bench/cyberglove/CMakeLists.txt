# CyberGlove (issue 4): decoder throughput, session-step cost, the
# virtual-time pair, and recovery times per fault. Figures in
# docs/performance.md § "CyberGlove (issue 4)".
add_executable(bench_glove glove_bench.cpp)
target_link_libraries(bench_glove PRIVATE director::glove_emulator benchmark::benchmark)
director_apply_warnings(bench_glove)
