add_executable(director main.cpp cmd_capture.cpp cmd_emulate.cpp cmd_ports.cpp cmd_motion.cpp cmd_body.cpp
  cmd_bee.cpp cmd_direct.cpp cmd_emulate_eye.cpp cmd_emulate_flock.cpp cmd_flock.cpp cmd_emulate_glove.cpp
  cmd_client.cpp cmd_play.cpp cmd_convert.cpp cmd_glove.cpp cmd_eye.cpp cmd_serve.cpp motion_file.cpp
  cmd_bench.cpp cmd_view.cpp cmd_emulate_replay.cpp cmd_calibrate.cpp cmd_listen.cpp
  speech_input.cpp cmd_live.cpp rig_setup.cpp)
target_link_libraries(director PRIVATE director::io director::capture director::body director::motion
  director::bee_server director::controller director::eye_emulator director::fob_emulator
  director::glove_emulator director::glove_driver director::eye_driver director::server
  director::rig_live director::scenario director::viewer director::speech CLI11::CLI11 spdlog::spdlog)
# `director view` serves the page the build copied into build/web (web/CMakeLists.txt).
target_compile_definitions(director PRIVATE DIRECTOR_WEB_ROOT="${DIRECTOR_WEB_ROOT}")
add_dependencies(director director_web)
director_apply_warnings(director)
director_apply_extra_flags(director DIRECTOR_PROGRAM_CXX_FLAGS)
# Every command file parses CLI11, spdlog and most of the modules: compiled
# in batches of seven, they are parsed three times instead of twenty.
director_unity(director 7)
