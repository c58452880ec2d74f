# Shared target settings for every Director library, program and test.
#
#   director_add_library(<name> [INTERFACE] SOURCES ... DEPENDS ...)
#     builds director_<name> with the alias director::<name>. The include
#     root is the repository root, so code includes "core/time.hpp",
#     "drivers/flock_of_birds/codec.hpp" and so on.
#   director_add_test(<name> SOURCES ... DEPENDS ... [LABELS ...] [SERIAL]
#                     [PROGRAM] [RATE_CASES <gtest pattern>...])
#     builds one GoogleTest program and registers each TEST with CTest.
#     PROGRAM: it starts the director program (DIRECTOR_BINARY is its path;
#     label `program`). Every other test program is in the target
#     director_in_process_tests, the sanitizer preset's build
#     (docs/conventions.md § Tests).

include_guard(GLOBAL)

option(DIRECTOR_WERROR "Treat compiler warnings as errors" ON)
option(DIRECTOR_PCH "Precompile the headers every test program parses (gtest, gmock, std)" ON)
# The fuzz preset (clang, libFuzzer): tests/fuzz builds one program per
# fuzz target instead of the replay test.
option(DIRECTOR_FUZZ "Build the libFuzzer targets of tests/fuzz (the fuzz preset, clang)" OFF)
option(DIRECTOR_UNITY
  "Compile each library's, test program's and the director program's sources in a few translation units (headers parsed once per unit)" ON)

# Unity builds (docs/performance.md, "Build time"): the sources of one target
# are compiled as a few translation units, so Asio, CLI11, Eigen, gtest and
# the module headers are parsed and their inline code generated once per unit
# rather than once per file. batch 0 = the whole target in one unit.
# Opt a target out with NO_UNITY where its files define the same file-local
# names.
function(director_unity target batch)
  if(DIRECTOR_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
    # In a unity file every .cpp is an included file, so GCC takes a class
    # with a member of a file-local type for one defined in a header
    # (-Wsubobject-linkage). Here it is defined in a .cpp, which is fine.
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
endfunction()

# Build speed (docs/performance.md, "Build time"). mold links the ~35
# programs several times faster than GNU ld; GCC 12 takes -fuse-ld=mold.
# Where mold is missing the default linker is used, with the same result.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=mold DIRECTOR_HAVE_MOLD)
if(DIRECTOR_HAVE_MOLD)
  add_link_options(-fuse-ld=mold)
endif()

function(director_apply_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wimplicit-fallthrough -Wcast-align -Wunused
    -Wno-missing-field-initializers  # partial aggregate init with member defaults is an idiom here
    $<$<BOOL:${DIRECTOR_WERROR}>:-Werror>)
endfunction()

# The test programs' own files (fixtures, gtest assertions: template-heavy,
# never hot) may be compiled with other optimisation flags than the code
# under test, which the libraries hold. Appended after CMAKE_CXX_FLAGS, so
# "-O1" here overrides the build type's -O2 for test files only. Each preset
# sets it (docs/performance.md, "Build time").
set(DIRECTOR_TEST_CXX_FLAGS "" CACHE STRING
  "Extra compile flags for the test programs' own files (e.g. -O1), after the build type's")
# The same for the director program's own files (command-line glue: the
# devices, the body model and the server it runs are in the libraries).
# Empty in the default preset: the program users run is fully optimised.
set(DIRECTOR_PROGRAM_CXX_FLAGS "" CACHE STRING
  "Extra compile flags for the director program's own files, after the build type's")
# director_apply_extra_flags(<target> <variable>): the flags one of these
# variables holds, on <target>'s own files.
function(director_apply_extra_flags target variable)
  separate_arguments(flags UNIX_COMMAND "${${variable}}")
  target_compile_options(${target} PRIVATE ${flags})
endfunction()

function(director_add_library name)
  cmake_parse_arguments(ARG "INTERFACE;NO_UNITY" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(target director_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_DEPENDS})
    target_compile_features(${target} INTERFACE cxx_std_20)
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
    target_compile_features(${target} PUBLIC cxx_std_20)
    director_apply_warnings(${target})
    if(NOT ARG_NO_UNITY)
      director_unity(${target} 0)
    endif()
  endif()
  add_library(director::${name} ALIAS ${target})
endfunction()

# One precompiled header for every test program (REUSE_FROM): gtest, gmock,
# the standard headers the tests share, and Eigen's Core and Geometry, which
# 15 of the 30 test units include through the body model's headers (about
# 1.5 s of parsing each). It is built with the tests' warnings; -Winvalid-pch
# (an error under DIRECTOR_WERROR) makes a test whose flags stop matching
# fail loudly instead of silently parsing everything again.
if(DIRECTOR_PCH)
  # file(CONFIGURE) writes only when the text changes: file(WRITE) touched it
  # at every re-configure, and the header was precompiled again each time.
  file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/director_test_pch.cpp
       CONTENT "// the precompiled header's own translation unit\n")
  add_library(director_test_pch OBJECT ${PROJECT_BINARY_DIR}/director_test_pch.cpp)
  target_link_libraries(director_test_pch PRIVATE GTest::gtest GTest::gmock Eigen3::Eigen)
  target_compile_features(director_test_pch PRIVATE cxx_std_20)
  director_apply_warnings(director_test_pch)
  director_apply_extra_flags(director_test_pch DIRECTOR_TEST_CXX_FLAGS)
  target_precompile_headers(director_test_pch PRIVATE
    <algorithm> <array> <chrono> <cstdint> <functional> <map> <memory>
    <optional> <span> <string> <string_view> <utility> <vector>
    <gmock/gmock.h> <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
endif()

# One CTest test per gtest case (default: a failure names its case, each
# case runs in a fresh process), or one per test program. The sanitizer
# preset takes the second: a sanitized process costs about 90 ms to start
# and to check for leaks at exit, so 790 processes cost a minute of CI for
# nothing the sanitizers need (docs/performance.md, "Build time").
option(DIRECTOR_TEST_PER_CASE "Register each gtest case as its own CTest test" ON)

# Rate cases: real-time cases that run a device for seconds on the wall
# clock to measure its rate and count lost records (RATE_CASES names them,
# as gtest patterns). Their assertions are about timing, which only the
# optimised build measures truly; the sanitizer preset leaves them out
# (DIRECTOR_RATE_CASES=OFF). What they run is still run under the
# sanitizers: on the wall clock by the shorter real-time cases of the same
# programs (the `director emulate ...` / `director ... read` pairs), and for
# ten virtual minutes by the pair tests (FobPairLongRun, GloveSessionTest,
# EyePair). docs/performance.md, "Build time (CI)".
option(DIRECTOR_RATE_CASES "Run the real-time rate cases (seconds of wall clock each)" ON)

# The viewer page in headless Chromium (label browser; tests/server/viewer).
option(DIRECTOR_BROWSER_TESTS "Test the viewer page in headless Chromium (label browser)" ON)

# Labels in use: unit (rings 1-2, virtual time), realtime (ring 3, real
# ptys and the wall clock), scenario (ring 4), browser (a page in headless
# Chromium; always with realtime). Real-time tests run one at a
# time (RESOURCE_LOCK) so they do not disturb each other's timing.
function(director_add_test name)
  cmake_parse_arguments(ARG "SERIAL;NO_UNITY;PROGRAM" "TIMEOUT" "SOURCES;DEPENDS;LABELS;RATE_CASES" ${ARGN})
  set(target test_${name})
  add_executable(${target} ${ARG_SOURCES})
  if(ARG_PROGRAM)
    # It starts the director program (DIRECTOR_BINARY) as a user would.
    add_dependencies(${target} director)
    target_compile_definitions(${target} PRIVATE DIRECTOR_BINARY="$<TARGET_FILE:director>")
  else()
    set_property(GLOBAL APPEND PROPERTY DIRECTOR_IN_PROCESS_TESTS ${target})
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gmock GTest::gtest_main)
  director_apply_warnings(${target})
  director_apply_extra_flags(${target} DIRECTOR_TEST_CXX_FLAGS)
  if(DIRECTOR_PCH)
    target_precompile_headers(${target} REUSE_FROM director_test_pch)
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT ARG_NO_UNITY)
    director_unity(${target} 0)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(ARG_PROGRAM)
    list(APPEND ARG_LABELS program)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(props "")
  if(ARG_SERIAL OR "realtime" IN_LIST ARG_LABELS)
    # COST: CTest starts these first, so the one-at-a-time chain of real-time
    # tests (about a minute) overlaps the rest of the suite instead of
    # trailing it.
    list(APPEND props RESOURCE_LOCK realtime COST 100)
  endif()
  # A negative gtest filter ("-A.*:B.C") when the rate cases are left out.
  set(filter "")
  if(ARG_RATE_CASES AND NOT DIRECTOR_RATE_CASES)
    list(JOIN ARG_RATE_CASES ":" patterns)
    set(filter "-${patterns}")
  endif()
  if(DIRECTOR_TEST_PER_CASE)
    set(discover_filter "")
    if(filter)
      set(discover_filter TEST_FILTER "${filter}")
    endif()
    gtest_discover_tests(${target}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60
      ${discover_filter}
      PROPERTIES ${props} TIMEOUT ${ARG_TIMEOUT})
    # The labels after discovery, from a CTest include file: gtest_discover_tests
    # passes its PROPERTIES through a command line, which splits a list value
    # ("realtime;program"), so every label after the first would be read as a
    # property name and the ones after it lost (RESOURCE_LOCK among them).
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
    file(WRITE "${labels_file}"
         "if(${target}_TESTS)\n  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  else()
    # The whole program as one test: gtest still names each failing case.
    set(filter_argument "")
    if(filter)
      set(filter_argument "--gtest_filter=${filter}")
    endif()
    add_test(NAME ${target} COMMAND ${target} ${filter_argument} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${target} PROPERTIES LABELS "${ARG_LABELS}" ${props} TIMEOUT 900)
  endif()
endfunction()
