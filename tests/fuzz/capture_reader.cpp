// SPDX-License-Identifier: MIT
/// @file
/// @brief Capture files (docs/capture-format.md) as `director capture show` reads them: decode,
///        coalesce, format. Invariants: a decoded capture re-encodes to the bytes it was read from,
///        up to where it stopped; the text printed holds no control byte but its newlines.
#include <algorithm>

#include "core/capture/capture.hpp"
#include "core/framing.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::capture_reader_target {

DIRECTOR_FUZZ_TARGET(capture_reader) {
  const bytes::ByteSpan file(data, size);
  std::string error;
  auto capture = capture::decode(file, &error);
  if (!capture) return 0;
  // The header is re-encoded in its own key order, so compare the events:
  // every event read is its frame's bytes again, from just after the header.
  bytes::Bytes events;
  for (const auto& e : capture->events) capture::appendEvent(events, e);
  const std::size_t start = capture::kMagic.size() + framing::kFrameOverhead +
                            bytes::getU32LE(file, capture::kMagic.size());
  DIRECTOR_FUZZ_CHECK(start + events.size() <= file.size());
  DIRECTOR_FUZZ_CHECK(std::equal(events.begin(), events.end(), file.begin() + start));
  DIRECTOR_FUZZ_CHECK(capture->problem || start + events.size() == file.size());
  for (const std::string& text :
       {capture::formatCapture(*capture, true),
        capture::formatCapture(
            {capture->header, capture::coalesce(capture->events, std::chrono::microseconds(200)),
             capture->problem, capture->damaged},
            false)}) {
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      DIRECTOR_FUZZ_CHECK(u >= 0x20 || c == '\n');
      DIRECTOR_FUZZ_CHECK(u != 0x7F);
    }
  }
  return 0;
}

}  // namespace director::fuzz::capture_reader_target
