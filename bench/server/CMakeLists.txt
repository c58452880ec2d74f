# bench/server/: Body Model Server figures for docs/performance.md (issue 7).
add_executable(bench_server_latency server_latency.cpp)
target_link_libraries(bench_server_latency PRIVATE director::server Threads::Threads)
director_apply_warnings(bench_server_latency)

add_executable(bench_bms_codec bms_codec.cpp)
target_link_libraries(bench_bms_codec PRIVATE director::bms benchmark::benchmark)
director_apply_warnings(bench_bms_codec)

# The soak (docs/performance.md, "Soak"): director serve --emulate under
# joining, leaving, flooding and stalling clients for minutes. Not in CI.
add_executable(bench_soak soak.cpp)
target_link_libraries(bench_soak PRIVATE director::server Threads::Threads)
target_compile_definitions(bench_soak PRIVATE DIRECTOR_BINARY="$<TARGET_FILE:director>"
                           DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_soak director)
director_apply_warnings(bench_soak)
