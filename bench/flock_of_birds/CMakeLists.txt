# Flock of Birds benchmarks (figures in docs/performance.md).
add_executable(bench_fob fob_bench.cpp)
target_link_libraries(bench_fob PRIVATE director::fob_driver director::fob_emulator director::link
                      director::rig
                      benchmark::benchmark)
director_apply_warnings(bench_fob)

# The decoder's libFuzzer target, where the compiler has libFuzzer (clang).
# The suite's seeded random-input test (tests/drivers/flock_of_birds)
# covers the same invariants with any compiler.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_executable(fuzz_fob_decoder fuzz_decoder.cpp)
  target_link_libraries(fuzz_fob_decoder PRIVATE director::fob_driver)
  target_compile_options(fuzz_fob_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_fob_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  director_apply_warnings(fuzz_fob_decoder)
endif()
