// SPDX-License-Identifier: MIT
/// @file
/// @brief Every fuzz target, in every CI build (GCC, and GCC with ASan and UBSan): its seeds
///        (seeds.hpp), every input in tests/fuzz/regressions/<target>/ (each one a crash or hang
///        the fuzzer found, kept so it stays fixed) and a few thousand mutations of the seeds,
///        seeded so a failure replays. The long coverage-guided runs are the `fuzz` preset's (`make
///        fuzz`).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/random.hpp"
#include "tests/fuzz/fuzz_target.hpp"
#include "tests/fuzz/seeds.hpp"

namespace director::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = DIRECTOR_SOURCE_DIR;

/// A seed changed the ways a fuzzer changes it: flipped bits, bytes
/// inserted, removed or overwritten, cut short, two seeds spliced.
bytes::Bytes mutate(const bytes::Bytes& seed, const bytes::Bytes& other, Rng& rng) {
  bytes::Bytes out = seed;
  const int edits = static_cast<int>(rng.uniformInt(1, 8));
  for (int e = 0; e < edits; ++e) {
    const auto at = [&] {
      return out.empty() ? 0
                         : static_cast<std::size_t>(
                               rng.uniformInt(0, static_cast<std::int64_t>(out.size()) - 1));
    };
    switch (rng.uniformInt(0, 5)) {
      case 0:
        if (!out.empty()) out[at()] ^= static_cast<std::uint8_t>(1U << rng.uniformInt(0, 7));
        break;
      case 1:
        out.insert(out.begin() + static_cast<std::ptrdiff_t>(at()), rng.byte());
        break;
      case 2:
        if (!out.empty()) out.erase(out.begin() + static_cast<std::ptrdiff_t>(at()));
        break;
      case 3:
        if (!out.empty()) out[at()] = rng.byte();
        break;
      case 4:
        out.resize(at());
        break;
      default: {
        const std::size_t from = other.empty()
                                     ? 0
                                     : static_cast<std::size_t>(rng.uniformInt(
                                           0, static_cast<std::int64_t>(other.size()) - 1));
        out.insert(out.begin() + static_cast<std::ptrdiff_t>(at()),
                   other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
    }
  }
  return out;
}

class Replay : public ::testing::TestWithParam<std::string> {};

TEST_P(Replay, SeedsRegressionsAndMutationsRunClean) {
  const auto& name = GetParam();
  const TargetFunction target = targets().at(name);
  static const Corpus corpus = seedCorpus(kRoot);
  ASSERT_TRUE(corpus.count(name)) << "no seeds for " << name;
  const auto& seeds = corpus.at(name);
  ASSERT_FALSE(seeds.empty()) << "no seeds for " << name;
  for (const auto& seed : seeds) target(seed.data(), seed.size());
  const fs::path regressions = kRoot / "tests" / "fuzz" / "regressions" / name;
  std::size_t kept = 0;
  if (fs::exists(regressions)) {
    for (const auto& e : fs::directory_iterator(regressions)) {
      const std::string input = readAll(e.path());
      SCOPED_TRACE(e.path().string());
      target(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
      ++kept;
    }
  }
  // The YAML loaders and the animated bee are slow per input; the byte
  // decoders are not.
  const bool slow = name.find("loader") != std::string::npos || name == "bee_line";
  Rng rng(std::hash<std::string>{}(name));
  for (int i = 0; i < (slow ? 300 : 3000); ++i) {
    const auto& a = seeds[static_cast<std::size_t>(
        rng.uniformInt(0, static_cast<std::int64_t>(seeds.size()) - 1))];
    const auto& b = seeds[static_cast<std::size_t>(
        rng.uniformInt(0, static_cast<std::int64_t>(seeds.size()) - 1))];
    const bytes::Bytes input = mutate(a, b, rng);
    target(input.data(), input.size());
  }
  RecordProperty("regressions", static_cast<int>(kept));
}

std::vector<std::string> targetNames() {
  std::vector<std::string> names;
  for (const auto& [name, f] : targets()) names.push_back(name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Fuzz, Replay, ::testing::ValuesIn(targetNames()),
                         [](const auto& target) { return target.param; });

TEST(Replay, EveryTargetIsHere) {
  const std::vector<std::string> want = {"asl_decoder",      "bee_line",       "bms_session",
                                         "bms_wire",         "capture_reader", "fob_decoder",
                                         "glove_decoder",    "iscan_decoder",  "motion_loader",
                                         "recording_reader", "rig_loader",     "scenario_loader"};
  EXPECT_EQ(targetNames(), want);
}

}  // namespace
}  // namespace director::fuzz
