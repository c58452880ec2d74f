// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/framing.hpp: Append-only framed records.
#include "core/framing.hpp"

#include <gtest/gtest.h>

namespace director::framing {
namespace {

using bytes::Bytes;

TEST(Framing, Crc32MatchesTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32(bytes::ByteSpan(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xCBF43926u);
}

TEST(Framing, EveryTruncationPointYieldsTheCompleteFramesThenATornTail) {
  Bytes data;
  const std::vector<Bytes> payloads{{1, 2, 3}, {}, {9, 9, 9, 9, 9}};
  for (const auto& p : payloads) appendFrame(data, p);
  for (std::size_t cut = 0; cut <= data.size(); ++cut) {
    FrameReader reader(bytes::ByteSpan(data).first(cut));
    std::vector<Bytes> got;
    bytes::ByteSpan payload;
    FrameReader::Result r;
    while ((r = reader.next(payload)) == FrameReader::Result::Frame) got.emplace_back(payload.begin(), payload.end());
    // Complete frames before the cut are all there, nothing else.
    std::size_t expected = 0, end = 0;
    for (const auto& p : payloads) {
      end += kFrameOverhead + p.size();
      if (end <= cut) ++expected;
    }
    ASSERT_EQ(got.size(), expected) << "cut at " << cut;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], payloads[i]);
    const bool atBoundary = cut == 0 || cut == 11 || cut == 19 || cut == data.size();
    EXPECT_EQ(r, atBoundary ? FrameReader::Result::End : FrameReader::Result::TornTail) << "cut at " << cut;
  }
}

TEST(Framing, ATornTailSaysWhatTheFrameNeedsAndWhatIsLeft) {
  Bytes data;
  appendFrame(data, Bytes(310, 7));
  data.resize(317);
  FrameReader reader(data);
  bytes::ByteSpan payload;
  EXPECT_EQ(reader.next(payload), FrameReader::Result::TornTail);
  EXPECT_EQ(reader.problem(),
            "torn tail: the frame at offset 0 needs 318 bytes (a 310-byte payload, its length and "
            "CRC) and the file has only 317 left");
}

TEST(Framing, ALengthBeyondTheFormatsLimitIsCorruption) {
  Bytes data;
  appendFrame(data, Bytes(100, 1));
  FrameReader small(data, 99);
  bytes::ByteSpan payload;
  EXPECT_EQ(small.next(payload), FrameReader::Result::Corrupt);
  FrameReader enough(data, 100);
  EXPECT_EQ(enough.next(payload), FrameReader::Result::Frame);
}

TEST(Framing, DamageInTheMiddleIsCorruptNotTorn) {
  Bytes data;
  appendFrame(data, Bytes{1, 2, 3});
  appendFrame(data, Bytes{4, 5, 6});
  data[5] ^= 0xFF;  // a payload byte of the first frame
  FrameReader reader(data);
  bytes::ByteSpan payload;
  EXPECT_EQ(reader.next(payload), FrameReader::Result::Corrupt);
  EXPECT_NE(reader.problem().find("CRC"), std::string::npos);
}

TEST(Framing, TextHeadersRoundTripAndIgnoreFreeText) {
  const TextHeader header{{"rig", "thesis"}, {"subject", "a: b"}, {"source", ""}};
  const Bytes text = encodeTextHeader(header);
  EXPECT_EQ(std::string(text.begin(), text.end()), "rig: thesis\nsource: \nsubject: a: b\n");
  EXPECT_EQ(parseTextHeader(text), header);
  const std::string extra = "free text line\nkey: value";
  EXPECT_EQ(parseTextHeader(bytes::ByteSpan(reinterpret_cast<const std::uint8_t*>(extra.data()), extra.size())),
            (TextHeader{{"key", "value"}}));
}

TEST(Bytes, SixtyFourBitBigEndianRoundTrips) {
  Bytes out;
  bytes::putU64BE(out, 0x0102030405060708ULL);
  EXPECT_EQ(bytes::toHex(out), "01 02 03 04 05 06 07 08");
  EXPECT_EQ(bytes::getU64BE(out, 0), 0x0102030405060708ULL);
}

}  // namespace
}  // namespace director::framing
