add_executable(director main.cpp cmd_capture.cpp cmd_emulate.cpp cmd_ports.cpp)
target_link_libraries(director PRIVATE director::io director::capture CLI11::CLI11 spdlog::spdlog)
director_apply_warnings(director)
