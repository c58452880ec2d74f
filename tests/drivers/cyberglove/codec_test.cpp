// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 1: the spec's worked examples (§8) as golden bytes, decoded at every chunk size;
///        encoders byte-exact in both directions; record round trips over every option
///        combination; resynchronisation after each kind of damage.
#include "drivers/cyberglove/codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace director::glove {
namespace {

Bytes hex(std::string_view text) {
  auto b = bytes::fromHex(text);
  EXPECT_TRUE(b) << text;
  return b.value_or(Bytes{});
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// §8: sensor values 10..27 (0x0A..0x1B) of an 18-sensor glove.
Record exampleRecord(RecordKind kind = RecordKind::Poll) {
  Record r;
  r.kind = kind;
  r.count = 18;
  for (std::uint8_t i = 0; i < 18; ++i) r.values[i] = static_cast<std::uint8_t>(10 + i);
  return r;
}

const char* const kSensors10to27 = "0A 0B 0C 0D 0E 0F 10 11 12 13 14 15 16 17 18 19 1A 1B";

struct Decoded {
  std::vector<Record> records;
  std::vector<Reply> replies;
};

Decoded collect(const std::vector<DecoderEvent>& events) {
  Decoded d;
  for (const auto& e : events) {
    if (const auto* r = std::get_if<RecordEvent>(&e)) {
      d.records.push_back(r->record);
    } else {
      d.replies.push_back(std::get<Reply>(e));
    }
  }
  return d;
}

/// Feeds `data` in chunks of `chunk` bytes to a decoder prepared by `setup`.
template <typename Setup>
Decoded decodeInChunks(const Bytes& data, std::size_t chunk, Setup setup,
                       DecoderCounters* counters = nullptr) {
  HostDecoder d;
  setup(d);
  std::vector<DecoderEvent> events;
  for (std::size_t i = 0; i < data.size(); i += chunk) {
    const std::size_t n = std::min(chunk, data.size() - i);
    d.feed(ByteSpan(data).subspan(i, n), kTimeZero + std::chrono::microseconds(i), events);
  }
  if (counters) *counters = d.counters();
  return collect(events);
}

void expectSameReply(const Reply& a, const Reply& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.letter, b.letter);
  EXPECT_EQ(a.payload, b.payload);
  EXPECT_EQ(a.errors, b.errors);
  EXPECT_EQ(a.solicited, b.solicited);
}

/// Decodes at every chunk size from 1 to the whole stream; all must agree.
template <typename Setup>
Decoded decodeAtEveryChunkSize(const Bytes& data, Setup setup) {
  const Decoded whole = decodeInChunks(data, data.size(), setup);
  for (std::size_t chunk = 1; chunk < data.size(); ++chunk) {
    const Decoded d = decodeInChunks(data, chunk, setup);
    EXPECT_EQ(d.records, whole.records) << "chunk " << chunk;
    EXPECT_EQ(d.replies.size(), whole.replies.size()) << "chunk " << chunk;
    for (std::size_t i = 0; i < std::min(d.replies.size(), whole.replies.size()); ++i) {
      expectSameReply(d.replies[i], whole.replies[i]);
    }
  }
  return whole;
}

// --- §8.1 – §8.5 records ---------------------------------------------------------------------

TEST(GloveCodec, Example8_1PollWithDefaults) {
  EXPECT_EQ(encodePoll(), hex("47"));
  const Bytes reply = hex(std::string("47 ") + kSensors10to27 + " 00");
  ASSERT_EQ(reply.size(), 20u);  // "20 bytes, 1.74 ms at 115200"
  EXPECT_EQ(encodeRecord(exampleRecord()), reply);
  const auto d = decodeAtEveryChunkSize(reply, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, false});
  });
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_EQ(d.records[0], exampleRecord());
}

TEST(GloveCodec, Example8_2PollWithStatusByte) {
  EXPECT_EQ(encodeSetBool('U', true), hex("55 01"));
  EXPECT_EQ(encodeSetAck('U'), hex("55 00"));
  const auto ack = decodeAtEveryChunkSize(
      hex("55 00"), [](HostDecoder& h) { h.expect(Expectation::setAck('U')); });
  ASSERT_EQ(ack.replies.size(), 1u);
  EXPECT_EQ(ack.replies[0].kind, ReplyKind::SetAck);
  EXPECT_EQ(ack.replies[0].letter, 'U');
  EXPECT_TRUE(ack.replies[0].ok());

  Record r = exampleRecord();
  r.statusByte = 0x81;
  const Bytes reply = hex(std::string("47 ") + kSensors10to27 + " 81 00");
  ASSERT_EQ(reply.size(), 21u);
  EXPECT_EQ(encodeRecord(r), reply);
  const auto d = decodeAtEveryChunkSize(reply, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, true});
  });
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_EQ(d.records[0], r);
  EXPECT_EQ(decodeStatusByte(*d.records[0].statusByte), (GloveStatus{true, false, false}));
}

TEST(GloveCodec, Example8_3StatusAndTimestamp) {
  EXPECT_EQ(encodeSetBool('D', true), hex("44 01"));
  Record r = exampleRecord();
  r.statusByte = 0x81;
  r.timestamp = 0x00012345;
  const Bytes reply = hex(std::string("47 ") + kSensors10to27 + " 88 45 23 01 01 81 00");
  ASSERT_EQ(reply.size(), 26u);
  EXPECT_EQ(encodeRecord(r), reply);
  const auto d = decodeAtEveryChunkSize(reply, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, true, true});
  });
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_EQ(d.records[0], r);
}

TEST(GloveCodec, Example8_4StreamThenStop) {
  EXPECT_EQ(encodeStream(), hex("53"));
  EXPECT_EQ(encodeControl(kStop), hex("03"));
  const Bytes rec = hex(std::string("53 ") + kSensors10to27 + " 00");
  const Bytes stream = cat({rec, rec, rec, hex("03 00")});
  const auto d = decodeAtEveryChunkSize(stream, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, false});
    h.expect(Expectation::control(kStop));
  });
  ASSERT_EQ(d.records.size(), 3u);
  EXPECT_EQ(d.records[2], exampleRecord(RecordKind::Stream));
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_EQ(d.replies[0].kind, ReplyKind::Control);
  EXPECT_EQ(d.replies[0].letter, kStop);
  EXPECT_TRUE(d.replies[0].solicited);
}

TEST(GloveCodec, Example8_5ErrorsInsideRecords) {
  Record unplugged = exampleRecord();
  unplugged.statusByte = 0x80;
  unplugged.errors.add(ErrorCode::GloveNotPlugged);
  const Bytes eg = hex(std::string("47 ") + kSensors10to27 + " 80 65 67 00");
  EXPECT_EQ(encodeRecord(unplugged), eg);

  Record fast = exampleRecord(RecordKind::Stream);
  fast.errors.add(ErrorCode::SamplingTooFast);
  const Bytes es = hex(std::string("53 ") + kSensors10to27 + " 65 73 00");
  EXPECT_EQ(encodeRecord(fast), es);

  const auto d1 = decodeAtEveryChunkSize(eg, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, true});
  });
  ASSERT_EQ(d1.records.size(), 1u);
  EXPECT_EQ(d1.records[0], unplugged);
  const auto d2 = decodeAtEveryChunkSize(es, [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, false});
  });
  ASSERT_EQ(d2.records.size(), 1u);
  EXPECT_EQ(d2.records[0], fast);

  // VT's tail checker: `e s e g 00` (both).
  Record both = exampleRecord(RecordKind::Stream);
  both.errors.add(ErrorCode::SamplingTooFast);
  both.errors.add(ErrorCode::GloveNotPlugged);
  EXPECT_EQ(encodeRecord(both), hex(std::string("53 ") + kSensors10to27 + " 65 73 65 67 00"));
  // The decoder takes the pairs in any order.
  const auto d3 = decodeInChunks(hex(std::string("53 ") + kSensors10to27 + " 65 67 65 73 00"), 64,
                                 [](HostDecoder& h) {
                                   h.setRecordFormat(RecordFormat{18, false, false});
                                 });
  ASSERT_EQ(d3.records.size(), 1u);
  EXPECT_EQ(d3.records[0].errors, both.errors);
}

TEST(GloveCodec, UnpluggedRecordWithoutSensorBytesIsAccepted) {
  // §12.3: whether the CGIU still sends N sensor bytes when the glove is out
  // is unknown; the decoder takes `G e g 00` as well as the full form.
  const auto d = decodeAtEveryChunkSize(hex("47 65 67 00 53 65 73 65 67 00"), [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, true, true});
  });
  ASSERT_EQ(d.records.size(), 2u);
  EXPECT_EQ(d.records[0].count, 0);
  EXPECT_TRUE(d.records[0].errors.has(ErrorCode::GloveNotPlugged));
  EXPECT_FALSE(d.records[0].timestamp);
  EXPECT_TRUE(d.records[1].errors.has(ErrorCode::SamplingTooFast));
  // Sensor values that happen to read `e g` are still sensor values.
  Record r = exampleRecord();
  r.values[0] = 'e';
  r.values[1] = 'g';
  const auto full = decodeAtEveryChunkSize(encodeRecord(r), [](HostDecoder& h) {
    h.setRecordFormat(RecordFormat{18, false, false});
  });
  ASSERT_EQ(full.records.size(), 1u);
  EXPECT_EQ(full.records[0], r);
}

// --- §8.6 queries and sets ------------------------------------------------------------------

struct QueryRow {
  std::uint8_t letter;
  std::size_t payload;
  const char* host;
  const char* device;
  const char* expectedPayload;
};

TEST(GloveCodec, Example8_6Queries) {
  const QueryRow rows[] = {
      {'S', 1, "3F 53", "3F 53 12 00", "12"},
      {'G', 1, "3F 47", "3F 47 03 00", "03"},
      {'K', 3, "3F 4B", "3F 4B 3F BB 7B 00", "3F BB 7B"},
      {'M', 3, "3F 4D", "3F 4D 3F BB 7B 00", "3F BB 7B"},
      {'N', 1, "3F 4E", "3F 4E 12 00", "12"},
      {'R', 1, "3F 52", "3F 52 01 00", "01"},
      {'U', 1, "3F 55", "3F 55 00 00", "00"},  // the payload 0x00 is not the terminator
      {'T', 4, "3F 54", "3F 54 04 80 00 01 00", "04 80 00 01"},
      {'P', 3, "3F 50", "3F 50 81 D8 00 00", "81 D8 00"},
  };
  for (const QueryRow& row : rows) {
    SCOPED_TRACE(std::string(1, static_cast<char>(row.letter)));
    EXPECT_EQ(encodeQuery(row.letter), hex(row.host));
    EXPECT_EQ(encodeQueryReply(row.letter, hex(row.expectedPayload)), hex(row.device));
    const auto d = decodeAtEveryChunkSize(hex(row.device), [&](HostDecoder& h) {
      h.expect(Expectation::query(row.letter, row.payload));
    });
    ASSERT_EQ(d.replies.size(), 1u);
    EXPECT_EQ(d.replies[0].kind, ReplyKind::Query);
    EXPECT_EQ(d.replies[0].letter, row.letter);
    EXPECT_EQ(d.replies[0].payload, hex(row.expectedPayload));
    EXPECT_TRUE(d.replies[0].ok());
  }
}

TEST(GloveCodec, Example8_6Sets) {
  EXPECT_EQ(encodeSetCount(18), hex("4E 12"));
  EXPECT_EQ(encodeSetMask(kMask18), hex("4D 3F BB 7B"));
  EXPECT_EQ(encodeSetBool('F', false), hex("46 00"));
  EXPECT_EQ(encodeSetBool('L', true), hex("4C 01"));
  EXPECT_EQ(encodeSetPeriod(SamplePeriod{1152, 1}), hex("54 04 80 00 01"));  // §6.1
  EXPECT_EQ(encodeSetFlags(0x00D881), hex("50 81 D8 00"));
  for (const char* ack : {"4E 00", "4D 00", "46 00", "4C 00", "54 00"}) {
    const Bytes b = hex(ack);
    const auto d =
        decodeAtEveryChunkSize(b, [&](HostDecoder& h) { h.expect(Expectation::setAck(b[0])); });
    ASSERT_EQ(d.replies.size(), 1u) << ack;
    EXPECT_EQ(d.replies[0].letter, b[0]);
    EXPECT_TRUE(d.replies[0].ok());
  }
}

TEST(GloveCodec, Example8_6Reset) {
  EXPECT_EQ(encodeControl(kReset), hex("12"));
  EXPECT_EQ(encodeControlReply(kReset), hex("12 0D 0A 00"));
  EXPECT_EQ(encodeControlReply(kStop), hex("03 00"));
  EXPECT_EQ(encodeControlReply(kReinit), hex("09 0D 0A 00"));
  EXPECT_EQ(encodeCaretReply('R'), hex("5E 52 0D 0A 00"));
  const auto d = decodeAtEveryChunkSize(
      hex("12 0D 0A 00"), [](HostDecoder& h) { h.expect(Expectation::control(kReset)); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_EQ(d.replies[0].letter, kReset);
  EXPECT_TRUE(d.replies[0].solicited);
  // Unasked, the same bytes are an unsolicited restart banner.
  const auto u = decodeInChunks(hex("12 0D 0A 00"), 4, [](HostDecoder&) {});
  ASSERT_EQ(u.replies.size(), 1u);
  EXPECT_FALSE(u.replies[0].solicited);
  // The caret form (ASR) and, when expected, the short form are accepted too.
  const auto c = decodeInChunks(hex("5E 52 0D 0A 00"), 1,
                                [](HostDecoder& h) { h.expect(Expectation::control(kReset)); });
  ASSERT_EQ(c.replies.size(), 1u);
  EXPECT_TRUE(c.replies[0].caret);
  EXPECT_EQ(c.replies[0].letter, 'R');
  const auto s = decodeInChunks(hex("12 00"), 1,
                                [](HostDecoder& h) { h.expect(Expectation::control(kReset)); });
  ASSERT_EQ(s.replies.size(), 1u);
  EXPECT_EQ(s.replies[0].letter, kReset);
  // Unasked, `12 00` is taken for garbage: random bytes spell it too often.
  DecoderCounters counters;
  EXPECT_TRUE(decodeInChunks(
                  hex("12 00 03 00"), 1, [](HostDecoder&) {}, &counters)
                  .replies.empty());
  EXPECT_EQ(counters.bytesDiscarded, 4u);
}

// --- error reply variants (§2: UNCERTAIN framing; the driver accepts all) ----------------------

TEST(GloveCodec, SetErrorsInEitherForm) {
  EXPECT_EQ(encodeSetError('N', ErrorCode::BadNumber), hex("4E 65 6E 00"));
  EXPECT_EQ(encodeUnknownCommand(), hex("65 3F 00"));
  for (const char* bytesText : {"4E 65 6E 00", "65 6E 00"}) {
    const auto d = decodeAtEveryChunkSize(
        hex(bytesText), [](HostDecoder& h) { h.expect(Expectation::setAck('N')); });
    ASSERT_EQ(d.replies.size(), 1u) << bytesText;
    EXPECT_EQ(d.replies[0].kind, ReplyKind::SetAck);
    EXPECT_TRUE(d.replies[0].errors.has(ErrorCode::BadNumber)) << bytesText;
  }
}

TEST(GloveCodec, QueryErrorsInEveryForm) {
  // FREEVR's form: the reply starts with `e`.
  auto d = decodeAtEveryChunkSize(hex("65 3F 00"),
                                  [](HostDecoder& h) { h.expect(Expectation::query('V', 4)); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_TRUE(d.replies[0].errors.has(ErrorCode::UnknownCommand));
  // PYSER's order, one-byte payload: unambiguous at once.
  d = decodeAtEveryChunkSize(hex("3F 53 65 3F 00"),
                             [](HostDecoder& h) { h.expect(Expectation::query('S', 1)); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_TRUE(d.replies[0].errors.has(ErrorCode::UnknownCommand));
  // Longer payload: `? V e ? 00` could be the start of a payload; it is
  // resolved when the line goes quiet (expire).
  HostDecoder h;
  h.expect(Expectation::query('V', 4));
  std::vector<DecoderEvent> events;
  h.feed(hex("3F 56 65 3F 00"), kTimeZero, events);
  EXPECT_TRUE(events.empty());
  h.expire(events);
  auto e = collect(events);
  ASSERT_EQ(e.replies.size(), 1u);
  EXPECT_TRUE(e.replies[0].errors.has(ErrorCode::UnknownCommand));
  // ... and a payload that merely starts with `e ? 00` is a payload.
  d = decodeAtEveryChunkSize(hex("3F 56 65 3F 00 00 00"),
                             [](HostDecoder& x) { x.expect(Expectation::query('V', 4)); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_EQ(d.replies[0].payload, hex("65 3F 00 00"));
  EXPECT_TRUE(d.replies[0].ok());
  // The error form followed by more bytes than a payload: the error, then rescan.
  HostDecoder h2;
  h2.expect(Expectation::query('V', 4));
  h2.setRecordFormat(RecordFormat{1, false, false});
  events.clear();
  h2.feed(hex("3F 56 65 3F 00 53 09 00"), kTimeZero, events);
  e = collect(events);
  ASSERT_EQ(e.replies.size(), 1u);
  EXPECT_TRUE(e.replies[0].errors.has(ErrorCode::UnknownCommand));
  ASSERT_EQ(e.records.size(), 1u);
  EXPECT_EQ(e.records[0].values[0], 0x09);
}

TEST(GloveCodec, TextQueries) {
  const std::string text = "CyberGlove\r\nv1\r\n";
  Bytes reply = encodeQueryReply('i', Bytes(text.begin(), text.end()));
  const auto d =
      decodeAtEveryChunkSize(reply, [](HostDecoder& h) { h.expect(Expectation::queryText('i')); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_EQ(std::string(d.replies[0].payload.begin(), d.replies[0].payload.end()), text);
  const auto err = decodeInChunks(hex("3F 69 65 3F 00"), 1,
                                  [](HostDecoder& h) { h.expect(Expectation::queryText('i')); });
  ASSERT_EQ(err.replies.size(), 1u);
  EXPECT_TRUE(err.replies[0].errors.has(ErrorCode::UnknownCommand));
}

// --- ASCII dialect ------------------------------------------------------------------------

TEST(GloveCodec, AsciiCommandForms) {
  const std::array<long, 2> t{1152, 1};
  EXPECT_EQ(encodeAsciiSet('T', t), Bytes({'t', ' ', '1', '1', '5', '2', ' ', '1', '\r'}));
  const std::array<long, 1> u{1};
  EXPECT_EQ(encodeAsciiSet('U', u), Bytes({'u', ' ', '1', '\r'}));
  EXPECT_EQ(encodeAsciiQuery('L'), Bytes({'l', ' ', '?', '\r'}));

  auto p = parseAsciiLine("t 1152 1");
  ASSERT_TRUE(p.command);
  EXPECT_EQ(p.command->letter, 't');
  EXPECT_EQ(p.command->args, (std::vector<long>{1152, 1}));
  p = parseAsciiLine("l ?");
  ASSERT_TRUE(p.command);
  EXPECT_TRUE(p.command->query);
  p = parseAsciiLine("co 3 120");  // PYSER's `CO idx val`
  ASSERT_TRUE(p.command);
  EXPECT_EQ(p.command->sub, 'O');
  EXPECT_EQ(p.command->args, (std::vector<long>{3, 120}));
  p = parseAsciiLine("c g 2 7");
  ASSERT_TRUE(p.command);
  EXPECT_EQ(p.command->sub, 'G');
  EXPECT_EQ(parseAsciiLine("t 99999 1").error, ErrorCode::BadNumber);
  EXPECT_EQ(parseAsciiLine("t x").error, ErrorCode::BadNumber);
  EXPECT_EQ(parseAsciiLine("l ? 3").error, ErrorCode::BadNumber);
}

TEST(GloveCodec, AsciiRepliesWithAndWithoutEcho) {
  for (const char* text : {"t 1152 1\r\n", "t 1152 1\r", ""}) {
    Bytes reply(text, text + std::strlen(text));
    reply.push_back(0);
    const auto d =
        decodeAtEveryChunkSize(reply, [](HostDecoder& h) { h.expect(Expectation::ascii()); });
    ASSERT_EQ(d.replies.size(), 1u) << text;
    EXPECT_EQ(d.replies[0].kind, ReplyKind::Ascii);
    EXPECT_TRUE(d.replies[0].ok());
  }
  const std::string bad = std::string("t 1 2 3\r\ne") + "n";
  Bytes reply(bad.begin(), bad.end());
  reply.push_back(0);
  const auto d = decodeInChunks(reply, 3, [](HostDecoder& h) { h.expect(Expectation::ascii()); });
  ASSERT_EQ(d.replies.size(), 1u);
  EXPECT_TRUE(d.replies[0].errors.has(ErrorCode::BadNumber));
}

TEST(GloveCodec, AsciiRecordsRoundTrip) {
  Record r = exampleRecord();
  const Bytes b = encodeAsciiRecord(r);
  const std::string text(b.begin(), b.end() - 1);
  EXPECT_EQ(text, "g 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27\r\n");
  EXPECT_EQ(b.back(), 0);
  EXPECT_EQ(parseAsciiRecord(text, r.format()), r);
  r.kind = RecordKind::Stream;
  r.timestamp = 123456;
  r.statusByte = 0x81;
  r.errors.add(ErrorCode::GloveNotPlugged);
  const Bytes b2 = encodeAsciiRecord(r);
  EXPECT_EQ(parseAsciiRecord(std::string(b2.begin(), b2.end()), r.format()), r);
  // The SO sample (22 values).
  const auto so =
      parseAsciiRecord("g 1 76 93 113 89 42 20 77 98 106 117 81 62 23 52 60 34 68 57 254 92 26\r",
                       RecordFormat{22, false, false});
  ASSERT_TRUE(so);
  EXPECT_EQ(so->values[0], 1);
  EXPECT_EQ(so->values[19], 254);
  EXPECT_FALSE(parseAsciiRecord("g 1 2 3", RecordFormat{22, false, false}));
}

// --- round trips over every option combination ------------------------------------------------

TEST(GloveCodec, RecordRoundTripEveryOptionCombination) {
  int checked = 0;
  for (std::uint8_t n = 1; n <= kMaskBits; ++n) {
    for (int d = 0; d < 2; ++d) {
      for (int u = 0; u < 2; ++u) {
        for (int errs = 0; errs < 32; ++errs) {
          for (RecordKind kind : {RecordKind::Poll, RecordKind::Stream}) {
            Record r;
            r.kind = kind;
            r.count = n;
            for (std::uint8_t i = 0; i < n; ++i) {
              r.values[i] = static_cast<std::uint8_t>(1 + (i * 37 + errs * 11 + n) % 255);
            }
            if (d) r.timestamp = 0x01000000u * n + 0x00FF00u * static_cast<std::uint32_t>(errs);
            if (u)
              r.statusByte = encodeStatusByte({(errs & 1) != 0, (errs & 2) != 0, (errs & 4) != 0});
            const ErrorCode codes[] = {ErrorCode::SamplingTooFast, ErrorCode::SyncTooFast,
                                       ErrorCode::GloveNotPlugged, ErrorCode::UnknownCommand,
                                       ErrorCode::BadNumber};
            for (int k = 0; k < 5; ++k) {
              if (errs & (1 << k)) r.errors.add(codes[k]);
            }
            const Bytes b = encodeRecord(r);
            ASSERT_EQ(b.size(), recordLength(r.format(), r.errors));
            const auto got = decodeInChunks(b, 1 + (checked % 7),
                                            [&](HostDecoder& h) { h.setRecordFormat(r.format()); });
            ASSERT_EQ(got.records.size(), 1u);
            ASSERT_EQ(got.records[0], r);
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 24 * 2 * 2 * 32 * 2);
}

TEST(GloveCodec, LayoutTableOffsets) {
  const auto t = recordLayout(RecordFormat{18, true, true}, 2);
  EXPECT_EQ(t[0].offset, 0u);
  EXPECT_EQ(t[1].offset, 1u);
  EXPECT_EQ(t[1].length, 18u);
  EXPECT_EQ(t[2].offset, 19u);
  EXPECT_EQ(t[2].length, 5u);
  EXPECT_EQ(t[3].offset, 24u);
  EXPECT_EQ(t[4].offset, 25u);
  EXPECT_EQ(t[4].length, 4u);
  EXPECT_EQ(t[5].offset, 29u);
  // §4.1 sizes with the default mask.
  EXPECT_EQ(recordLength(RecordFormat{18, false, false}), 20u);
  EXPECT_EQ(recordLength(RecordFormat{18, false, true}), 21u);
  EXPECT_EQ(recordLength(RecordFormat{18, true, true}), 26u);
  EXPECT_EQ(recordLength(RecordFormat{22, false, false}), 24u);
  EXPECT_EQ(recordLength(RecordFormat{22, false, true}), 25u);
  EXPECT_EQ(recordLength(RecordFormat{22, true, true}), 30u);
}

// --- resynchronisation -----------------------------------------------------------------------

class GloveResync : public ::testing::Test {
 protected:
  static constexpr RecordFormat kFormat{18, true, true};
  std::vector<Record> records;
  std::vector<Bytes> encoded;

  void SetUp() override {
    for (int k = 0; k < 6; ++k) {
      Record r;
      r.kind = RecordKind::Stream;
      r.count = 18;
      // Sensor values that include the header bytes 'S' and 'G', 'e' and the
      // control bytes, to make false starts likely.
      for (std::uint8_t i = 0; i < 18; ++i) {
        static constexpr std::uint8_t kTricky[] = {'S', 'G', 'e', 0x03, 0x12, 's', 'g', 0xFF, 1};
        r.values[i] = kTricky[(i + k) % 9];
      }
      r.timestamp = 0x00010000u * static_cast<std::uint32_t>(k);  // zero bytes → stand-ins
      r.statusByte = 0x81;
      records.push_back(r);
      encoded.push_back(encodeRecord(r));
    }
  }

  Decoded run(const Bytes& stream, DecoderCounters* counters = nullptr) {
    const Decoded whole = decodeInChunks(
        stream, stream.size(), [](HostDecoder& h) { h.setRecordFormat(kFormat); }, counters);
    // Same result at every chunk size.
    for (std::size_t chunk = 1; chunk < stream.size(); chunk += 5) {
      EXPECT_EQ(
          decodeInChunks(stream, chunk, [](HostDecoder& h) { h.setRecordFormat(kFormat); }).records,
          whole.records)
          << chunk;
    }
    return whole;
  }

  std::vector<Record> except(std::initializer_list<int> lost) const {
    std::vector<Record> out;
    for (int k = 0; k < static_cast<int>(records.size()); ++k) {
      if (std::find(lost.begin(), lost.end(), k) == lost.end()) out.push_back(records[k]);
    }
    return out;
  }

  Bytes joined(const std::vector<Bytes>& parts) const {
    Bytes out;
    for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
  }
};

TEST_F(GloveResync, CleanStream) {
  DecoderCounters c;
  EXPECT_EQ(run(joined(encoded), &c).records, records);
  EXPECT_EQ(c.bytesDiscarded, 0u);
  EXPECT_EQ(c.resyncs, 0u);
}

TEST_F(GloveResync, LostSensorByteLosesOnlyThatRecord) {
  auto parts = encoded;
  parts[2].erase(parts[2].begin() + 7);
  DecoderCounters c;
  EXPECT_EQ(run(joined(parts), &c).records, except({2}));
  EXPECT_EQ(c.bytesDiscarded, parts[2].size());
  EXPECT_EQ(c.bytesIn, c.bytesInFrames + c.bytesDiscarded);
}

TEST_F(GloveResync, LostTerminatorLosesOnlyThatRecord) {
  // VT's "skip to the next NUL" would lose record 3 as well.
  auto parts = encoded;
  parts[2].pop_back();
  EXPECT_EQ(run(joined(parts)).records, except({2}));
}

TEST_F(GloveResync, LostHeaderLosesOnlyThatRecord) {
  auto parts = encoded;
  parts[1].erase(parts[1].begin());
  EXPECT_EQ(run(joined(parts)).records, except({1}));
}

TEST_F(GloveResync, ExtraByteLosesOnlyThatRecord) {
  auto parts = encoded;
  parts[3].insert(parts[3].begin() + 10, 0x42);
  EXPECT_EQ(run(joined(parts)).records, except({3}));
}

TEST_F(GloveResync, TruncatedRecordLosesOnlyThatRecord) {
  auto parts = encoded;
  parts[2].resize(9);
  EXPECT_EQ(run(joined(parts)).records, except({2}));
}

TEST_F(GloveResync, ZeroInASensorSlotIsRejected) {
  // §9.6: discard any record with a 0x00 in a sensor slot.
  auto parts = encoded;
  parts[4][5] = 0;
  EXPECT_EQ(run(joined(parts)).records, except({4}));
}

TEST_F(GloveResync, GarbageBetweenRecordsIsDiscardedAndCounted) {
  auto parts = encoded;
  const Bytes garbage = hex("01 02 00 FF 65 73 00 10 20 30 00 00 7F");
  parts.insert(parts.begin() + 3, garbage);
  DecoderCounters c;
  EXPECT_EQ(run(joined(parts), &c).records, records);
  EXPECT_EQ(c.bytesDiscarded, garbage.size());
  EXPECT_GE(c.bytesIn, c.bytesInFrames);
}

TEST_F(GloveResync, FlippedTerminatorIsCaught) {
  auto parts = encoded;
  parts[1].back() = 0x53;  // the NUL became an 'S'
  EXPECT_EQ(run(joined(parts)).records, except({1}));
}

TEST(GloveCodecDecoder, RecordsIgnoredWithoutAFormat) {
  HostDecoder d;
  std::vector<DecoderEvent> events;
  d.feed(encodeRecord(exampleRecord()), kTimeZero, events);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(d.counters().bytesDiscarded, 20u);
}

TEST(GloveCodecDecoder, InstantsOfFirstAndLastByte) {
  HostDecoder d;
  d.setRecordFormat(RecordFormat{18, false, false});
  std::vector<DecoderEvent> events;
  const Bytes b = encodeRecord(exampleRecord());
  for (std::size_t i = 0; i < b.size(); ++i) {
    d.feed(ByteSpan(b).subspan(i, 1), kTimeZero + std::chrono::microseconds(100 * i), events);
  }
  ASSERT_EQ(events.size(), 1u);
  const auto& r = std::get<RecordEvent>(events[0]);
  EXPECT_EQ(r.firstByte, kTimeZero);
  EXPECT_EQ(r.lastByte, kTimeZero + 1900us);
}

TEST(GloveCodecDevice, CommandDecoderReadsEveryBinaryShape) {
  CommandDecoder d(18);
  std::vector<HostCommand> out;
  for (std::uint8_t b : hex("55 01 4D 3F BB 7B 54 04 80 03 01 3F 53 12 47 53 03 5E 52 0D 0A 00")) {
    d.feed(b, out);
  }
  using K = HostCommand::Kind;
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out[0].kind, K::Set);
  EXPECT_EQ(out[0].letter, 'U');
  EXPECT_EQ(out[0].args, hex("01"));
  EXPECT_EQ(out[1].args, hex("3F BB 7B"));
  EXPECT_EQ(out[2].letter, 'T');
  EXPECT_EQ(out[2].args, hex("04 80 03 01"));  // 0x03 inside the words is data, not Ctrl-C (§1)
  EXPECT_EQ(out[3].kind, K::Query);
  EXPECT_EQ(out[3].letter, 'S');
  EXPECT_EQ(out[4].kind, K::Control);
  EXPECT_EQ(out[4].letter, kReset);
  EXPECT_EQ(out[5].kind, K::Poll);
  EXPECT_EQ(out[6].kind, K::Stream);
  EXPECT_EQ(out[7].kind, K::Control);
  EXPECT_EQ(out[8].kind, K::Caret);
  EXPECT_EQ(out[8].letter, 'R');
  EXPECT_TRUE(d.idle());
}

TEST(GloveCodecDevice, CommandDecoderVariableArguments) {
  CommandDecoder d(18);
  std::vector<HostCommand> out;
  Bytes ca{'C', 'A'};
  for (int i = 0; i < 36; ++i) ca.push_back(static_cast<std::uint8_t>(i));
  for (std::uint8_t b :
       cat({ca, hex("43 4F 02 09"), hex("41 02 00 10 05 20"), hex("41 FF 01 02 03 04 05 06")})) {
    d.feed(b, out);
  }
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].args.size(), 37u);
  EXPECT_EQ(out[1].args, hex("4F 02 09"));
  EXPECT_EQ(out[2].args, hex("02 00 10 05 20"));
  EXPECT_EQ(out[3].args.size(), 7u);
}

TEST(GloveCodecDevice, CommandDecoderAsciiLines) {
  CommandDecoder d(18);
  std::vector<HostCommand> out;
  for (char c : std::string("u 1\r")) d.feed(static_cast<std::uint8_t>(c), out);
  using K = HostCommand::Kind;
  ASSERT_EQ(out.size(), 6u);  // echo u, ' ', 1, CR, LF, then the line
  Bytes echo;
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(out[i].kind, K::Echo);
    echo.push_back(out[i].letter);
  }
  EXPECT_EQ(echo, Bytes({'u', ' ', '1', '\r', '\n'}));
  EXPECT_EQ(out[5].kind, K::AsciiLine);
  EXPECT_EQ(out[5].line, "u 1");
  out.clear();
  // Ctrl-C aborts a half-typed line.
  for (std::uint8_t b : Bytes({'t', ' ', '1', kStop})) d.feed(b, out);
  EXPECT_EQ(out.back().kind, K::Control);
  EXPECT_TRUE(d.idle());
  out.clear();
  d.feed('g', out);
  d.feed('s', out);
  d.feed('K', out);  // a query-only letter without `?`
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].kind, K::AsciiPoll);
  EXPECT_EQ(out[1].kind, K::AsciiStream);
  EXPECT_EQ(out[2].kind, K::Unknown);
}

}  // namespace
}  // namespace director::glove
