// SPDX-License-Identifier: MIT
/// @file
/// @brief Body-data recordings (docs/bodydata-format.md) read the way RecordingReader reads a file,
///        in fragments. The first byte picks the fragment size. Invariants: what the decoder
///        buffers stays within one entry and one fragment; every entry read re-encodes to the same
///        frame; it ends once, cleanly, torn or damaged.
#include <algorithm>

#include "core/bms/recording.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::recording_reader_target {
using namespace ::director::bms;

DIRECTOR_FUZZ_TARGET(recording_reader) {
  fuzz::Input in(data, size);
  const std::size_t chunk = 1 + in.option() * 16;
  const bytes::ByteSpan file(in.rest(), in.restSize());
  RecordingDecoder decoder;
  std::size_t pos = 0;
  std::uint64_t entries = 0;
  for (;;) {
    RecordingEntry entry;
    const auto step = decoder.next(entry);
    if (step == RecordingDecoder::Step::NeedMore) {
      if (pos >= file.size()) {
        decoder.finish();
        continue;
      }
      const std::size_t n = std::min(chunk, file.size() - pos);
      decoder.feed(file.subspan(pos, n));
      pos += n;
      continue;
    }
    if (step == RecordingDecoder::Step::Entry) {
      ++entries;
      // The frame just read, byte for byte: one layout table both ways.
      const bytes::Bytes again = encodeEntry(entry.receivedAt, encode(entry.message));
      DIRECTOR_FUZZ_CHECK(again.size() <= decoder.offset());
      DIRECTOR_FUZZ_CHECK(
          std::equal(again.begin(), again.end(),
                     file.begin() + static_cast<std::ptrdiff_t>(decoder.offset() - again.size())));
      continue;
    }
    DIRECTOR_FUZZ_CHECK(step == RecordingDecoder::Step::End || decoder.problem());
    break;
  }
  DIRECTOR_FUZZ_CHECK(entries == decoder.entries());
  DIRECTOR_FUZZ_CHECK(decoder.offset() <= file.size());
  return 0;
}

}  // namespace director::fuzz::recording_reader_target
