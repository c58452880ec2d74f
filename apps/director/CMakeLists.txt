add_executable(director main.cpp cmd_capture.cpp cmd_emulate.cpp cmd_ports.cpp
  cmd_client.cpp cmd_play.cpp cmd_convert.cpp)
target_link_libraries(director PRIVATE director::io director::capture director::server CLI11::CLI11 spdlog::spdlog)
director_apply_warnings(director)
