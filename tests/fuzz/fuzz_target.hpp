// SPDX-License-Identifier: MIT
/// @file
/// @brief One definition of a fuzz target for two builds.
///
///   DIRECTOR_FUZZ_TARGET(name) { ... data, size ...; return 0; }
///
/// With DIRECTOR_LIBFUZZER (the `fuzz` preset: clang,
/// -fsanitize=fuzzer,address,undefined) the body is the program's
/// LLVMFuzzerTestOneInput, one program per target (fuzz_<name>). Without
/// it (the default and sanitizer presets) the body registers itself with
/// the replay test (replay_test.cpp), which runs every target over its
/// seeds, its regression inputs (tests/fuzz/regressions/<name>/) and a few
/// thousand mutations in every CI run. A target checks its invariants with
/// DIRECTOR_FUZZ_CHECK, which aborts: a crash for libFuzzer and a failed
/// test for the replay.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace director::fuzz {

using TargetFunction = int (*)(const std::uint8_t* data, std::size_t size);

/// Every target linked into this program, by name.
inline std::map<std::string, TargetFunction>& targets() {
  static std::map<std::string, TargetFunction> all;
  return all;
}

inline bool registerTarget(const char* name, TargetFunction f) {
  targets()[name] = f;
  return true;
}

/// The input split as the targets read it: the first bytes choose options
/// (formats, chunk sizes), the rest is the stream.
class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  /// The next option byte (0 when the input is used up).
  std::uint8_t option() { return pos_ < size_ ? data_[pos_++] : 0; }
  [[nodiscard]] const std::uint8_t* rest() const { return data_ + pos_; }
  [[nodiscard]] std::size_t restSize() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Feeds `stream` to a resynchronising decoder (feed(bytes, frames)) in
/// pieces of `chunk` bytes; the frames it yields.
template <class Decoder, class Frame>
std::vector<Frame> feedInChunks(Decoder& d, std::span<const std::uint8_t> stream,
                                std::size_t chunk) {
  std::vector<Frame> frames;
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk)
    d.feed(stream.subspan(pos, std::min(chunk, stream.size() - pos)), frames);
  return frames;
}

}  // namespace director::fuzz

#define DIRECTOR_FUZZ_CHECK(condition)                                                            \
  do {                                                                                            \
    if (!(condition)) {                                                                           \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                               \
    }                                                                                             \
  } while (false)

#if defined(DIRECTOR_LIBFUZZER)
#define DIRECTOR_FUZZ_TARGET(name)                                                    \
  static int directorFuzz_##name(const std::uint8_t* data, std::size_t size);         \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return directorFuzz_##name(data, size);                                           \
  }                                                                                   \
  static int directorFuzz_##name(const std::uint8_t* data, std::size_t size)
#else
#define DIRECTOR_FUZZ_TARGET(name)                                            \
  static int directorFuzz_##name(const std::uint8_t* data, std::size_t size); \
  [[maybe_unused]] static const bool directorFuzzRegistered_##name =          \
      ::director::fuzz::registerTarget(#name, &directorFuzz_##name);          \
  static int directorFuzz_##name(const std::uint8_t* data, std::size_t size)
#endif
