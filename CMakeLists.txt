cmake_minimum_required(VERSION 3.25)
project(director VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(DirectorTargets)

# Every dependency is a Debian 12 package installed by ci/setup; nothing is
# fetched at configure or build time.
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)            # Asio, Beast (header-only)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # body model geometry
find_package(yaml-cpp REQUIRED)              # rig, scenario, motion files
find_package(CLI11 REQUIRED)                 # director's command line
find_package(spdlog REQUIRED)                # logging at the program edge
find_package(nlohmann_json 3.10 REQUIRED)    # reports, json client output
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # MATLAB v5 export (libmatio-dev)

enable_testing()
include(GoogleTest)

# Order matters: each folder may only use the folders added before it
# (the dependency graph of ARCHITECTURE.md, written into the link lines).
add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(emulators)
add_subdirectory(io)
add_subdirectory(speech)
add_subdirectory(server)
add_subdirectory(rig)
add_subdirectory(scenario)
add_subdirectory(web)
add_subdirectory(apps/director)
# Benchmarks report speed (docs/performance.md); the sanitizer preset leaves
# them out, since instrumented figures mean nothing.
option(DIRECTOR_BENCH "Build the benchmarks of bench/" ON)
if(DIRECTOR_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(tests)
