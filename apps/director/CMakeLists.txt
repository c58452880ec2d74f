add_executable(director main.cpp cmd_capture.cpp cmd_emulate.cpp cmd_ports.cpp cmd_motion.cpp cmd_body.cpp
               cmd_emulate_glove.cpp)
target_link_libraries(director PRIVATE director::io director::capture director::body director::motion
                      director::glove_emulator CLI11::CLI11 spdlog::spdlog)
director_apply_warnings(director)
