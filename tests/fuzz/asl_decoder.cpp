// SPDX-License-Identifier: MIT
/// @file
/// @brief The ASL host decoder. An option byte picks the confirmation rule and the fragmenting; the
///        rest is the stream. Invariants: the books balance (every byte fed is in a record,
///        discarded or pending); a record survives a re-encoding.
#include <algorithm>
#include <vector>

#include "drivers/eyetracker/asl.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::asl_decoder_target {
using namespace ::director::eye;

DIRECTOR_FUZZ_TARGET(asl_decoder) {
  fuzz::Input in(data, size);
  const std::uint8_t option = in.option();
  const std::size_t chunk = 1 + option % 32;
  AslDecoder d({(option & 0x80) != 0});
  const auto frames =
      fuzz::feedInChunks<AslDecoder, AslFrame>(d, bytes::ByteSpan(in.rest(), in.restSize()), chunk);
  const auto& c = d.counters();
  DIRECTOR_FUZZ_CHECK(c.bytesFed == c.records * kAslRecordLength + c.bytesDiscarded + d.pending());
  DIRECTOR_FUZZ_CHECK(frames.size() == c.records);
  for (const auto& f : frames)
    DIRECTOR_FUZZ_CHECK(decodeAslRecord(encodeAslRecord(f.record)) == f.record);
  return 0;
}

}  // namespace director::fuzz::asl_decoder_target
