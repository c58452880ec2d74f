// SPDX-License-Identifier: MIT
/// @file
/// @brief fuzz_seeds ROOT OUT: writes each fuzz target's seed corpus (seeds.hpp), taken from the
///        repository at ROOT, to OUT/<target>/seed-NNN, for libFuzzer (`make fuzz`).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/fuzz/seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seeds REPOSITORY OUT\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const auto corpus = director::fuzz::seedCorpus(argv[1]);
  for (const auto& [target, seeds] : corpus) {
    const fs::path dir = fs::path(argv[2]) / target;
    fs::create_directories(dir);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "seed-%03zu", i);
      std::ofstream(dir / name, std::ios::binary)
          .write(reinterpret_cast<const char*>(seeds[i].data()),
                 static_cast<std::streamsize>(seeds[i].size()));
    }
    std::printf("%s: %zu seeds\n", target.c_str(), seeds.size());
  }
  return 0;
}
