// SPDX-License-Identifier: MIT
/// @file
/// @brief The ISCAN host decoder. Option bytes pick the channel layout, the confirmation rule and
///        the fragmenting; the rest is the stream. Invariants: the books balance (every byte fed is
///        in a record, discarded or pending); no word is one the device cannot send (a high byte of
///        0x44, §2.7).
#include <algorithm>
#include <vector>

#include "drivers/eyetracker/iscan.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::iscan_decoder_target {
using namespace ::director::eye;

DIRECTOR_FUZZ_TARGET(iscan_decoder) {
  fuzz::Input in(data, size);
  const std::uint8_t option = in.option();
  const std::size_t chunk = 1 + in.option() % 32;
  std::vector<IscanParameter> channels;
  for (std::size_t i = 0; i < 1 + option % kIscanMaxChannels; ++i)
    channels.push_back(kIscanParameters[(option / 13 + i) % kIscanParameters.size()].id);
  auto layout = IscanLayout::make(channels, nullptr);
  if (!layout) layout = IscanLayout();
  IscanDecoder d(*layout, {(option & 0x80) != 0});
  const auto frames = fuzz::feedInChunks<IscanDecoder, IscanFrame>(
      d, bytes::ByteSpan(in.rest(), in.restSize()), chunk);
  const auto& c = d.counters();
  DIRECTOR_FUZZ_CHECK(c.bytesFed ==
                      c.records * layout->packetLength() + c.bytesDiscarded + d.pending());
  DIRECTOR_FUZZ_CHECK(frames.size() == c.records);
  for (const auto& f : frames) {
    for (std::uint16_t w : f.packet.values()) DIRECTOR_FUZZ_CHECK(!iscanWordIsImpossible(w));
  }
  return 0;
}

}  // namespace director::fuzz::iscan_decoder_target
