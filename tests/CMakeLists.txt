# Tests mirror the source tree: tests/core, tests/io, tests/drivers/<device>, ...
# Each folder with a CMakeLists.txt is added.
file(GLOB_RECURSE test_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
list(SORT test_lists)
foreach(list_file ${test_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

# The test programs that run in their own process only (no director
# program): what the sanitizer preset builds (CMakePresets.json).
get_property(_in_process_tests GLOBAL PROPERTY DIRECTOR_IN_PROCESS_TESTS)
add_custom_target(director_in_process_tests)
add_dependencies(director_in_process_tests ${_in_process_tests})
