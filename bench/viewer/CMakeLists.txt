# bench/viewer/: the viewer's frame stream to N browser-like connections
# (issue 17; docs/performance.md § "Viewer stream").
add_executable(bench_viewer viewer_bench.cpp)
target_link_libraries(bench_viewer PRIVATE director::viewer director::motion
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bench_viewer PRIVATE DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}")
add_dependencies(bench_viewer director_web)
director_apply_warnings(bench_viewer)
