// SPDX-License-Identifier: MIT
/// @file
/// @brief Seeded random input for the host decoder: random bytes under every expectation, and
///        record streams with random damage. Reproducible: the seed is in each test's name.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/random.hpp"
#include "drivers/cyberglove/codec.hpp"

namespace director::glove {
namespace {

std::uint64_t heldBytes(const HostDecoder& d, std::uint64_t in) {
  const auto& c = d.counters();
  return in - c.bytesInFrames - c.bytesDiscarded;
}

TEST(GloveDecoderFuzz, RandomBytesUnderEveryExpectationSeed7) {
  Rng rng(7);
  const Expectation expectations[] = {Expectation::none(),         Expectation::setAck('T'),
                                      Expectation::query('V', 4),  Expectation::query('S', 1),
                                      Expectation::queryText('i'), Expectation::control(kStop),
                                      Expectation::ascii(),        Expectation::query('C', 44)};
  for (int round = 0; round < 400; ++round) {
    HostDecoder d;
    if (rng.chance(0.7)) {
      d.setRecordFormat(RecordFormat{static_cast<std::uint8_t>(rng.uniformInt(1, 24)),
                                     rng.chance(0.5), rng.chance(0.5)});
    }
    d.expect(expectations[rng.uniformInt(0, 7)]);
    std::vector<DecoderEvent> events;
    std::uint64_t in = 0;
    const int chunks = static_cast<int>(rng.uniformInt(1, 40));
    for (int c = 0; c < chunks; ++c) {
      Bytes chunk(static_cast<std::size_t>(rng.uniformInt(0, 64)));
      for (auto& b : chunk) {
        // Bias towards the bytes that start frames and end them.
        const int pick = static_cast<int>(rng.uniformInt(0, 9));
        b = pick == 0 ? 0 : pick == 1 ? 'S' : pick == 2 ? 'e' : pick == 3 ? '?' : rng.byte();
      }
      d.feed(chunk, kTimeZero, events);
      in += chunk.size();
      ASSERT_EQ(d.counters().bytesIn, in);
      ASSERT_LE(heldBytes(d, in), 8192u + 64u);
      if (rng.chance(0.1)) d.expire(events);
      if (rng.chance(0.05)) d.expect(expectations[rng.uniformInt(0, 7)]);
    }
    d.expire(events);
    EXPECT_EQ(heldBytes(d, in), 0u) << "round " << round;
    for (const auto& e : events) {
      if (const auto* r = std::get_if<RecordEvent>(&e)) {
        for (std::uint8_t v : r->record.sensorValues()) ASSERT_NE(v, 0);
      }
    }
  }
}

Record randomRecord(Rng& rng, const RecordFormat& f) {
  Record r;
  r.kind = rng.chance(0.5) ? RecordKind::Stream : RecordKind::Poll;
  r.count = f.sensors;
  for (std::size_t i = 0; i < f.sensors; ++i) {
    r.values[i] = static_cast<std::uint8_t>(rng.uniformInt(1, 255));
  }
  if (f.timestamp) r.timestamp = static_cast<std::uint32_t>(rng.nextU64());
  if (f.status)
    r.statusByte = encodeStatusByte({rng.chance(0.9), rng.chance(0.5), rng.chance(0.5)});
  if (rng.chance(0.1)) r.errors.add(ErrorCode::GloveNotPlugged);
  if (rng.chance(0.1)) r.errors.add(ErrorCode::SamplingTooFast);
  return r;
}

TEST(GloveDecoderFuzz, DamagedStreamsKeepEveryUndamagedRecordSeed11) {
  Rng rng(11);
  std::uint64_t expectedTotal = 0;
  std::uint64_t recoveredTotal = 0;
  for (int round = 0; round < 300; ++round) {
    const RecordFormat f{static_cast<std::uint8_t>(rng.uniformInt(1, 22)), rng.chance(0.5),
                         rng.chance(0.5)};
    std::vector<Record> sent;
    std::vector<bool> damaged;
    Bytes stream;
    for (int k = 0; k < 40; ++k) {
      const Record r = randomRecord(rng, f);
      Bytes b = encodeRecord(r);
      bool hurt = false;
      const int what = static_cast<int>(rng.uniformInt(0, 19));
      if (what == 0) {  // lose a byte
        b.erase(b.begin() + rng.uniformInt(0, static_cast<std::int64_t>(b.size()) - 1));
        hurt = true;
      } else if (what == 1) {  // an extra byte inside
        b.insert(b.begin() + rng.uniformInt(1, static_cast<std::int64_t>(b.size()) - 1),
                 rng.byte());
        hurt = true;
      } else if (what == 2) {  // a flipped bit
        auto& x =
            b[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(b.size()) - 1))];
        x = static_cast<std::uint8_t>(x ^ (1u << rng.uniformInt(0, 7)));
        hurt = true;
      } else if (what == 3) {  // truncated
        b.resize(
            static_cast<std::size_t>(rng.uniformInt(1, static_cast<std::int64_t>(b.size()) - 1)));
        hurt = true;
      }
      stream.insert(stream.end(), b.begin(), b.end());
      if (what == 4) {  // garbage between records (hurts nobody, in principle)
        for (int g = 0, n = static_cast<int>(rng.uniformInt(1, 30)); g < n; ++g)
          stream.push_back(rng.byte());
      }
      sent.push_back(r);
      damaged.push_back(hurt);
    }
    HostDecoder d;
    d.setRecordFormat(f);
    std::vector<DecoderEvent> events;
    for (std::size_t i = 0; i < stream.size();) {
      const std::size_t n =
          std::min<std::size_t>(stream.size() - i, static_cast<std::size_t>(rng.uniformInt(1, 50)));
      d.feed(ByteSpan(stream).subspan(i, n), kTimeZero, events);
      i += n;
    }
    std::vector<Record> got;
    for (const auto& e : events) {
      // Garbage can spell a control reply (`03 00`); only records count here.
      if (const auto* r = std::get_if<RecordEvent>(&e)) got.push_back(r->record);
    }
    // Every record that was undamaged, and whose predecessor was too, comes
    // out, in order (a damaged record may at worst make one false record
    // out of its own bytes).
    std::size_t at = 0;
    for (std::size_t k = 0; k < sent.size(); ++k) {
      if (damaged[k] || (k > 0 && damaged[k - 1])) continue;
      ++expectedTotal;
      const auto it = std::find(got.begin() + static_cast<std::ptrdiff_t>(at), got.end(), sent[k]);
      ASSERT_NE(it, got.end()) << "round " << round << " record " << k;
      at = static_cast<std::size_t>(it - got.begin()) + 1;
      ++recoveredTotal;
    }
    const auto& c = d.counters();
    EXPECT_EQ(c.bytesIn, stream.size());
    EXPECT_EQ(c.bytesIn, c.bytesInFrames + c.bytesDiscarded + heldBytes(d, c.bytesIn));
  }
  EXPECT_EQ(recoveredTotal, expectedTotal);
  EXPECT_GT(expectedTotal, 5000u);
}

TEST(GloveDecoderFuzz, RandomQueryPayloadsParseByLengthSeed3) {
  Rng rng(3);
  for (int round = 0; round < 2000; ++round) {
    const std::size_t len = static_cast<std::size_t>(rng.uniformInt(1, 44));
    Bytes payload(len);
    for (auto& b : payload) b = rng.chance(0.3) ? 0 : rng.byte();  // NULs inside (§3.5)
    const Bytes reply = encodeQueryReply('C', payload);
    HostDecoder d;
    d.expect(Expectation::query('C', len));
    std::vector<DecoderEvent> events;
    d.feed(reply, kTimeZero, events);
    if (events.empty()) d.expire(events);  // a payload starting `e c 00` waits for quiet
    ASSERT_EQ(events.size(), 1u) << round;
    const Reply& r = std::get<Reply>(events[0]);
    if (r.ok()) {
      EXPECT_EQ(r.payload, payload);
    } else {
      // Only possible when the payload itself reads `e c 00 ...` and is longer than 2.
      EXPECT_EQ(payload[0], kErrorLead);
    }
  }
}

}  // namespace
}  // namespace director::glove
