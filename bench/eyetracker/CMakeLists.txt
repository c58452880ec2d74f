# Eye tracker (issue 5): decoder throughput for both protocols, the session's
# cost per record, and how fast a driver-emulator pair runs in virtual time.
# Figures: docs/performance.md, "Eye tracker (issue 5)".
add_executable(bench_eye eye_bench.cpp)
target_link_libraries(bench_eye PRIVATE director::eye_emulator benchmark::benchmark)
director_apply_warnings(bench_eye)
