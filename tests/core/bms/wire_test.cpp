// SPDX-License-Identifier: MIT
/// @file
/// @brief The decoders' error handling (protocol § 2, § 4.4) and the semantic checks of a
///        configuration (§ 3.1).
#include <gtest/gtest.h>

#include <set>

#include "core/bms/values.hpp"
#include "core/bms/wire.hpp"
#include "core/random.hpp"

namespace director::bms {
namespace {

DecodeError serverSideError(const bytes::Bytes& data) {
  ServerSideDecoder decoder;
  decoder.feed(data);
  ClientMessage m;
  while (decoder.next(m) == ServerSideDecoder::Step::Message) {
  }
  EXPECT_TRUE(decoder.error().has_value()) << bytes::toHex(data);
  return decoder.error().value_or(DecodeError{});
}

bytes::Bytes hex(std::string_view text) {
  return *bytes::fromHex(text);
}

TEST(Wire, UnknownOrWrongDirectionTypesAreRejected) {
  EXPECT_EQ(serverSideError(hex("05 00 00 00")).code, ErrorCode::UnknownType);
  // A server message sent to the server.
  const auto e = serverSideError(encode(ErrorMessage{ErrorCode::Malformed, "x"}));
  EXPECT_EQ(e.code, ErrorCode::UnknownType);
  EXPECT_NE(e.reason.find("0x84"), std::string::npos) << e.reason;
}

TEST(Wire, LengthsAreCheckedFromTheHeaderAlone) {
  // A HELLO header claiming 19 bytes fails before any payload arrives.
  ServerSideDecoder decoder;
  decoder.feed(hex("01 00 00 13"));
  ClientMessage m;
  EXPECT_EQ(decoder.next(m), ServerSideDecoder::Step::Error);
  EXPECT_EQ(decoder.error()->code, ErrorCode::Malformed);
  EXPECT_NE(decoder.error()->reason.find("must be 20"), std::string::npos)
      << decoder.error()->reason;
  EXPECT_EQ(serverSideError(hex("03 00 00 01 00")).code,
            ErrorCode::Malformed);  // POLL with a payload
}

TEST(Wire, ReservedBytesMustBeZero) {
  EXPECT_EQ(serverSideError(hex("03 01 00 00")).code, ErrorCode::Malformed);
  auto hello = encode(Hello{1, {body::kMaskLA, 50'000, Mode::Stream}});
  hello[4 + 5] = 1;  // HELLO reserved
  EXPECT_EQ(serverSideError(hello).code, ErrorCode::Malformed);
  auto configure = encode(Configure{{body::kMaskLA, 50'000, Mode::Stream}});
  configure[4 + 11] = 1;  // configuration block reserved
  EXPECT_EQ(serverSideError(configure).code, ErrorCode::Malformed);
}

TEST(Wire, HelloMagicVersionAndModeAreChecked) {
  auto hello = encode(Hello{1, {body::kMaskLA, 50'000, Mode::Stream}});
  auto badMagic = hello;
  badMagic[4] = 'X';
  EXPECT_EQ(serverSideError(badMagic).code, ErrorCode::BadMagic);
  auto version0 = hello;
  version0[8] = 0;
  EXPECT_EQ(serverSideError(version0).code, ErrorCode::UnsupportedVersion);
  auto mode = hello;
  mode[4 + 16] = 2;
  const auto e = serverSideError(mode);
  EXPECT_EQ(e.code, ErrorCode::OutOfRange);
  EXPECT_NE(e.reason.find("mode 2"), std::string::npos) << e.reason;
}

TEST(Wire, ALaterVersionsHelloIsAcceptedForNegotiation) {
  auto hello = encode(Hello{7, {body::kMaskLA, 50'000, Mode::Stream}});
  EXPECT_EQ(std::get<Hello>(std::get<ClientMessage>(decodeClientMessage(hello))).version, 7);
}

TEST(Wire, ErrorsAreStickyAndCarryTheStreamOffset) {
  ServerSideDecoder decoder;
  bytes::Bytes data = encode(Poll{});
  const auto junk = hex("7F 00 00 00");
  data.insert(data.end(), junk.begin(), junk.end());
  const auto more = encode(Poll{});
  data.insert(data.end(), more.begin(), more.end());
  decoder.feed(data);
  ClientMessage m;
  EXPECT_EQ(decoder.next(m), ServerSideDecoder::Step::Message);
  EXPECT_EQ(decoder.next(m), ServerSideDecoder::Step::Error);
  EXPECT_EQ(decoder.error()->offset, 4U);
  decoder.feed(encode(Poll{}));
  EXPECT_EQ(decoder.next(m), ServerSideDecoder::Step::Error);
}

TEST(Wire, DataLengthMustMatchItsMask) {
  DataRecord d;
  d.mask = body::kMaskEYE;
  d.values.assign(5, 0);
  auto data = encode(d);
  ASSERT_TRUE(std::holds_alternative<ServerMessage>(decodeServerMessage(data)));
  data[4 + data_offset::kMask] = body::kMaskHED;  // 12 values expected, 5 present
  const auto result = decodeServerMessage(data);
  ASSERT_TRUE(std::holds_alternative<DecodeError>(result));
  EXPECT_EQ(std::get<DecodeError>(result).code, ErrorCode::Malformed);
  auto stale = encode(d);
  stale[4 + data_offset::kStale] = body::kMaskTOR;  // stale part outside the mask
  EXPECT_TRUE(std::holds_alternative<DecodeError>(decodeServerMessage(stale)));
}

TEST(Wire, LongNamesAndReasonsAreCutToTheWireLimits) {
  Welcome w;
  w.rig = std::string(300, 'r');
  w.subject = std::string(10, 's');
  const auto back = std::get<Welcome>(std::get<ServerMessage>(decodeServerMessage(encode(w))));
  EXPECT_EQ(back.rig.size(), kMaxNameLength);
  EXPECT_EQ(back.subject, w.subject);
  ErrorMessage e{ErrorCode::Malformed, std::string(5000, 'x')};
  const auto eBack =
      std::get<ErrorMessage>(std::get<ServerMessage>(decodeServerMessage(encode(e))));
  EXPECT_EQ(eBack.reason.size(), kMaxErrorReason);
}

TEST(Wire, WelcomeFlagsRoundTripAndUnknownBitsAreRejected) {
  Welcome w;
  w.flags = kWelcomeReplayTimeline;
  auto data = encode(w);
  EXPECT_EQ(data[4 + 5], 0x01);
  EXPECT_EQ(std::get<Welcome>(std::get<ServerMessage>(decodeServerMessage(data))).flags,
            kWelcomeReplayTimeline);
  data[4 + 5] = 0x02;
  EXPECT_TRUE(std::holds_alternative<DecodeError>(decodeServerMessage(data)));
}

TEST(Wire, StampSentRewritesOnlyTheSentInstant) {
  DataRecord d;
  d.mask = body::kMaskEYE;
  d.values = {1, 2, 3, 4, 5};
  d.sentAt = Instant{Duration{5}};
  auto data = encode(d);
  EXPECT_TRUE(stampSent(data, Instant{Duration{-123456789012345}}));
  d.sentAt = Instant{Duration{-123456789012345}};
  EXPECT_EQ(data, encode(d));
  auto poll = encode(Poll{});
  EXPECT_FALSE(stampSent(poll, Instant{}));
}

TEST(Wire, RandomGarbageNeverCrashesAndAlwaysEndsInAnErrorOrNeedMore) {
  Rng rng(7);
  for (int round = 0; round < 2000; ++round) {
    bytes::Bytes data(static_cast<std::size_t>(rng.uniformInt(0, 80)));
    for (auto& b : data) b = rng.byte();
    ClientSideDecoder c;
    ServerSideDecoder s;
    c.feed(data);
    s.feed(data);
    ServerMessage sm;
    ClientMessage cm;
    while (c.next(sm) == ClientSideDecoder::Step::Message) {
    }
    while (s.next(cm) == ServerSideDecoder::Step::Message) {
    }
    EXPECT_LE(c.buffered(), data.size());
  }
}

TEST(Wire, ValidateConfigNamesTheFieldAndValue) {
  constexpr std::uint32_t kMax = 200'000;
  EXPECT_FALSE(validateConfig({body::kMaskLA, 50'000, Mode::Stream}, kMax, body::kMaskAll));
  EXPECT_FALSE(validateConfig({body::kMaskLA, 0, Mode::Polled}, kMax, body::kMaskAll));
  EXPECT_EQ(validateConfig({0, 50'000, Mode::Stream}, kMax, body::kMaskAll)->code,
            ErrorCode::OutOfRange);
  const auto high = validateConfig({0x80, 50'000, Mode::Stream}, kMax, body::kMaskAll);
  EXPECT_NE(high->reason.find("0x80"), std::string::npos) << high->reason;
  EXPECT_EQ(validateConfig({body::kMaskLA, 0, Mode::Stream}, kMax, body::kMaskAll)->code,
            ErrorCode::OutOfRange);
  const auto fast = validateConfig({body::kMaskLA, 500'000, Mode::Stream}, kMax, body::kMaskAll);
  EXPECT_EQ(fast->reason, "rate 500.000 Hz is above this server's maximum of 200.000 Hz");
  const auto missing = validateConfig({body::kMaskLA | body::kMaskRH, 50'000, Mode::Stream}, kMax,
                                      body::kMaskLA | body::kMaskTOR);
  EXPECT_EQ(missing->code, ErrorCode::PartUnavailable);
  EXPECT_NE(missing->reason.find("RH"), std::string::npos) << missing->reason;
}

TEST(Wire, MessageTableCoversEveryTypeOnce) {
  std::set<std::uint8_t> seen;
  for (const MessageSpec& s : messageTable()) {
    EXPECT_TRUE(seen.insert(static_cast<std::uint8_t>(s.type)).second);
    EXPECT_EQ(findMessage(static_cast<std::uint8_t>(s.type)), &s);
    EXPECT_LE(s.minPayload, s.maxPayload);
    EXPECT_LE(s.maxPayload, 0xFFFFU);
  }
  EXPECT_EQ(findMessage(0x00), nullptr);
  // All seven parts: 133 values, a 298-byte DATA message (§ 5.1).
  DataRecord all;
  all.mask = body::kMaskAll;
  all.values.assign(body::fieldCount(body::kMaskAll), 0);
  EXPECT_EQ(encode(all).size(), 302U);
}

}  // namespace
}  // namespace director::bms
