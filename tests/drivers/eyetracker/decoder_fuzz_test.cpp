// SPDX-License-Identifier: MIT
/// @file
/// @brief Seeded random-input tests for both decoders: random bytes (biased toward the sync
///        bytes), valid streams with garbage bursts between records, and records damaged inside,
///        all fed in random chunk sizes. Every byte must be accounted for, no record may be
///        malformed, and the real records must come through as the resync rules promise.
#include <gtest/gtest.h>

#include "core/random.hpp"
#include "drivers/eyetracker/asl.hpp"
#include "drivers/eyetracker/iscan.hpp"

namespace director::eye {
namespace {

using bytes::Bytes;

template <class Decoder, class Frame>
std::vector<Frame> feedRandomChunks(Decoder& d, const Bytes& stream, Rng& rng) {
  std::vector<Frame> out;
  std::size_t i = 0;
  while (i < stream.size()) {
    const auto n =
        std::min<std::size_t>(static_cast<std::size_t>(rng.uniformInt(1, 64)), stream.size() - i);
    d.feed(bytes::ByteSpan(stream.data() + i, n), out);
    i += n;
  }
  return out;
}

/// Random bytes where `sync` is as likely as one in `oneIn`.
std::uint8_t biased(Rng& rng, std::uint8_t sync, int oneIn) {
  return rng.uniformInt(0, oneIn - 1) == 0 ? sync : rng.byte();
}

/// How many of `sent` appear, in order, in `got` (a greedy subsequence
/// match: `got` may hold extra, false records between them).
template <class T, class Get>
std::size_t inOrder(const std::vector<T>& sent, const std::vector<Get>& got, auto field) {
  std::size_t matched = 0;
  for (const auto& g : got) {
    if (matched < sent.size() && field(g) == sent[matched]) ++matched;
  }
  return matched;
}

IscanPacket randomPacket(Rng& rng, const IscanLayout& layout) {
  IscanPacket p;
  p.count = static_cast<std::uint8_t>(layout.channelCount());
  for (std::size_t i = 0; i < p.count; ++i) {
    const IscanParameterInfo& info = iscanParameterInfo(layout.channels()[i]);
    // Half the words with a low byte of 0x44, the known trouble maker.
    std::int32_t w = static_cast<std::int32_t>(rng.uniformInt(info.minWord, info.maxWord));
    if (rng.chance(0.5)) w = (w & ~0xFF) | 0x44;
    p.words[i] = static_cast<std::uint16_t>(std::clamp(w, info.minWord, info.maxWord));
  }
  return p;
}

AslRecord randomRecord(Rng& rng) {
  AslRecord r;
  for (const AslFieldInfo& f : kAslFields) {
    f.set(r, static_cast<std::int32_t>(rng.uniformInt(0, f.size == 2 ? 65535 : 255)));
  }
  return r;
}

template <class Counters>
void expectBooksBalance(const Counters& c, std::size_t recordLength, std::size_t pending) {
  EXPECT_EQ(c.bytesFed, c.records * recordLength + c.bytesDiscarded + pending);
}

TEST(DecoderFuzz, IscanRandomBytesKeepTheBooksAndNeverYieldAnImpossibleWord) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    Bytes stream(200'000);
    for (auto& b : stream) b = biased(rng, 0x44, 3);
    IscanDecoder d;
    const auto frames = feedRandomChunks<IscanDecoder, IscanFrame>(d, stream, rng);
    expectBooksBalance(d.counters(), 10, d.pending());
    EXPECT_EQ(frames.size(), d.counters().records);
    for (const auto& f : frames) {
      for (std::uint16_t w : f.packet.values()) ASSERT_FALSE(iscanWordIsImpossible(w));
    }
  }
}

TEST(DecoderFuzz, AslRandomBytesKeepTheBooksAndOnlyYieldWellFormedRecords) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    Bytes stream(200'000);
    for (auto& b : stream) b = rng.chance(0.5) ? rng.byte() & 0x7F : biased(rng, 0x80, 4);
    AslDecoder d;
    const auto frames = feedRandomChunks<AslDecoder, AslFrame>(d, stream, rng);
    expectBooksBalance(d.counters(), kAslRecordLength, d.pending());
    for (const auto& f : frames) {
      const Bytes wire = encodeAslRecord(f.record);
      ASSERT_EQ(decodeAslRecord(wire), f.record);
    }
  }
}

/// A valid stream with garbage bursts between some records.
template <class Record>
struct BurstStream {
  std::vector<Record> sent;
  std::vector<bool> nextToBurst;  ///< a burst directly before or after record i
  Bytes bytes;
  std::size_t bursts = 0;
};

template <class Record, class MakeRecord, class Encode>
BurstStream<Record> withBursts(Rng& rng, int records, std::uint8_t sync, MakeRecord make,
                               Encode encode) {
  BurstStream<Record> s;
  bool afterBurst = false;
  for (int k = 0; k < records; ++k) {
    s.sent.push_back(make());
    s.nextToBurst.push_back(afterBurst);
    afterBurst = false;
    encode(s.sent.back(), s.bytes);
    if (k + 1 < records && rng.chance(0.2)) {
      ++s.bursts;
      s.nextToBurst.back() = true;
      afterBurst = true;
      const auto n = rng.uniformInt(1, 30);
      for (int i = 0; i < n; ++i) s.bytes.push_back(biased(rng, sync, 4));
    }
  }
  return s;
}

/// Checks that every record with no burst next to it came through, that
/// the delivered real records are in order, and that false records (bytes
/// of a burst that happened to frame) stay rare.
template <class Record, class Frame, class Field>
void expectDeliveredAwayFromBursts(const BurstStream<Record>& s, const std::vector<Frame>& frames,
                                   Field field, bool lastMayWait, std::uint64_t seed) {
  std::vector<bool> delivered(s.sent.size(), false);
  std::size_t falseRecords = 0;
  std::size_t lastIndex = 0;
  std::size_t j = 0;  // records are random, so a match is the record itself
  for (const Frame& f : frames) {
    std::size_t k = j;
    while (k < s.sent.size() && !(field(f) == s.sent[k])) ++k;
    if (k == s.sent.size()) {
      ++falseRecords;
      continue;
    }
    ASSERT_GE(k, lastIndex) << "out of order, seed " << seed;
    delivered[k] = true;
    lastIndex = k;
    j = k + 1;
  }
  for (std::size_t k = 0; k < s.sent.size(); ++k) {
    if (lastMayWait && k + 1 == s.sent.size()) continue;
    if (!s.nextToBurst[k]) {
      EXPECT_TRUE(delivered[k]) << "record " << k << " seed " << seed;
    }
  }
  EXPECT_LE(falseRecords, 2 * s.bursts) << seed;
}

BurstStream<IscanPacket> iscanWithBursts(Rng& rng, const IscanLayout& layout) {
  return withBursts<IscanPacket>(
      rng, 400, 0x44, [&] { return randomPacket(rng, layout); },
      [](const IscanPacket& p, Bytes& out) { encodeIscanPacket(p, out); });
}

TEST(DecoderFuzz, IscanGarbageBetweenRecordsCostsOnlyTheRecordsNextToIt) {
  // Hunting must confirm a candidate with the next header (§2.7 step 3),
  // so a packet followed by garbage can be lost while hunting (and in
  // strict mode always). Delivering as soon as a packet is complete cannot
  // tell a stray 0x44 before a header from a first data byte of 0x44, so
  // the packet after a burst can be lost too. No other packet may be.
  for (bool strict : {false, true}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Rng rng(seed);
      const IscanLayout layout;
      const auto s = iscanWithBursts(rng, layout);
      IscanDecoder d(layout, IscanDecoderOptions{.confirmEveryPacket = strict});
      const auto frames = feedRandomChunks<IscanDecoder, IscanFrame>(d, s.bytes, rng);
      expectDeliveredAwayFromBursts(
          s, frames, [](const IscanFrame& f) { return f.packet; }, strict, seed);
      expectBooksBalance(d.counters(), 10, d.pending());
    }
  }
}

TEST(DecoderFuzz, AslGarbageBetweenRecordsCostsOnlyTheRecordsNextToIt) {
  // The 0x80 header is the only byte with bit 7 set (§3.2), so no burst can
  // hide a real header inside a record; only a confirmation can fail.
  for (bool strict : {false, true}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Rng rng(seed);
      const auto s = withBursts<AslRecord>(
          rng, 400, 0x80, [&] { return randomRecord(rng); },
          [](const AslRecord& r, Bytes& out) { encodeAslRecord(r, out); });
      AslDecoder d(AslDecoderOptions{.confirmEveryRecord = strict});
      const auto frames = feedRandomChunks<AslDecoder, AslFrame>(d, s.bytes, rng);
      expectDeliveredAwayFromBursts(
          s, frames, [](const AslFrame& f) { return f.record; }, strict, seed);
      expectBooksBalance(d.counters(), kAslRecordLength, d.pending());
    }
  }
}

TEST(DecoderFuzz, BothRecoverFullyAfterDamageInsideRecords) {
  // Drops, flips and inserted bytes inside the first 200 records; the
  // clean 200 after them must all arrive except the first, which the
  // hunt confirms with the second.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    const IscanLayout layout;
    std::vector<IscanPacket> iscanSent;
    std::vector<AslRecord> aslSent;
    Bytes iscanBytes;
    Bytes aslBytes;
    auto damage = [&rng](Bytes& b, std::size_t from) {
      for (std::size_t i = from; i < b.size(); ++i) {
        if (!rng.chance(0.05)) continue;
        switch (rng.uniformInt(0, 2)) {
          case 0:
            b.erase(b.begin() + static_cast<std::ptrdiff_t>(i));
            break;
          case 1:
            b[i] = static_cast<std::uint8_t>(b[i] ^ (1U << rng.uniformInt(0, 7)));
            break;
          default:
            b.insert(b.begin() + static_cast<std::ptrdiff_t>(i), rng.byte());
            ++i;
            break;
        }
      }
    };
    for (int k = 0; k < 400; ++k) {
      const std::size_t iscanFrom = iscanBytes.size();
      const std::size_t aslFrom = aslBytes.size();
      iscanSent.push_back(randomPacket(rng, layout));
      encodeIscanPacket(iscanSent.back(), iscanBytes);
      aslSent.push_back(randomRecord(rng));
      encodeAslRecord(aslSent.back(), aslBytes);
      if (k < 200) {
        damage(iscanBytes, iscanFrom);
        damage(aslBytes, aslFrom);
      }
    }
    const std::vector<IscanPacket> iscanTail(iscanSent.begin() + 201, iscanSent.end());
    const std::vector<AslRecord> aslTail(aslSent.begin() + 201, aslSent.end());

    IscanDecoder id(layout);
    const auto iframes = feedRandomChunks<IscanDecoder, IscanFrame>(id, iscanBytes, rng);
    const std::vector<IscanFrame> iLast(
        iframes.end() - static_cast<std::ptrdiff_t>(iscanTail.size()), iframes.end());
    EXPECT_EQ(inOrder(iscanTail, iLast, [](const IscanFrame& f) { return f.packet; }),
              iscanTail.size())
        << seed;
    expectBooksBalance(id.counters(), 10, id.pending());

    AslDecoder ad;
    const auto aframes = feedRandomChunks<AslDecoder, AslFrame>(ad, aslBytes, rng);
    const std::vector<AslFrame> aLast(aframes.end() - static_cast<std::ptrdiff_t>(aslTail.size()),
                                      aframes.end());
    EXPECT_EQ(inOrder(aslTail, aLast, [](const AslFrame& f) { return f.record; }), aslTail.size())
        << seed;
    expectBooksBalance(ad.counters(), kAslRecordLength, ad.pending());
  }
}

}  // namespace
}  // namespace director::eye
