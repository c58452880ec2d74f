# bench/server/: Body Model Server figures for docs/performance.md (issue 7).
add_executable(bench_server_latency server_latency.cpp)
target_link_libraries(bench_server_latency PRIVATE director::server Threads::Threads)
director_apply_warnings(bench_server_latency)

add_executable(bench_bms_codec bms_codec.cpp)
target_link_libraries(bench_bms_codec PRIVATE director::bms benchmark::benchmark)
director_apply_warnings(bench_bms_codec)
