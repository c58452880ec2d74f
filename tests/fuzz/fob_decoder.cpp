// SPDX-License-Identifier: MIT
/// @file
/// @brief libFuzzer target for the Flock of Birds host decoder and the device-side command parser.
///        The first input byte picks the expected record shape and the fragmenting; the rest is
///        the byte stream. Invariant: every byte is a record, a reply, discarded, or held in one
///        partial record.
#include <algorithm>

#include "drivers/flock_of_birds/codec.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::fob_decoder_target {
using namespace ::director::fob;

DIRECTOR_FUZZ_TARGET(fob_decoder) {
  if (size < 2) return 0;
  const std::uint8_t control = data[0];
  bytes::ByteSpan stream(data + 1, size - 1);
  const Format format = recordLayouts()[control % recordLayouts().size()].format;
  const RecordShape shape{format, (control & 0x08) != 0, (control & 0x10) != 0,
                          (control & 0x20) != 0};
  RecordDecoder decoder;
  decoder.setExpected({{shape, 2}, {shape, 3}});
  const std::size_t chunk = 1 + (control >> 6) * 7;
  std::uint64_t accounted = 0;
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
    if ((pos / chunk) % 17 == 5) decoder.expectReply(1 + pos % 14);
    const std::size_t n = std::min(chunk, stream.size() - pos);
    for (const DecodeEvent& e : decoder.feed(stream.subspan(pos, n), kTimeZero)) {
      if (e.kind == DecodeEvent::Kind::Record) accounted += e.record.shape.length();
      if (e.kind == DecodeEvent::Kind::Reply) accounted += e.reply.size();
    }
  }
  decoder.cancelReply();
  const DecoderCounters& c = decoder.counters();
  DIRECTOR_FUZZ_CHECK(accounted + c.bytesDiscarded <= c.bytesIn);
  DIRECTOR_FUZZ_CHECK(accounted + c.bytesDiscarded + kMaxRecordBytes >= c.bytesIn);
  CommandParser parser(static_cast<AddressingMode>(control % 2));
  for (const auto& item : parser.feed(stream)) {
    DIRECTOR_FUZZ_CHECK(item.command.length <= item.command.data.size());
  }
  return 0;
}

}  // namespace director::fuzz::fob_decoder_target
