// SPDX-License-Identifier: MIT
/// @file
/// @brief ASL Serial Out 12-byte records (spec eyetracker.md §3): the field table, the §3.4 worked
///        example as golden bytes at every chunk size, the §3.2 packing rule, round trips over
///        every field's range, resynchronisation (§3.5), and the asl.c bugs of §6 (pitfalls 11,
///        12) that ours lacks.
#include "drivers/eyetracker/asl.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/random.hpp"
#include "drivers/eyetracker/sample.hpp"
#include "tests/drivers/eyetracker/chunked.hpp"

namespace director::eye {
namespace {

using bytes::Bytes;
using testing::concat;

std::vector<AslFrame> feedChunked(AslDecoder& d, const Bytes& stream, std::size_t chunk) {
  return testing::feedChunked<AslDecoder, AslFrame>(d, stream, chunk);
}

const AslRecord kExample{1234, 180, 0, -523, 1021};                                 // §3.4
const Bytes kExampleWire = *bytes::fromHex("80 04 52 00 34 00 7D 54 75 03 7D 05");  // §3.4

std::vector<AslRecord> distinctRecords(int n) {
  std::vector<AslRecord> out;
  for (int k = 0; k < n; ++k) {
    out.push_back(AslRecord{static_cast<std::uint16_t>(100 + k), static_cast<std::int16_t>(180 + k),
                            0, static_cast<std::int16_t>(-500 + 3 * k),
                            static_cast<std::int16_t>(900 - 5 * k)});
  }
  return out;
}

Bytes streamOf(const std::vector<AslRecord>& records) {
  Bytes out;
  for (const auto& r : records) encodeAslRecord(r, out);
  return out;
}

TEST(AslTable, FieldsCoverLogicalBytesOneToNineOnce) {
  std::array<int, kAslLogicalLength> owner{};
  for (const AslFieldInfo& f : kAslFields) {
    for (std::size_t i = 0; i < f.size; ++i) ++owner[f.logicalOffset + i];
  }
  EXPECT_EQ(owner[0], 0);  // L0 is the header
  for (std::size_t i = 1; i < kAslLogicalLength; ++i) EXPECT_EQ(owner[i], 1) << i;
  // Every field's accessor pair round-trips through the record.
  for (const AslFieldInfo& f : kAslFields) {
    AslRecord r;
    f.set(r, 77);
    EXPECT_EQ(f.get(r), 77) << f.name;
  }
}

TEST(AslGolden, WorkedExampleEncodesToTheSpecBytes) {
  EXPECT_EQ(bytes::toHex(encodeAslRecord(kExample)), bytes::toHex(kExampleWire));
  EXPECT_EQ(decodeAslRecord(kExampleWire), kExample);
}

TEST(AslGolden, WorkedExampleDecodesAtEveryChunkSize) {
  const Bytes stream = concat({kExampleWire, kExampleWire, kExampleWire});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    AslDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), 3u) << chunk;
    for (const auto& f : frames) EXPECT_EQ(f.record, kExample);
    EXPECT_EQ(d.counters().bytesDiscarded, 0u);
    EXPECT_EQ(d.counters().locks, 1u);
    const EyeSample s = sampleFromAsl(frames[0].record);
    EXPECT_EQ(s.frameNumber, 1234);
    EXPECT_EQ(s.pupilDiameter, 180.0);
    ASSERT_TRUE(s.pointOfGaze);
    EXPECT_EQ(s.pointOfGaze->h, -523.0);
    EXPECT_EQ(s.pointOfGaze->v, 1021.0);
    EXPECT_EQ(s.gazeSignal(), s.pointOfGaze);
  }
}

TEST(AslPacking, TheGeneralRuleAlsoGivesTheOldTenByteRecord) {
  // §3.2 [INFERRED]: 8 logical bytes (the pre-2007 record) -> 10 on the wire.
  EXPECT_EQ(aslWireLength(8), 10u);
  const std::array<std::uint8_t, 8> logical{0x80, 0xFF, 0x01, 0x80, 0x7F, 0x00, 0xAA, 0x55};
  Bytes wire;
  aslPack(logical, wire);
  ASSERT_EQ(wire.size(), 10u);
  EXPECT_EQ(bytes::toHex(wire), "80 7F 01 00 7F 00 2A 4A 55 00");
  std::array<std::uint8_t, 8> back{};
  ASSERT_TRUE(aslUnpack(wire, back));
  EXPECT_EQ(back, logical);
  for (std::size_t i = 1; i < wire.size(); ++i) EXPECT_EQ(wire[i] & 0x80, 0) << i;
}

TEST(AslPacking, MalformedRecordsAreRejectedByEachSanityRule) {
  // §3.3 sanity rules: header 0x80, data < 0x80, (b7 & 0x81) == 0, b11 < 0x08.
  auto broken = [](std::size_t at, std::uint8_t value) {
    Bytes b = kExampleWire;
    b[at] = value;
    return b;
  };
  EXPECT_FALSE(decodeAslRecord(broken(0, 0x81)));
  EXPECT_FALSE(decodeAslRecord(broken(3, 0x80)));
  EXPECT_FALSE(decodeAslRecord(broken(7, 0x55)));   // bit 0 of collector 1
  EXPECT_FALSE(decodeAslRecord(broken(7, 0xD4)));   // bit 7 of collector 1
  EXPECT_FALSE(decodeAslRecord(broken(11, 0x0D)));  // bit 3 of collector 2
  EXPECT_FALSE(decodeAslRecord(Bytes(kExampleWire.begin(), kExampleWire.end() - 1)));
  EXPECT_TRUE(decodeAslRecord(broken(11, 0x07)));
}

TEST(AslRoundTrip, EdgeValuesOfEveryField) {
  for (const AslFieldInfo& f : kAslFields) {
    const std::int32_t lo = f.isSigned ? (f.size == 2 ? -32768 : -128) : 0;
    const std::int32_t hi = f.isSigned ? (f.size == 2 ? 32767 : 127) : (f.size == 2 ? 65535 : 255);
    for (std::int32_t v : {lo, lo + 1, -1, 0, 1, 0x7F, 0x80, 0xFF, 0x100, 0x7FFF, hi - 1, hi}) {
      if (v < lo || v > hi) continue;
      AslRecord r = kExample;
      f.set(r, v);
      const Bytes wire = encodeAslRecord(r);
      ASSERT_EQ(wire.size(), kAslRecordLength);
      for (std::size_t i = 1; i < wire.size(); ++i) ASSERT_EQ(wire[i] & 0x80, 0);
      const auto back = decodeAslRecord(wire);
      ASSERT_TRUE(back) << f.name << " " << v;
      EXPECT_EQ(f.get(*back), v) << f.name;
      EXPECT_EQ(*back, r);
    }
  }
}

TEST(AslRoundTrip, HundredThousandRandomRecordsThroughTheDecoder) {
  // §3.4 checked 100 000 random records with an independent script.
  Rng rng(34);
  std::vector<AslRecord> records;
  Bytes stream;
  for (int k = 0; k < 100'000; ++k) {
    AslRecord r;
    for (const AslFieldInfo& f : kAslFields) {
      f.set(r, static_cast<std::int32_t>(rng.uniformInt(0, f.size == 2 ? 65535 : 255)));
    }
    records.push_back(r);
    encodeAslRecord(r, stream);
  }
  AslDecoder d;
  std::vector<AslFrame> out;
  d.feed(stream, out);
  ASSERT_EQ(out.size(), records.size());
  for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k].record, records[k]) << k;
  EXPECT_EQ(d.counters().bytesDiscarded, 0u);
}

// --- asl.c's known bugs (§6) --------------------------------------------------------

TEST(AslKnownBugs, Pitfall11ValuesAsl_cDropsAreValidRecords) {
  // asl.c silently drops records whose pupil high byte or byte 5 is
  // non-zero, and (before 2006) negative gaze values.
  const std::vector<AslRecord> records{
      {1, 300, 0, 10, 10},     // pupil >= 256
      {2, 180, 5, 10, 10},     // byte 5 non-zero
      {3, 180, 0, -1, -2000},  // negative gaze
      {4, 32767, 0xFF, -32768, 32767},
  };
  const Bytes stream = streamOf(records);
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    AslDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), records.size()) << chunk;
    for (std::size_t i = 0; i < records.size(); ++i) EXPECT_EQ(frames[i].record, records[i]);
  }
  EXPECT_EQ(sampleFromAsl(records[1]).aslItem5, 5);
}

TEST(AslKnownBugs, Pitfall12TheNewestRecordIsNotHeldForTheNextHeader) {
  // asl.c accepts a record only once the next header arrives. Once locked,
  // ours delivers each record when its last byte arrives; strict mode
  // (asl.c's rule) is available and behaves as documented.
  const auto records = distinctRecords(3);
  const Bytes stream = streamOf(records);
  AslDecoder d;
  std::vector<AslFrame> out;
  d.feed(bytes::ByteSpan(stream.data(), 24), out);
  // The first is confirmed by the second's header; the second is delivered
  // at its own last byte, with nothing after it yet.
  EXPECT_EQ(out.size(), 2u);
  d.feed(bytes::ByteSpan(stream.data() + 24, 12), out);
  EXPECT_EQ(out.size(), 3u);

  AslDecoder strict(AslDecoderOptions{.confirmEveryRecord = true});
  out.clear();
  strict.feed(stream, out);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(strict.pending(), 12u);
}

TEST(AslKnownBugs, Pitfall12ALargeReadIsDecodedNotDiscardedAsOverflow) {
  // asl.c discards everything buffered when a read fills its buffer.
  const auto records = distinctRecords(5000);
  const Bytes stream = streamOf(records);
  AslDecoder d;
  std::vector<AslFrame> out;
  d.feed(stream, out);
  EXPECT_EQ(out.size(), records.size());
  EXPECT_EQ(d.counters().bytesDiscarded, 0u);
}

// --- resynchronisation (§3.5) --------------------------------------------------------

TEST(AslResync, StartingAtEveryOffsetLocksOnTheNextRecord) {
  const auto records = distinctRecords(5);
  const Bytes stream = streamOf(records);
  for (std::size_t offset = 1; offset < kAslRecordLength; ++offset) {
    const Bytes cut(stream.begin() + static_cast<std::ptrdiff_t>(offset), stream.end());
    for (std::size_t chunk = 1; chunk <= cut.size(); chunk += 5) {
      AslDecoder d;
      const auto frames = feedChunked(d, cut, chunk);
      ASSERT_EQ(frames.size(), 4u) << offset << "/" << chunk;
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(frames[i].record, records[i + 1]);
      EXPECT_EQ(d.counters().bytesDiscarded, kAslRecordLength - offset);
    }
  }
}

TEST(AslResync, ALostByteIsDetectedWhenTheNextHeaderArrives) {
  const auto records = distinctRecords(6);
  Bytes stream = streamOf(records);
  stream.erase(stream.begin() + 2 * 12 + 4);
  for (std::size_t chunk = 1; chunk <= 13; ++chunk) {
    AslDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    // 0, 1; 2 lost; 3 confirmed by 4; 4, 5.
    ASSERT_EQ(frames.size(), 5u) << chunk;
    const std::vector<std::size_t> expected{0, 1, 3, 4, 5};
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(frames[i].record, records[expected[i]]);
    EXPECT_EQ(d.counters().resyncs, 1u);
    EXPECT_EQ(d.counters().bytesDiscarded, 11u);
  }
}

TEST(AslResync, GarbageWithBit7SetBetweenRecordsIsSkipped) {
  const auto records = distinctRecords(4);
  const Bytes stream = concat({encodeAslRecord(records[0]), encodeAslRecord(records[1]),
                               *bytes::fromHex("95 80 11 FF 22"), encodeAslRecord(records[2]),
                               encodeAslRecord(records[3])});
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    AslDecoder d;
    const auto frames = feedChunked(d, stream, chunk);
    ASSERT_EQ(frames.size(), 4u) << chunk;
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(frames[i].record, records[i]);
    EXPECT_EQ(d.counters().bytesDiscarded, 5u);
    EXPECT_EQ(d.counters().resyncs, 1u);
  }
}

TEST(AslSample, PupilZeroIsLossOfTrack) {
  // Our choice (§8 q3): no pupil, no track.
  const EyeSample lost = sampleFromAsl(AslRecord{7, 0, 0, 0, 0});
  EXPECT_TRUE(lost.lossOfTrack);
  EXPECT_FALSE(lost.pointOfGaze);
  EXPECT_EQ(lost.frameNumber, 7);
  EXPECT_FALSE(sampleFromAsl(AslRecord{7, 1, 0, 0, 0}).lossOfTrack);
}

}  // namespace
}  // namespace director::eye
