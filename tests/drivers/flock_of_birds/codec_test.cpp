// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 1 for the Flock of Birds codec: the spec's worked examples (§10) as golden vectors
///        replayed at every chunk size, round trips over every format's full range, every command
///        through encoder and parser.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "drivers/flock_of_birds/codec.hpp"

namespace director::fob {
namespace {

using bytes::Bytes;

Bytes hex(std::string_view text) {
  return bytes::fromHex(text).value();
}

RecordValues pose10_2() {
  // §10.2: x = 10, y = -5, z = 3.5 in; az 90, el 0, roll -45.
  RecordValues v;
  v.positionIn = {10.0, -5.0, 3.5};
  v.angles = {90.0, 0.0, -45.0};
  v.matrix = birdMatrixFromAngles(v.angles);
  v.quaternion =
      birdQuaternion(rotationFromAngles(v.angles), QuaternionConvention::MatrixQuaternion);
  return v;
}

Bytes encodeValues(const RecordShape& shape, const RecordValues& v, double fs,
                   RecordTrailer trailer = {}) {
  Bytes out;
  encodeRecord(shape, quantise(shape.layout(), v, fs), trailer, out);
  return out;
}

// --- §4.1 / §10.1 ------------------------------------------------------------------

TEST(FobWords, ManualExampleBytesAndDecodedWords) {
  const std::uint16_t words[] = {0x1122, 0x3344, 0x5566};
  const std::uint16_t decoded[] = {0x1120, 0x3344, 0x5564};
  Bytes out;
  for (int i = 0; i < 3; ++i) {
    const PackedWord p = packWord(words[i], i == 0);
    out.push_back(p.ls);
    out.push_back(p.ms);
  }
  EXPECT_EQ(out, hex("C8 08 51 19 59 2A"));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(static_cast<std::uint16_t>(unpackWord(out[2 * i], out[2 * i + 1])), decoded[i]);
  }
}

TEST(FobWords, EveryWordLosesExactlyItsLowTwoBits) {
  for (std::uint32_t w = 0; w <= 0xFFFF; ++w) {
    const PackedWord p = packWord(static_cast<std::uint16_t>(w), (w & 1) != 0);
    ASSERT_EQ((p.ls & 0x80) != 0, (w & 1) != 0);
    ASSERT_EQ(p.ms & 0x80, 0);
    ASSERT_EQ(static_cast<std::uint16_t>(unpackWord(p.ls, p.ms)), w & 0xFFFC);
  }
}

TEST(FobWords, FullScaleAngleWords) {
  // §10.4: -180 deg is 0x8000 (first byte 80, MS 40); +179.99 is 0x7FFF.
  EXPECT_EQ(toCount(-180.0, Quantity::Angle, 0), -32768);
  EXPECT_EQ(toCount(180.0, Quantity::Angle, 0), 32767);
  const PackedWord lo = packWord(0x8000, true);
  EXPECT_EQ(lo.ls, 0x80);
  EXPECT_EQ(lo.ms, 0x40);
  const PackedWord hi = packWord(0x7FFF, false);
  EXPECT_EQ(hi.ls, 0x7F);
  EXPECT_EQ(hi.ms, 0x3F);
}

// --- §10.2-§10.4 golden records ----------------------------------------------------

struct Golden {
  std::string name;
  RecordShape shape;
  double fs;
  RecordTrailer trailer;
  std::string bytes;
};

std::vector<Golden> goldenRecords() {
  return {
      {"position-angles-36",
       {Format::PositionAngles},
       36,
       {},
       "E3 11 0E 77 1C 06 00 20 00 00 00 70"},
      {"position-72", {Format::Position}, 72, {}, "F1 08 47 7B 0E 03"},
      {"position-144", {Format::Position}, 144, {}, "B9 04 63 7D 47 01"},
      {"group-address-2",
       {Format::PositionAngles, false, false, true},
       36,
       {0, 0, 2},
       "E3 11 0E 77 1C 06 00 20 00 00 00 70 02"},
      {"button-left-group-2",
       {Format::PositionAngles, true, false, true},
       36,
       {0x10, 0, 2},
       "E3 11 0E 77 1C 06 00 20 00 00 00 70 10 02"},
      {"matrix", {Format::Matrix}, 36, {}, "80 00 5F 52 5F 52 7F 3F 00 00 00 00 00 00 5F 52 20 2D"},
      {"position-quaternion-b",
       {Format::PositionQuaternion},
       36,
       {},
       "E3 11 0E 77 1C 06 67 29 28 11 28 11 18 56"},
  };
}

TEST(FobRecords, WorkedExamplesEncodeByteForByte) {
  for (const Golden& g : goldenRecords()) {
    EXPECT_EQ(bytes::toHex(encodeValues(g.shape, pose10_2(), g.fs, g.trailer)), g.bytes) << g.name;
  }
}

TEST(FobRecords, QuaternionHypothesisA) {
  RecordValues v = pose10_2();
  v.quaternion =
      birdQuaternion(rotationFromAngles(v.angles), QuaternionConvention::SensorOrientation);
  EXPECT_EQ(bytes::toHex(encodeValues({Format::PositionQuaternion}, v, 36)),
            "E3 11 0E 77 1C 06 67 29 57 6E 57 6E 67 29");
}

TEST(FobRecords, IdentityAndZeroRecords) {
  RecordValues v;  // identity quaternion, zero angles
  EXPECT_EQ(bytes::toHex(encodeValues({Format::Quaternion}, v, 36)), "FF 3F 00 00 00 00 00 00");
  EXPECT_EQ(bytes::toHex(encodeValues({Format::Angles}, v, 36)), "80 00 00 00 00 00");
}

TEST(FobRecords, WorkedExampleDecodesToTheSpecsValues) {
  RecordDecoder d;
  d.setExpected({{{Format::PositionAngles}, 0}});
  const auto events = d.feed(hex("E3 11 0E 77 1C 06 00 20 00 00 00 70"), kTimeZero);
  ASSERT_EQ(events.size(), 1u);
  const RecordWords& w = events[0].record.words;
  const std::int16_t expected[] = {9100, -4552, 3184, 16384, 0, -8192};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(w.w[i], expected[i]);
  const RecordValues v = scale(layoutOf(Format::PositionAngles), w, 36);
  EXPECT_NEAR(v.positionIn[0], 9.99756, 1e-5);
  EXPECT_NEAR(v.positionIn[1], -5.00098, 1e-5);
  EXPECT_NEAR(v.positionIn[2], 3.49805, 1e-5);
  EXPECT_DOUBLE_EQ(v.angles.azimuthDeg, 90.0);
  EXPECT_DOUBLE_EQ(v.angles.elevationDeg, 0.0);
  EXPECT_DOUBLE_EQ(v.angles.rollDeg, -45.0);
}

TEST(FobRecords, MatrixOfTheWorkedExampleHasTheSpecsWords) {
  const std::int16_t expected[] = {0, -23170, -23170, 32767, 0, 0, 0, -23170, 23170};
  const RecordWords w = quantise(layoutOf(Format::Matrix), pose10_2(), 36);
  ASSERT_EQ(w.count, 9);
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(w.w[i], expected[i]) << layoutOf(Format::Matrix).fields[i].name;
}

TEST(FobRecords, LayoutTableMatchesSection42) {
  // §4.2 byte counts and the 0x55 + code property.
  const std::pair<Format, std::size_t> sizes[] = {
      {Format::Position, 6},           {Format::Angles, 6},          {Format::Matrix, 18},
      {Format::PositionAngles, 12},    {Format::PositionMatrix, 24}, {Format::Quaternion, 8},
      {Format::PositionQuaternion, 14}};
  for (auto [f, n] : sizes) {
    const RecordLayout& l = layoutOf(f);
    EXPECT_EQ(l.dataBytes(), n) << l.name;
    EXPECT_EQ(l.command, 0x55 + static_cast<int>(f)) << l.name;
    EXPECT_EQ(layoutForCommand(l.command), &l);
    EXPECT_EQ(parseFormat(l.key), f);
  }
  EXPECT_EQ(recordLayouts().size(), 7u);
  // §4.3: POSITION/ANGLES with button is 13, with group too 14.
  EXPECT_EQ((RecordShape{Format::PositionAngles, true}.length()), 13u);
  EXPECT_EQ((RecordShape{Format::PositionAngles, true, false, true}.length()), 14u);
}

// --- round trips over the full range -----------------------------------------------

double lowerBoundFor(Quantity q, double fs) {
  return q == Quantity::Position ? -fs : q == Quantity::Angle ? -180.0 : -1.0;
}

TEST(FobRecords, EveryFormatRoundTripsWithinTheFourteenBitBound) {
  Rng rng(31);
  for (const RecordLayout& layout : recordLayouts()) {
    for (double fs : {36.0, 72.0, 144.0}) {
      for (int trial = 0; trial < 2000; ++trial) {
        RecordValues v;
        for (const WordField& f : layout.fields) {
          const double lo = lowerBoundFor(f.quantity, fs);
          const double u = unitsPerCount(f.quantity, fs);
          // Anywhere from -full scale to the largest representable value.
          slotOf(v, f) = lo + rng.uniform01() * (-2 * lo - u);
        }
        RecordShape shape{layout.format, trial % 2 == 0, trial % 3 == 0, trial % 5 == 0};
        const RecordTrailer trailer{kButtonValues[trial % 4],
                                    static_cast<std::uint8_t>(trial % 128),
                                    static_cast<std::uint8_t>(1 + trial % 14)};
        const Bytes wire = encodeValues(shape, v, fs, trailer);
        ASSERT_EQ(wire.size(), shape.length());
        RecordDecoder d;
        d.setExpected({{shape, trailer.address}});
        const auto events = d.feed(wire, kTimeZero);
        ASSERT_EQ(events.size(), 1u) << layout.name;
        const DecodedRecord& r = events[0].record;
        const RecordValues back = scale(layout, r.words, fs);
        for (const WordField& f : layout.fields) {
          const double u = unitsPerCount(f.quantity, fs);
          const double err = slotOf(v, f) - slotOf(back, f);
          // Rounding (half a count) then the two dropped bits (up to 3 counts
          // toward minus infinity): inside one 14-bit step.
          ASSERT_GE(err, -0.5 * u - 1e-12) << layout.name << ' ' << f.name;
          ASSERT_LE(err, 3.5 * u + 1e-12) << layout.name << ' ' << f.name;
        }
        if (shape.button) {
          EXPECT_EQ(r.button, trailer.button);
        }
        if (shape.metal) {
          EXPECT_EQ(r.metal, trailer.metal);
        }
      }
    }
  }
}

TEST(FobRecords, FullScaleSaturates) {
  EXPECT_EQ(toCount(36.0, Quantity::Position, 36), 32767);
  EXPECT_EQ(toCount(-36.0, Quantity::Position, 36), -32768);
  EXPECT_EQ(toCount(1.0, Quantity::MatrixElement, 0), 32767);  // §5.3
  EXPECT_EQ(toCount(-1.0, Quantity::QuaternionElement, 0), -32768);
  EXPECT_EQ(toCount(500.0, Quantity::Position, 144), 32767);
}

// --- the decoder: every chunk size, resync, replies ---------------------------------

struct Trace {
  std::vector<std::string> lines;
  DecoderCounters counters;
};

Trace decodeInChunks(const std::vector<ExpectedRecord>& expected, const Bytes& data,
                     std::size_t chunk,
                     const std::vector<std::pair<std::size_t, std::size_t>>& replies = {}) {
  RecordDecoder d;
  d.setExpected(expected);
  Trace t;
  std::size_t pos = 0;
  std::size_t nextReply = 0;
  while (pos < data.size()) {
    if (nextReply < replies.size() && replies[nextReply].first == pos) {
      d.expectReply(replies[nextReply].second, static_cast<std::uint32_t>(nextReply));
      ++nextReply;
    }
    std::size_t end = std::min(data.size(), pos + chunk);
    if (nextReply < replies.size() && replies[nextReply].first < end)
      end = replies[nextReply].first;
    for (const DecodeEvent& e : d.feed(std::span(data).subspan(pos, end - pos), kTimeZero)) {
      switch (e.kind) {
        case DecodeEvent::Kind::Record: {
          std::string s = "record " + std::to_string(e.record.address) + ":";
          for (int i = 0; i < e.record.words.count; ++i)
            s += ' ' + std::to_string(e.record.words.w[i]);
          t.lines.push_back(s);
          break;
        }
        case DecodeEvent::Kind::Reply:
          t.lines.push_back("reply " + std::to_string(e.replyTag) + ": " + bytes::toHex(e.reply));
          break;
        case DecodeEvent::Kind::Discard:
          // Discards of one run may be split across chunks; record per
          // byte, with its stream offset (the same at every chunk size).
          for (std::size_t i = 0; i < e.discarded; ++i) {
            t.lines.push_back(std::string("discard ") + std::string(discardReasonName(e.reason)) +
                              " @" + std::to_string(e.offset + i));
          }
          break;
      }
    }
    pos = end;
  }
  t.counters = d.counters();
  return t;
}

void expectSameAtEveryChunkSize(
    const std::vector<ExpectedRecord>& expected, const Bytes& data,
    const std::vector<std::pair<std::size_t, std::size_t>>& replies = {}) {
  const Trace whole = decodeInChunks(expected, data, data.size(), replies);
  for (std::size_t chunk = 1; chunk < data.size(); ++chunk) {
    const Trace t = decodeInChunks(expected, data, chunk, replies);
    ASSERT_EQ(t.lines, whole.lines) << "chunk " << chunk;
    ASSERT_EQ(t.counters.records, whole.counters.records);
    ASSERT_EQ(t.counters.bytesDiscarded, whole.counters.bytesDiscarded);
    ASSERT_EQ(t.counters.resyncs, whole.counters.resyncs);
  }
}

TEST(FobDecoder, GoldenRecordsAtEveryChunkSize) {
  for (const Golden& g : goldenRecords()) {
    Bytes stream;
    for (int i = 0; i < 3; ++i) {
      const Bytes one = hex(g.bytes);
      stream.insert(stream.end(), one.begin(), one.end());
    }
    const std::vector<ExpectedRecord> expected{{g.shape, g.trailer.address}};
    expectSameAtEveryChunkSize(expected, stream);
    const Trace t = decodeInChunks(expected, stream, 1);
    EXPECT_EQ(t.counters.records, 3u) << g.name;
    EXPECT_EQ(t.counters.bytesDiscarded, 0u) << g.name;
  }
}

TEST(FobDecoder, SpecFlockStreamSetAtEveryChunkSize) {
  // §10.5: ERC at 1, sensors 2 and 3 in POSITION/QUATERNION, group mode:
  // 30-byte sets [14 bytes] 02 [14 bytes] 03.
  const RecordShape shape{Format::PositionQuaternion, false, false, true};
  Bytes stream = hex("7F");  // a stray tail of an earlier record
  for (int set = 0; set < 3; ++set) {
    for (std::uint8_t a : {2, 3}) {
      const Bytes r = encodeValues(shape, pose10_2(), 144, {0, 0, a});
      stream.insert(stream.end(), r.begin(), r.end());
    }
  }
  ASSERT_EQ(stream.size(), 1u + 3 * 30);
  const std::vector<ExpectedRecord> expected{{shape, 2}, {shape, 3}};
  expectSameAtEveryChunkSize(expected, stream);
  const Trace t = decodeInChunks(expected, stream, 7);
  EXPECT_EQ(t.counters.records, 6u);
  EXPECT_EQ(t.counters.bytesDiscarded, 1u);
  EXPECT_EQ(t.counters.resyncs, 1u);
  EXPECT_EQ(t.lines[1].substr(0, 9), "record 2:");
  EXPECT_EQ(t.lines[2].substr(0, 9), "record 3:");
}

TEST(FobDecoder, ManualsMixedFormatGroupIsThirtyThreeBytes) {
  // §4.4: one bird in POSITION (6 + 1), two in POSITION/ANGLES (12 + 1).
  const RecordShape pos{Format::Position, false, false, true};
  const RecordShape pa{Format::PositionAngles, false, false, true};
  const std::vector<ExpectedRecord> expected{{pos, 1}, {pa, 2}, {pa, 3}};
  Bytes stream;
  for (int set = 0; set < 2; ++set) {
    for (const ExpectedRecord& e : expected) {
      const Bytes r = encodeValues(e.shape, pose10_2(), 36, {0, 0, e.address});
      stream.insert(stream.end(), r.begin(), r.end());
    }
  }
  ASSERT_EQ(stream.size(), 66u);
  expectSameAtEveryChunkSize(expected, stream);
  EXPECT_EQ(decodeInChunks(expected, stream, 3).counters.records, 6u);
  // Losing the first set's first bird: the rest is found by its address byte.
  const Bytes lossy(stream.begin() + 7, stream.end());
  const Trace t = decodeInChunks(expected, lossy, 5);
  EXPECT_EQ(t.counters.records, 5u);
  EXPECT_EQ(t.counters.bytesDiscarded, 0u);
}

TEST(FobDecoder, ResyncsAfterGarbageTruncationAndBadTrailer) {
  const RecordShape shape{Format::PositionAngles, false, false, true};
  const Bytes good = encodeValues(shape, pose10_2(), 36, {0, 0, 2});
  Bytes stream = hex("00 11 7F");                               // 3 bytes without phase
  stream.insert(stream.end(), good.begin(), good.begin() + 5);  // truncated: 5 bytes
  stream.insert(stream.end(), good.begin(), good.end());        // good
  Bytes badAddress = good;
  badAddress.back() = 9;  // wrong bird
  stream.insert(stream.end(), badAddress.begin(), badAddress.end());
  stream.insert(stream.end(), good.begin(), good.end());  // good
  const std::vector<ExpectedRecord> expected{{shape, 2}};
  expectSameAtEveryChunkSize(expected, stream);
  const Trace t = decodeInChunks(expected, stream, 4);
  EXPECT_EQ(t.counters.records, 2u);
  EXPECT_EQ(t.counters.bytesDiscarded, 3u + 5u + 13u);
  EXPECT_EQ(t.counters.truncatedRecords, 1u);
  EXPECT_EQ(t.counters.badTrailers, 1u);
  EXPECT_EQ(t.counters.resyncs, 2u);
}

TEST(FobDecoder, ExamineRepliesAreNeverRecords) {
  // §4.1: param 36 replies look like E1 E0 E0 ...; they must pass raw.
  const RecordShape shape{Format::PositionAngles};
  const Bytes record = encodeValues(shape, pose10_2(), 36);
  Bytes stream = hex("E1 E0 E0 E0 00 00 00 00 00 00 00 00 00 00");
  stream.insert(stream.end(), record.begin(), record.end());
  const Bytes revision = hex("03 43");
  stream.insert(stream.end(), revision.begin(), revision.end());
  stream.insert(stream.end(), record.begin(), record.end());
  const std::vector<std::pair<std::size_t, std::size_t>> replies{{0, 14}, {26, 2}};
  const std::vector<ExpectedRecord> expected{{shape, 0}};
  expectSameAtEveryChunkSize(expected, stream, replies);
  const Trace t = decodeInChunks(expected, stream, 1, replies);
  ASSERT_EQ(t.lines.size(), 4u);
  EXPECT_EQ(t.lines[0], "reply 0: E1 E0 E0 E0 00 00 00 00 00 00 00 00 00 00");
  EXPECT_EQ(t.lines[2], "reply 1: 03 43");
  EXPECT_EQ(t.counters.records, 2u);
  EXPECT_EQ(t.counters.replies, 2u);
  EXPECT_EQ(t.counters.bytesDiscarded, 0u);
}

TEST(FobDecoder, ButtonByteMustBeAButtonValue) {
  const RecordShape shape{Format::Position, true};
  Bytes r = encodeValues(shape, pose10_2(), 36, {0x30});
  RecordDecoder d;
  d.setExpected({{shape, 0}});
  auto events = d.feed(r, kTimeZero);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].record.button, 0x30);
  r.back() = 0x20;  // not a button value
  events = d.feed(r, kTimeZero);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, DecodeEvent::Kind::Discard);
  EXPECT_EQ(events[0].reason, DiscardReason::BadTrailer);
  EXPECT_EQ(events[0].offset, r.size());  // the second record, after the first's bytes
  EXPECT_EQ(events[0].discarded, r.size());
}

TEST(FobDecoder, TimestampsComeFromTheFirstAndLastByte) {
  const RecordShape shape{Format::Position};
  const Bytes r = encodeValues(shape, pose10_2(), 36);
  RecordDecoder d;
  d.setExpected({{shape, 0}});
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    EXPECT_TRUE(
        d.feed(std::span(r).subspan(i, 1), kTimeZero + std::chrono::microseconds(100 * i)).empty());
  }
  const auto events = d.feed(std::span(r).subspan(r.size() - 1), kTimeZero + 5ms);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].record.firstByte, kTimeZero);
  EXPECT_EQ(events[0].record.lastByte, kTimeZero + 5ms);
}

TEST(FobDecoder, SeededRandomInputNeverBreaksTheDecoder) {
  // The suite's fuzz target (a libFuzzer build is in bench/flock_of_birds
  // for clang): random bytes, random fragmenting, random reply
  // expectations. Invariants: every byte is accounted for, and after the
  // noise a clean record set is decoded again.
  Rng rng(2024);
  const RecordShape pq{Format::PositionQuaternion, true, true, true};
  const RecordShape pa{Format::PositionAngles, false, false, true};
  const std::vector<ExpectedRecord> expected{{pq, 2}, {pa, 3}, {pq, 4}};
  for (int round = 0; round < 300; ++round) {
    RecordDecoder d;
    d.setExpected(expected);
    std::uint64_t replyBytes = 0;
    std::uint64_t recordBytes = 0;
    const std::size_t n = static_cast<std::size_t>(rng.uniformInt(0, 600));
    Bytes noise(n);
    for (auto& b : noise) b = rng.byte();
    std::size_t pos = 0;
    while (pos < noise.size()) {
      if (!d.awaitingReply() && rng.chance(0.02))
        d.expectReply(static_cast<std::size_t>(rng.uniformInt(1, 30)));
      if (d.awaitingReply() && rng.chance(0.01)) d.cancelReply();
      const std::size_t len = std::min<std::size_t>(noise.size() - pos, rng.uniformInt(1, 40));
      for (const DecodeEvent& e : d.feed(std::span(noise).subspan(pos, len), kTimeZero)) {
        if (e.kind == DecodeEvent::Kind::Reply) replyBytes += e.reply.size();
        if (e.kind == DecodeEvent::Kind::Record) recordBytes += e.record.shape.length();
      }
      pos += len;
    }
    d.cancelReply();
    // Bytes still held in a partial record are the only ones not yet counted.
    const DecoderCounters c = d.counters();
    ASSERT_LE(recordBytes + replyBytes + c.bytesDiscarded, c.bytesIn);
    ASSERT_GE(recordBytes + replyBytes + c.bytesDiscarded + kMaxRecordBytes, c.bytesIn);
    // Two clean sets afterwards: at least the second decodes in full.
    Bytes clean;
    for (int set = 0; set < 2; ++set) {
      for (const ExpectedRecord& e : expected) {
        const Bytes r = encodeValues(e.shape, pose10_2(), 36, {0x10, 5, e.address});
        clean.insert(clean.end(), r.begin(), r.end());
      }
    }
    std::vector<std::uint8_t> addresses;
    for (const DecodeEvent& e : d.feed(clean, kTimeZero)) {
      if (e.kind == DecodeEvent::Kind::Record) addresses.push_back(e.record.address);
    }
    ASSERT_GE(addresses.size(), 3u) << "round " << round;
    const std::vector<std::uint8_t> tail(addresses.end() - 3, addresses.end());
    ASSERT_EQ(tail, (std::vector<std::uint8_t>{2, 3, 4})) << "round " << round;
  }
}

// --- commands ------------------------------------------------------------------------

TEST(FobCommands, SpecSequencesEncodeByteForByte) {
  // §10.5 standalone and flock tables.
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::examine(param::kSoftwareRevision))), "4F 01");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::examine(param::kCrystalSpeed))), "4F 02");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::examine(param::kSystemModelId))), "4F 0F");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::hemisphere(Hemisphere::Lower))), "4C 0C 00");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::format(Format::PositionAngles))), "59");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::point())), "42");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::stream())), "40");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::streamStop())), "3F");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::examine(param::kErrorCode))), "4F 0A");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::sleep())), "47");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::autoConfig(3))), "50 32 03");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::groupMode(true))), "50 23 01");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::format(Format::PositionQuaternion).to(2))), "F2 5D");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::hemisphere(Hemisphere::Lower).to(3))), "F3 4C 0C 00");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::nextTransmitter(1, 0))), "30 10");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::nextTransmitter(6, 2))), "30 62");  // §3 example
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::examine(param::kSystemStatus))), "4F 24");
  // §3 OFFSET example: 5.4 in at 36 in full scale is 4915.
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::offset({5.4, 0, 0}, 36))), "4B 33 13 00 00 00 00");
  // §6.3: 100 Hz is 25600 = 0x6400.
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::setMeasurementRate(100.0))), "50 07 00 64");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::reportRate(8))), "53");
  EXPECT_EQ(bytes::toHex(encodeCommand(cmd::reportRate(5))), "50 1D 05");
}

TEST(FobCommands, PrefixesPerAddressingMode) {
  // §2.2
  const Command b = cmd::point();
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(1), AddressingMode::Normal)), "F1 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(14), AddressingMode::Normal)), "FE 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(15), AddressingMode::Expanded)), "FF 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(16), AddressingMode::Expanded)), "E0 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(30), AddressingMode::Expanded)), "EE 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(2), AddressingMode::SuperExpanded)), "A0 02 42");
  EXPECT_EQ(bytes::toHex(encodeCommand(b.to(126), AddressingMode::SuperExpanded)), "A0 7E 42");
}

std::vector<Command> everyCommand() {
  std::vector<Command> all = {cmd::point(),
                              cmd::stream(),
                              cmd::streamStop(),
                              cmd::run(),
                              cmd::sleep(),
                              cmd::reportRate(1),
                              cmd::reportRate(2),
                              cmd::reportRate(8),
                              cmd::reportRate(32),
                              cmd::reportRate(100),
                              cmd::buttonMode(true),
                              cmd::buttonRead(),
                              cmd::angleAlign1({10, 20, 30}),
                              cmd::angleAlign2({-10, 5, 170}),
                              cmd::referenceFrame1({1, 2, 3}),
                              cmd::referenceFrame2({4, 5, 6}),
                              cmd::boresight(),
                              cmd::boresightRemove(),
                              cmd::offset({1, -2, 3}, 36),
                              cmd::metal(1, 32),
                              cmd::metalError(),
                              cmd::nextTransmitter(1, 3),
                              cmd::fbbReset(),
                              cmd::sync(255),
                              cmd::xon(),
                              cmd::xoff(),
                              cmd::autoConfig(4),
                              cmd::groupMode(true),
                              cmd::setMeasurementRate(103.3)};
  for (const RecordLayout& l : recordLayouts()) all.push_back(cmd::format(l.format));
  for (const HemisphereInfo& h : hemispheres()) all.push_back(cmd::hemisphere(h.hemisphere));
  for (const ParamInfo& p : parameters()) {
    all.push_back(cmd::examine(p.number));
    if (p.changeData) {
      Bytes data(*p.changeData);
      for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(0x11 + i);
      all.push_back(cmd::change(p.number, data));
    }
  }
  return all;
}

TEST(FobCommands, EveryCommandRoundTripsThroughTheDeviceParser) {
  for (AddressingMode mode :
       {AddressingMode::Normal, AddressingMode::Expanded, AddressingMode::SuperExpanded}) {
    std::vector<Command> sent;
    Bytes wire;
    int k = 0;
    for (const Command& c : everyCommand()) {
      // Alternate unprefixed and prefixed for addresses across the mode's range.
      const Command one =
          (k++ % 2 == 0) ? c : c.to(static_cast<std::uint8_t>(1 + k % maxUnitAddress(mode)));
      sent.push_back(one);
      encodeCommand(one, mode, wire);
    }
    for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, wire.size()}) {
      CommandParser parser(mode);
      std::vector<Command> got;
      for (std::size_t pos = 0; pos < wire.size(); pos += chunk) {
        const std::size_t n = std::min(chunk, wire.size() - pos);
        for (const auto& item : parser.feed(std::span(wire).subspan(pos, n))) {
          ASSERT_EQ(item.issue, CommandParser::Issue::None) << item.command.describe();
          got.push_back(item.command);
        }
      }
      ASSERT_EQ(got, sent) << addressingModeName(mode) << " chunk " << chunk;
      EXPECT_FALSE(parser.midCommand());
    }
  }
}

TEST(FobCommands, EveryCommandInTheTableHasABuilderThatProducesIt) {
  std::set<std::uint8_t> built;
  for (const Command& c : everyCommand()) built.insert(c.code);
  for (const CommandInfo& info : commands()) EXPECT_TRUE(built.count(info.code)) << info.name;
}

TEST(FobCommands, ParserFlagsUndefinedAndUnknownAndReadOnly) {
  CommandParser parser;
  // 0x5B (factory format), 'z', then EXAMINE 30 (unknown), then CHANGE 1
  // (read-only, no CBIRD data), CHANGE 21 (read-only; CBIRD sends 1 byte),
  // then a good POINT.
  const auto items = parser.feed(hex("5B 7A 4F 1E 50 01 50 15 05 42"));
  ASSERT_EQ(items.size(), 6u);
  EXPECT_EQ(items[0].issue, CommandParser::Issue::UndefinedCommand);
  EXPECT_EQ(items[1].issue, CommandParser::Issue::UndefinedCommand);
  EXPECT_EQ(items[2].issue, CommandParser::Issue::UnknownParameter);
  EXPECT_EQ(items[3].issue, CommandParser::Issue::ReadOnlyParameter);
  EXPECT_EQ(items[4].issue, CommandParser::Issue::ReadOnlyParameter);
  EXPECT_EQ(items[4].command.length, 2);
  EXPECT_EQ(items[5].issue, CommandParser::Issue::None);
  EXPECT_EQ(items[5].command.code, code::kPoint);
}

TEST(FobCommands, XonXoffInsideDataAreData) {
  // §1.4: 0x11/0x13 embedded in another command's data bytes are data.
  CommandParser parser;
  const auto items = parser.feed(hex("4C 11 13 13 11"));
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0].command.code, code::kHemisphere);
  EXPECT_EQ(items[0].command.data[0], 0x11);
  EXPECT_EQ(items[0].command.data[1], 0x13);
  EXPECT_EQ(items[1].command.code, code::kXoff);
  EXPECT_EQ(items[2].command.code, code::kXon);
}

TEST(FobCommands, PrefixBytesOutsideTheirModeAreUndefined) {
  CommandParser normal(AddressingMode::Normal);
  auto items = normal.feed(hex("E0 42 A0 F0"));
  ASSERT_EQ(items.size(), 4u);
  EXPECT_EQ(items[0].issue, CommandParser::Issue::UndefinedCommand);
  EXPECT_EQ(items[1].command.code, code::kPoint);
  EXPECT_FALSE(items[1].command.address.has_value());
  EXPECT_EQ(items[2].issue, CommandParser::Issue::UndefinedCommand);
  EXPECT_EQ(items[3].issue, CommandParser::Issue::UndefinedCommand);  // 0xF0: address 0
  // VR Juggler's fobtest writes F0 and the address as two bytes (§2.2).
  items = normal.feed(hex("F0 02 42"));
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[2].command.code, code::kPoint);
  EXPECT_FALSE(items[2].command.address.has_value());
}

TEST(FobCommands, ReplyLengthsFollowTheParameterTable) {
  EXPECT_EQ(replyLength(cmd::examine(param::kSystemStatus), AddressingMode::Normal, 0), 14u);
  EXPECT_EQ(replyLength(cmd::examine(param::kSystemStatus), AddressingMode::Expanded, 0), 30u);
  EXPECT_EQ(replyLength(cmd::examine(param::kSystemStatus), AddressingMode::SuperExpanded, 0),
            126u);
  EXPECT_EQ(replyLength(cmd::examine(param::kAutoConfig), AddressingMode::Normal, 0), 5u);
  EXPECT_EQ(replyLength(cmd::examine(param::kAutoConfig), AddressingMode::Expanded, 0), 7u);
  EXPECT_EQ(replyLength(cmd::examine(param::kAutoConfig), AddressingMode::SuperExpanded, 0), 19u);
  EXPECT_EQ(replyLength(cmd::examine(param::kSystemModelId), AddressingMode::Normal, 0), 10u);
  EXPECT_EQ(replyLength(cmd::examine(param::kExpandedErrorCode), AddressingMode::Normal, 0), 2u);
  EXPECT_EQ(replyLength(cmd::point(), AddressingMode::Normal, 13), 13u);
  EXPECT_EQ(replyLength(cmd::stream(), AddressingMode::Normal, 13), 0u);
  EXPECT_EQ(replyLength(cmd::sync(255), AddressingMode::Normal, 0), 4u);
  EXPECT_EQ(replyLength(cmd::sync(1), AddressingMode::Normal, 0), 0u);
  EXPECT_EQ(replyLength(cmd::buttonRead(), AddressingMode::Normal, 0), 1u);
  EXPECT_FALSE(replyLength(cmd::examine(31), AddressingMode::Normal, 0).has_value());
}

// --- tables ----------------------------------------------------------------------------

TEST(FobTables, DipSwitchesRoundTripAndMatchTheTable) {
  // §1.3 normal: switches 1 2 3 = on off on is 38400; address 5 is 4-7 = off on off on.
  DipSwitches dip{static_cast<std::uint8_t>(0b0101'0101)};  // 1, 3, 5, 7 on
  const DipDecoded d = decodeDipSwitches(AddressingMode::Normal, dip);
  EXPECT_EQ(d.baud, 38400u);
  EXPECT_EQ(d.address, 5);
  EXPECT_FALSE(d.testMode);
  EXPECT_EQ(decodeDipSwitches(AddressingMode::Normal, DipSwitches{0}).baud,
            0u);  // illegal: error 18
  for (AddressingMode mode :
       {AddressingMode::Normal, AddressingMode::Expanded, AddressingMode::SuperExpanded}) {
    for (std::uint32_t baud : {2400u, 4800u, 9600u, 19200u, 38400u, 57600u, 115200u}) {
      for (int a = 0; a <= maxUnitAddress(mode); ++a) {
        const auto enc = encodeDipSwitches(mode, baud, a);
        if (!enc) continue;
        const DipDecoded back = decodeDipSwitches(mode, *enc);
        ASSERT_EQ(back.baud, baud);
        ASSERT_EQ(back.address, a);
      }
    }
  }
  // Super-expanded: switch 1 is the LSB.
  EXPECT_EQ(decodeDipSwitches(AddressingMode::SuperExpanded, DipSwitches{0b0000'0001}).address, 1);
  EXPECT_FALSE(encodeDipSwitches(AddressingMode::Expanded, 4800, 1).has_value());
}

TEST(FobTables, MeasurementRateFormula) {
  // §6.3 worked numbers at 40 MHz.
  EXPECT_NEAR(measurementRateHz(12125, 40), 100.0, 1e-9);
  EXPECT_NEAR(measurementRateHz(11726, 40), 103.3, 0.05);
  EXPECT_NEAR(measurementRateHz(12125, 25), 63.0, 0.5);
  EXPECT_EQ(measurementCountFor(100.0, 40), 12125);
  EXPECT_EQ(measurementPeriodNumeratorNs(12125, 40) / 40, 10'000'000);
}

TEST(FobTables, ErrorsAndStatusReadably) {
  EXPECT_EQ(describeError(6), "error 6: Invalid RS-232 command (WARNING2)");
  EXPECT_EQ(describeError(13, 3), "error 13: No FBB command response (WARNING1), slave address 3");
  EXPECT_EQ(errorCodes().size(), 36u);
  for (std::size_t i = 0; i < errorCodes().size(); ++i) EXPECT_EQ(errorCodes()[i].code, i);
  EXPECT_EQ(describeBirdStatus(0x1108), "slave, running, POSITION/ANGLES, POINT");
  EXPECT_EQ(describeSystemStatus(0xE1), "accessible running sensor xmtr0");
  EXPECT_EQ(describeSystemStatus(0xD1), "accessible running ERT xmtr0");
}

TEST(FobTables, HemisphereBytes) {
  // §5.5
  EXPECT_EQ(hemisphereFromBytes(0x0C, 0x00)->hemisphere, Hemisphere::Lower);
  EXPECT_EQ(hemisphereFromBytes(0x06, 0x01)->hemisphere, Hemisphere::Left);
  EXPECT_EQ(hemisphereFromBytes(0x01, 0x00), nullptr);
  EXPECT_EQ(parseHemisphere("rear"), Hemisphere::Aft);
}

TEST(FobOrientation, MatrixAnglesAndQuaternionAgree) {
  Rng rng(7);
  for (int i = 0; i < 500; ++i) {
    const Angles a{rng.uniform01() * 360 - 180, rng.uniform01() * 178 - 89,
                   rng.uniform01() * 360 - 180};
    const Matrix3 r = rotationFromAngles(a);
    const Angles back = anglesFromRotation(r);
    EXPECT_NEAR(back.azimuthDeg, a.azimuthDeg, 1e-9);
    EXPECT_NEAR(back.elevationDeg, a.elevationDeg, 1e-9);
    EXPECT_NEAR(back.rollDeg, a.rollDeg, 1e-9);
    for (QuaternionConvention c :
         {QuaternionConvention::MatrixQuaternion, QuaternionConvention::SensorOrientation}) {
      const Quaternion q = birdQuaternion(r, c);
      EXPECT_GE(q.q0, 0.0);
      const Matrix3 r2 = rotationFromBirdQuaternion(q, c);
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(r2[k], r[k], 1e-9);
    }
  }
}

}  // namespace
}  // namespace director::fob
