# Fuzz targets: one file per target (docs/performance.md, "Fuzzing").
#
# The `fuzz` preset (clang 14, -fsanitize=fuzzer,address,undefined) builds
# each as its own libFuzzer program, fuzz_<target>, and fuzz_seeds, which
# writes their seed corpora from the repository's golden vectors; `make
# fuzz` (ci/fuzz) runs them. Every other preset builds them all into one
# test, test_fuzz_replay, which replays the seeds, the regression inputs in
# regressions/<target>/ and a few thousand mutations in every CI run.
set(fuzz_targets
  fob_decoder glove_decoder iscan_decoder asl_decoder
  bms_wire bms_session recording_reader capture_reader bee_line
  rig_loader scenario_loader motion_loader)

# The scenario loader's own file, not its library: director::scenario would
# bring io, Asio and the server into the clang build for one parser. The
# rig is sans-I/O and the scenario file takes its fault kinds from the rig's
# device adapters (rig::deviceFaultKinds), so director::rig comes whole.
set(fuzz_loader_sources
  ${PROJECT_SOURCE_DIR}/scenario/scenario_file.cpp)
set(fuzz_loader_depends
  director::rig director::body director::motion director::link director::segment
  director::controller director::fob_driver director::glove_driver director::eye_driver yaml-cpp)
set(fuzz_depends
  director::fob_driver director::glove_driver director::eye_driver director::bms
  director::capture director::creatures director::motion)

if(DIRECTOR_FUZZ)
  add_library(director_fuzz_support STATIC ${fuzz_loader_sources}
              ${PROJECT_SOURCE_DIR}/server/bee/bee_service.cpp)
  target_link_libraries(director_fuzz_support PUBLIC ${fuzz_loader_depends} ${fuzz_depends})
  director_apply_warnings(director_fuzz_support)
  director_unity(director_fuzz_support 0)
  add_custom_target(fuzz_all)
  foreach(t ${fuzz_targets})
    add_executable(fuzz_${t} ${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE director_fuzz_support)
    target_compile_definitions(fuzz_${t} PRIVATE DIRECTOR_LIBFUZZER)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    director_apply_warnings(fuzz_${t})
    add_dependencies(fuzz_all fuzz_${t})
  endforeach()
  # The seed writer is an ordinary program: no fuzzer main.
  add_executable(fuzz_seeds seeds_main.cpp)
  target_link_libraries(fuzz_seeds PRIVATE director::capture director::motion)
  target_link_options(fuzz_seeds PRIVATE -fsanitize=address,undefined)
  set_target_properties(fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  director_apply_warnings(fuzz_seeds)
  add_dependencies(fuzz_all fuzz_seeds)
else()
  list(TRANSFORM fuzz_targets APPEND .cpp OUTPUT_VARIABLE fuzz_sources)
  director_add_test(fuzz_replay
    SOURCES replay_test.cpp ${fuzz_sources}
    DEPENDS director::rig director::scenario director::bee_server ${fuzz_depends})
  target_compile_definitions(test_fuzz_replay PRIVATE DIRECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
