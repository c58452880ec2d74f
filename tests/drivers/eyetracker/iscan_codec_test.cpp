// SPDX-License-Identifier: MIT
/// @file
/// @brief ISCAN Raw Binary codec (spec eyetracker.md §2): the channel table, the §2.8 worked
///        example as golden bytes at every chunk size, round trips over each channel's range, host
///        bytes, and one test per known driver bug of §2.7 / §6 proving this decoder does not have
///        it.
#include "drivers/eyetracker/iscan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/random.hpp"
#include "drivers/eyetracker/sample.hpp"
#include "tests/drivers/eyetracker/chunked.hpp"

namespace director::eye {
namespace {

using bytes::Bytes;
using testing::concat;

std::vector<IscanFrame> feedChunked(IscanDecoder& d, const Bytes& stream, std::size_t chunk) {
  return testing::feedChunked<IscanDecoder, IscanFrame>(d, stream, chunk);
}

IscanPacket packetOf(std::initializer_list<std::uint16_t> words) {
  IscanPacket p;
  for (std::uint16_t w : words) p.words[p.count++] = w;
  return p;
}

IscanPacket packetFromValues(const IscanLayout& layout, std::initializer_list<double> values) {
  IscanPacket p;
  std::size_t i = 0;
  for (double v : values) {
    p.words[i] = iscanWordFromValue(layout.channels()[i], v);
    ++i;
  }
  p.count = static_cast<std::uint8_t>(i);
  return p;
}

/// `n` distinct, valid 4-channel packets.
std::vector<IscanPacket> distinctPackets(int n, std::uint16_t base = 1000) {
  std::vector<IscanPacket> out;
  for (int k = 0; k < n; ++k) {
    const auto w = static_cast<std::uint16_t>(base + 7 * k);
    out.push_back(packetOf({w, static_cast<std::uint16_t>(w + 1), static_cast<std::uint16_t>(w + 2),
                            static_cast<std::uint16_t>(w + 3)}));
  }
  return out;
}

Bytes streamOf(const std::vector<IscanPacket>& packets) {
  Bytes out;
  for (const auto& p : packets) encodeIscanPacket(p, out);
  return out;
}

const Bytes kWorkedExample = *bytes::fromHex("44 44 03 0A B5 04 C4 09 9C 04");  // §2.8
const Bytes kLossOfTrack = *bytes::fromHex("44 44 00 00 00 00 00 00 00 00");    // §2.8

// --- the table ------------------------------------------------------------------

TEST(IscanTable, EveryParameterHasOneRowWithAUniqueNameAndASafeRange) {
  std::set<std::string_view> names;
  for (const IscanParameterInfo& info : kIscanParameters) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(&iscanParameterInfo(info.id), &info);
    EXPECT_EQ(parseIscanParameter(info.name), info.id);
    EXPECT_LE(info.maxWord, kIscanMaxWord) << info.name;  // §4 clamp
    EXPECT_LT(info.minWord, info.maxWord);
    // §2.7: no word in range may have a high byte of 0x44.
    for (std::int32_t w = info.minWord; w <= info.maxWord; w += 1) {
      ASSERT_FALSE(iscanWordIsImpossible(static_cast<std::uint16_t>(w))) << info.name << " " << w;
    }
  }
  EXPECT_EQ(names.size(), 8u);
  EXPECT_FALSE(parseIscanParameter("pupil"));
}

TEST(IscanTable, ScalingIsTenthsOfAPixelAndSerIn0IsRaw) {
  // §2.3: binary word = value x 10.
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PupilH, 256.3), 2563);
  EXPECT_DOUBLE_EQ(iscanValueFromWord(IscanParameter::PupilH, 2563), 256.3);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::SerIn0, 17), 17);
  EXPECT_DOUBLE_EQ(iscanValueFromWord(IscanParameter::SerIn0, 17), 17.0);
}

TEST(IscanTable, EncodingClampsToTheSpecRange) {
  // §4: clamped to 0..0x43FF for position channels.
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PupilH, 2000.0), 0x43FF);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PupilH, -5.0), 0);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PupilH, std::nan("")), 0);
  // Our signed P-CR (see the table): two's complement, same upper clamp.
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PcrH, -5.0), 0xFFCE);
  EXPECT_DOUBLE_EQ(iscanValueFromWord(IscanParameter::PcrH, 0xFFCE), -5.0);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PcrH, 1e9), 0x43FF);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::PcrH, -1e9), 0x8000);
  EXPECT_EQ(iscanWordFromValue(IscanParameter::SerIn0, 300), 127);
}

TEST(IscanTable, EveryWordOfEveryChannelRoundTrips) {
  for (const IscanParameterInfo& info : kIscanParameters) {
    for (std::int32_t w = info.minWord; w <= info.maxWord; ++w) {
      const auto word = static_cast<std::uint16_t>(w);
      const double value = iscanValueFromWord(info.id, word);
      ASSERT_EQ(iscanWordFromValue(info.id, value), word) << info.name << " " << w;
    }
  }
}

TEST(IscanLayoutTest, DefaultParseAndErrors) {
  const IscanLayout def;
  EXPECT_EQ(def.toString(), "pupil_h,pupil_v,cr_h,cr_v");  // §4 default
  EXPECT_EQ(def.packetLength(), 10u);                      // §2.3: 2 + 2N
  Status error;
  const auto parsed = IscanLayout::parse("pupil_h, pupil_v ,pupil_diameter", &error);
  ASSERT_TRUE(parsed) << error.toString();
  EXPECT_EQ(parsed->packetLength(), 8u);
  EXPECT_EQ(parsed->indexOf(IscanParameter::PupilDiameter), 2u);
  EXPECT_FALSE(parsed->indexOf(IscanParameter::CrH));

  EXPECT_FALSE(IscanLayout::parse("pupil_h,pupil_x", &error));
  EXPECT_NE(error.reason().find("pupil_x"), std::string::npos);
  EXPECT_FALSE(IscanLayout::parse("pupil_h,pupil_h", &error));
  EXPECT_NE(error.reason().find("twice"), std::string::npos);
  EXPECT_FALSE(IscanLayout::parse("", &error));
  EXPECT_FALSE(IscanLayout::make({}, &error));
  std::vector<IscanParameter> thirteen(13, IscanParameter::PupilH);
  EXPECT_FALSE(IscanLayout::make(thirteen, &error));
  EXPECT_NE(error.reason().find("12"), std::string::npos);
}

// --- golden vectors (§2.8, §4 test vectors) ------------------------------------------

TEST(IscanGolden, WorkedExampleEncodesToTheSpecBytes) {
  const IscanLayout layout;
  const IscanPacket p = packetFromValues(layout, {256.3, 120.5, 250.0, 118.0});
  EXPECT_EQ(bytes::toHex(encodeIscanPacket(p)), bytes::toHex(kWorkedExample));
  EXPECT_EQ(bytes::toHex(encodeIscanPacket(packetOf({0, 0, 0, 0}))), bytes::toHex(kLossOfTrack));
}

TEST(IscanGolden, WorkedExampleDecodesAtEveryChunkSize) {
  const IscanLayout layout;
  const Bytes stream = concat({kWorkedExample, kWorkedExample, kLossOfTrack, kWorkedExample});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    IscanDecoder d(layout);
    const auto frames = feedChunked(d, stream, chunk);
    // The first packet is confirmed by the second header (§2.7 step 3);
    // once locked every packet is delivered as soon as it is complete.
    ASSERT_EQ(frames.size(), 4u);
    EXPECT_EQ(d.counters().records, 4u);
    EXPECT_EQ(d.counters().bytesDiscarded, 0u);
    EXPECT_EQ(d.counters().resyncs, 0u);
    EXPECT_EQ(d.counters().locks, 1u);
    EXPECT_EQ(d.pending(), 0u);

    const EyeSample s = sampleFromIscan(layout, frames[0].packet);
    ASSERT_TRUE(s.pupil && s.cornealReflection && s.pupilMinusCr);
    EXPECT_DOUBLE_EQ(s.pupil->h, 256.3);
    EXPECT_DOUBLE_EQ(s.pupil->v, 120.5);
    EXPECT_DOUBLE_EQ(s.cornealReflection->h, 250.0);
    EXPECT_DOUBLE_EQ(s.cornealReflection->v, 118.0);
    EXPECT_NEAR(s.pupilMinusCr->h, 6.3, 1e-9);  // §2.8: P-CR = (+6.3, +2.5)
    EXPECT_NEAR(s.pupilMinusCr->v, 2.5, 1e-9);
    // §2.8: pype's derived values x = P_H - CR_H + 4096 = 4159, y = 4121.
    EXPECT_EQ(frames[0].packet.words[0] - frames[0].packet.words[2] + 4096, 4159);
    EXPECT_EQ(frames[0].packet.words[1] - frames[0].packet.words[3] + 4096, 4121);

    const EyeSample lost = sampleFromIscan(layout, frames[2].packet);
    EXPECT_TRUE(lost.lossOfTrack);
    EXPECT_FALSE(lost.pupil);
    EXPECT_FALSE(lost.gazeSignal());
  }
}

TEST(IscanGolden, DataByte0x44EdgeCase) {
  // §2.8: 32.4 px = 324 = 0x0144 -> wire bytes 44 01.
  const IscanLayout layout;
  const IscanPacket p = packetFromValues(layout, {32.4, 120.5, 250.0, 118.0});
  const Bytes wire = encodeIscanPacket(p);
  EXPECT_EQ(bytes::toHex(wire), "44 44 44 01 B5 04 C4 09 9C 04");
  for (std::size_t chunk = 1; chunk <= 30; ++chunk) {
    IscanDecoder d(layout);
    const auto frames = feedChunked(d, concat({wire, wire, wire}), chunk);
    ASSERT_EQ(frames.size(), 3u) << chunk;
    for (const auto& f : frames) EXPECT_EQ(f.packet, p);
    EXPECT_EQ(d.counters().bytesDiscarded, 0u);
  }
}

// --- known driver bugs (§2.7, §6): ours does not have them ------------------------------

TEST(IscanKnownBugs, Pitfall4PypeSwallowsEvery0x44DataByte) {
  // Every word's low byte is 0x44: pype's state machine takes each as a
  // header byte and shifts the packet.
  const IscanPacket p = packetOf({0x0144, 0x0244, 0x0344, 0x0444});
  const Bytes wire = encodeIscanPacket(p);
  ASSERT_EQ(bytes::toHex(wire), "44 44 44 01 44 02 44 03 44 04");
  const Bytes stream = concat({wire, wire, wire, wire});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    IscanDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), 4u) << chunk;
    for (const auto& f : frames) EXPECT_EQ(f.packet, p);
    EXPECT_EQ(d.counters().resyncs, 0u);
  }
}

TEST(IscanKnownBugs, Pitfall4PypeTakesALoneDAfterOtherBytesAsAHeader) {
  // pype leaves "last byte was D" set across non-D bytes, so `44 17 44`
  // starts a packet for it. Lone 0x44 bytes amid noise must not.
  const auto packets = distinctPackets(3);
  const Bytes noise = *bytes::fromHex("44 17 44 03 0A 44 00 44 B5 04 C4 09 44 9C 04");
  const Bytes stream = concat({noise, streamOf(packets)});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    IscanDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), 3u) << chunk;
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].packet, packets[i]);
    EXPECT_EQ(d.counters().bytesDiscarded, noise.size());
  }
}

TEST(IscanKnownBugs, Pitfall3And5StartingAtAnyOffsetLocksWithinOnePacket) {
  // MWorks reads aligned words (an odd start never realigns); pype2's
  // 2000-era reader only works with the header at buffer index 0. Ours
  // hunts at any alignment: start at every offset of the first packet.
  const auto packets = distinctPackets(6);
  const Bytes stream = streamOf(packets);
  for (std::size_t offset = 1; offset < 10; ++offset) {
    const Bytes cut(stream.begin() + static_cast<std::ptrdiff_t>(offset), stream.end());
    for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{7}, cut.size()}) {
      SCOPED_TRACE("offset " + std::to_string(offset) + " chunk " + std::to_string(chunk));
      IscanDecoder d;
      const auto frames = feedChunked(d, cut, chunk);
      ASSERT_EQ(frames.size(), 5u);
      for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(frames[i].packet, packets[i + 1]);
      EXPECT_EQ(d.counters().bytesDiscarded, 10 - offset);
      EXPECT_EQ(d.counters().records * 10 + d.counters().bytesDiscarded + d.pending(),
                d.counters().bytesFed);
    }
  }
}

TEST(IscanKnownBugs, StartingOneByteOffBeforeAFirstDataByteOf0x44) {
  // §2.7: the stream holds `44 44 44`; starting one byte late leaves
  // `44 44` made of the second header byte and the data byte. The earliest
  // pair is then wrong; the impossible-word check and confirmation reject it.
  const IscanPacket p0 = packetOf({0x0144, 1205, 2500, 1180});
  const IscanPacket p1 = packetOf({0x0244, 1206, 2501, 1181});
  const IscanPacket p2 = packetOf({0x0344, 1207, 2502, 1182});
  const Bytes stream = streamOf({p0, p1, p2});
  const Bytes cut(stream.begin() + 1, stream.end());
  ASSERT_EQ(cut[0], 0x44);
  ASSERT_EQ(cut[1], 0x44);
  for (std::size_t chunk = 1; chunk <= cut.size(); ++chunk) {
    IscanDecoder d;
    const auto frames = feedChunked(d, cut, chunk);
    ASSERT_EQ(frames.size(), 2u) << chunk;
    EXPECT_EQ(frames[0].packet, p1);
    EXPECT_EQ(frames[1].packet, p2);
    EXPECT_EQ(d.counters().candidatesRejected, 1u);
    EXPECT_EQ(d.counters().bytesDiscarded, 9u);
  }
}

TEST(IscanKnownBugs, Pitfall6ILabReturnsAStalePacketOrMinusOne) {
  // iLab returns the first packet found in up to 256 bytes (stale) and
  // (-1, -1) when a read holds no complete packet. Ours returns every
  // packet, in order, and nothing at all for an incomplete one.
  const auto packets = distinctPackets(4);
  const Bytes stream = streamOf(packets);
  IscanDecoder d;
  std::vector<IscanFrame> out;
  EXPECT_EQ(d.feed(bytes::ByteSpan(stream.data(), 35), out), 3u);  // three whole + half of one
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.back().packet, packets[2]);  // the newest complete packet is last
  EXPECT_EQ(d.feed(bytes::ByteSpan(stream.data() + 35, 4), out), 0u);  // still incomplete: nothing
  EXPECT_EQ(d.feed(bytes::ByteSpan(stream.data() + 39, 1), out), 1u);
  EXPECT_EQ(out.back().packet, packets[3]);
}

TEST(IscanKnownBugs, Pitfall5And8LossOfTrackNeedsEveryTrackingChannelZero) {
  // pype2's validity test checks channel 3 twice and never channel 4; pype
  // cannot tell a genuine 0.0 from lost track. Ours: all-zero only (§2.6).
  const IscanLayout layout;
  EXPECT_TRUE(iscanIsLossOfTrack(layout, packetOf({0, 0, 0, 0})));
  EXPECT_FALSE(iscanIsLossOfTrack(layout, packetOf({0, 0, 0, 1180})));  // channel 4 only
  EXPECT_FALSE(iscanIsLossOfTrack(layout, packetOf({0, 1205, 2500, 1180})));
  const EyeSample s = sampleFromIscan(layout, packetOf({0, 1205, 2500, 1180}));
  EXPECT_FALSE(s.lossOfTrack);
  ASSERT_TRUE(s.pupil);
  EXPECT_DOUBLE_EQ(s.pupil->h, 0.0);  // a genuine 0.0 reading
  // serin0 is the host's marker, not a tracking value.
  const auto withMarker = *IscanLayout::parse("pupil_h,pupil_v,serin0", nullptr);
  EXPECT_TRUE(iscanIsLossOfTrack(withMarker, packetOf({0, 0, 42})));
  EXPECT_EQ(sampleFromIscan(withMarker, packetOf({0, 0, 42})).marker, 42);
}

TEST(IscanKnownBugs, Pitfall2UnblankedChannelsAreDiagnosedNotMisread) {
  // The tracker sends 6 channels; the layout says 4. A fixed-length parser
  // breaks. Ours delivers nothing false and names the channel count.
  const auto six = *IscanLayout::parse("pupil_h,pupil_v,cr_h,cr_v,pupil_diameter,serin0", nullptr);
  Bytes stream;
  for (int k = 0; k < 8; ++k) {
    const auto w = static_cast<std::uint16_t>(1000 + k);
    encodeIscanPacket(packetOf({w, w, w, w, 400, 0}), stream);
  }
  IscanDecoder d;  // default 4-channel layout
  std::vector<IscanFrame> out;
  d.feed(stream, out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(d.locked());
  EXPECT_EQ(d.suspectedChannelCount(), 6u);
  EXPECT_EQ(d.counters().bytesDiscarded + d.pending(), stream.size());

  IscanDecoder right(six);
  right.feed(stream, out);
  EXPECT_EQ(out.size(), 8u);
  EXPECT_FALSE(right.suspectedChannelCount());
}

// --- resynchronisation ----------------------------------------------------------------

TEST(IscanResync, ALostByteInsideALockedPacketIsNeverDelivered) {
  // One byte lost inside packet 2: the next header's 0x44 lands in a high
  // byte (§2.7 step 2), so the damaged packet is rejected at once.
  const auto packets = distinctPackets(6);
  Bytes stream = streamOf(packets);
  stream.erase(stream.begin() + 2 * 10 + 5);
  for (std::size_t chunk = 1; chunk <= 12; ++chunk) {
    IscanDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    // 0 and 1 fine; 2 lost; 3 is hunted and confirmed by 4; 4 and 5 follow.
    ASSERT_EQ(frames.size(), 5u) << chunk;
    const std::vector<std::size_t> expected{0, 1, 3, 4, 5};
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].packet, packets[expected[i]]);
    }
    EXPECT_EQ(d.counters().resyncs, 1u);
    EXPECT_EQ(d.counters().locks, 2u);
    EXPECT_EQ(d.counters().bytesDiscarded, 9u);
  }
}

TEST(IscanResync, AnInsertedByteIsCaughtByTheNextHeaderAndByStrictMode) {
  const auto packets = distinctPackets(5);
  Bytes stream = streamOf(packets);
  stream.insert(stream.begin() + 2 * 10 + 5, 0x17);  // inside packet 2
  {
    // Default: packet 2 (damaged) is delivered, the next header check
    // drops the lock, packets 3 and 4 come back.
    IscanDecoder d;
    std::vector<IscanFrame> out;
    d.feed(stream, out);
    ASSERT_EQ(out.size(), 5u);
    EXPECT_NE(out[2].packet, packets[2]);
    EXPECT_EQ(out[3].packet, packets[3]);
    EXPECT_EQ(out[4].packet, packets[4]);
    EXPECT_EQ(d.counters().resyncs, 1u);
  }
  {
    // Strict (§2.7 step 3 on every packet): the damaged packet never goes
    // out; the last packet waits for a header that has not come.
    IscanDecoder d(IscanLayout{}, IscanDecoderOptions{.confirmEveryPacket = true});
    std::vector<IscanFrame> out;
    d.feed(stream, out);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].packet, packets[0]);
    EXPECT_EQ(out[1].packet, packets[1]);
    EXPECT_EQ(out[2].packet, packets[3]);
    EXPECT_EQ(d.pending(), 10u);
    for (const auto& f : out) EXPECT_NE(f.packet, packets[2]);
  }
}

TEST(IscanResync, StrictModeAtEveryChunkSizeDeliversAllButTheLast) {
  const auto packets = distinctPackets(5);
  const Bytes stream = streamOf(packets);
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    IscanDecoder d(IscanLayout{}, IscanDecoderOptions{.confirmEveryPacket = true});
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), 4u);
    EXPECT_EQ(d.pending(), 10u);
  }
}

TEST(IscanResync, FramesCarryTheArrivalOfTheirFirstAndLastByte) {
  const Bytes stream = concat({kWorkedExample, kWorkedExample});
  IscanDecoder d;
  std::vector<IscanFrame> out;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    d.feed(bytes::ByteSpan(&stream[i], 1), kTimeZero + std::chrono::milliseconds(i), out);
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].firstByte, kTimeZero + 0ms);
  EXPECT_EQ(out[0].lastByte, kTimeZero + 9ms);
  EXPECT_EQ(out[1].firstByte, kTimeZero + 10ms);
  EXPECT_EQ(out[1].lastByte, kTimeZero + 19ms);
}

TEST(IscanResync, ResetDiscardsPendingBytesAndLock) {
  IscanDecoder d;
  std::vector<IscanFrame> out;
  d.feed(concat({kWorkedExample, kWorkedExample,
                 Bytes(kWorkedExample.begin(), kWorkedExample.begin() + 4)}),
         out);
  EXPECT_TRUE(d.locked());
  d.reset();
  EXPECT_FALSE(d.locked());
  EXPECT_EQ(d.pending(), 0u);
  EXPECT_EQ(d.counters().bytesDiscarded, 4u);
  EXPECT_EQ(d.counters().resyncs, 1u);
}

TEST(IscanRoundTrip, RandomPacketsOverEveryLayoutSizeAndRange) {
  Rng rng(5);
  const std::vector<IscanParameter> all{IscanParameter::PupilH,        IscanParameter::PupilV,
                                        IscanParameter::CrH,           IscanParameter::CrV,
                                        IscanParameter::PupilDiameter, IscanParameter::PcrH,
                                        IscanParameter::PcrV,          IscanParameter::SerIn0};
  for (std::size_t n = 1; n <= all.size(); ++n) {
    const auto layout =
        *IscanLayout::make(std::vector<IscanParameter>(all.begin(), all.begin() + n), nullptr);
    std::vector<IscanPacket> packets;
    Bytes stream;
    for (int k = 0; k < 200; ++k) {
      IscanPacket p;
      p.count = static_cast<std::uint8_t>(n);
      for (std::size_t i = 0; i < n; ++i) {
        const IscanParameterInfo& info = iscanParameterInfo(layout.channels()[i]);
        p.words[i] = static_cast<std::uint16_t>(rng.uniformInt(info.minWord, info.maxWord));
      }
      packets.push_back(p);
      encodeIscanPacket(p, stream);
    }
    IscanDecoder d(layout);
    std::vector<IscanFrame> out;
    d.feed(stream, out);
    ASSERT_EQ(out.size(), packets.size()) << n;
    for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k].packet, packets[k]);
  }
}

// --- host bytes (§2.5) -----------------------------------------------------------------

TEST(IscanHostBytes, EveryByteIsClassified) {
  for (int v = 0; v < 256; ++v) {
    const auto b = static_cast<std::uint8_t>(v);
    const IscanHostByte h = classifyIscanHostByte(b);
    EXPECT_EQ(h.value, b);
    if (v < 0x80) {
      EXPECT_EQ(h.kind, IscanHostByte::Kind::Marker) << v;
      EXPECT_TRUE(checkIscanMarker(b));
    } else {
      EXPECT_FALSE(checkIscanMarker(b));
      const auto expected = (v == 0x84 || v == 0x80)   ? IscanHostByte::Kind::Start
                            : (v == 0x88 || v == 0x81) ? IscanHostByte::Kind::Stop
                                                       : IscanHostByte::Kind::UnknownCommand;
      EXPECT_EQ(h.kind, expected) << v;
    }
  }
  EXPECT_EQ(parseIscanCommandBytes("dqw"), kIscanCommandsDqw);
  EXPECT_EQ(parseIscanCommandBytes("80/81"), kIscanCommandsAlternate);
  EXPECT_FALSE(parseIscanCommandBytes("84"));
}

}  // namespace
}  // namespace director::eye
