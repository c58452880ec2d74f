// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove host decoder under every expectation and record format, and the
///        device-side command decoder. Option bytes pick the format, the expectation and the
///        fragmenting; the rest is the stream. Invariants: every byte is in a frame, discarded or
///        held (boundedly); a record never carries a zero sensor byte (§4.1: zero is the frame
///        delimiter).
#include <algorithm>

#include "drivers/cyberglove/codec.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::glove_decoder_target {
using namespace ::director::glove;

DIRECTOR_FUZZ_TARGET(glove_decoder) {
  fuzz::Input in(data, size);
  const std::uint8_t format = in.option();
  const std::uint8_t expectation = in.option();
  const std::size_t chunk = 1 + in.option() % 64;
  HostDecoder d;
  if (format & 0x80) {
    d.setRecordFormat(RecordFormat{static_cast<std::uint8_t>(1 + format % 24), (format & 0x20) != 0,
                                   (format & 0x40) != 0});
  }
  const Expectation expectations[] = {Expectation::none(),         Expectation::setAck('T'),
                                      Expectation::query('V', 4),  Expectation::query('S', 1),
                                      Expectation::queryText('i'), Expectation::control(kStop),
                                      Expectation::ascii(),        Expectation::query('C', 44)};
  d.expect(expectations[expectation % 8]);
  std::vector<DecoderEvent> events;
  const bytes::ByteSpan stream(in.rest(), in.restSize());
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk) {
    d.feed(stream.subspan(pos, std::min(chunk, stream.size() - pos)), kTimeZero, events);
    const auto& c = d.counters();
    DIRECTOR_FUZZ_CHECK(c.bytesInFrames + c.bytesDiscarded <= c.bytesIn);
    DIRECTOR_FUZZ_CHECK(c.bytesIn - c.bytesInFrames - c.bytesDiscarded <= 8192 + 64);
    if ((pos / chunk) % 13 == 7) d.expect(expectations[(pos / chunk) % 8]);
  }
  d.expire(events);
  const auto& c = d.counters();
  DIRECTOR_FUZZ_CHECK(c.bytesInFrames + c.bytesDiscarded == c.bytesIn);
  for (const auto& e : events) {
    if (const auto* r = std::get_if<RecordEvent>(&e)) {
      for (std::uint8_t v : r->record.sensorValues()) DIRECTOR_FUZZ_CHECK(v != 0);
    }
  }
  CommandDecoder commands(1 + format % 24);
  std::vector<HostCommand> out;
  for (std::uint8_t b : stream) commands.feed(b, out);
  for (const auto& cmd : out) {
    DIRECTOR_FUZZ_CHECK(cmd.line.size() <= CommandDecoder::kMaxAsciiLine);
  }
  return 0;
}

}  // namespace director::fuzz::glove_decoder_target
