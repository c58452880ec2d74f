// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/link/uart.hpp: A bit-level model of one UART line.
#include "core/link/uart.hpp"

#include <gtest/gtest.h>

namespace director::link {
namespace {

std::vector<std::uint8_t> values(const std::vector<ReceivedCharacter>& chars) {
  std::vector<std::uint8_t> v;
  for (const auto& c : chars) v.push_back(c.value);
  return v;
}

TEST(UartLineModel, MatchingSettingsReceiveEveryByteExactly) {
  std::vector<std::uint8_t> all;
  for (int i = 0; i < 256; ++i) all.push_back(static_cast<std::uint8_t>(i));
  for (const LineSettings s : {serial8N1(9600), LineSettings{19200, 7, Parity::Even, 1},
                               LineSettings{115200, 8, Parity::Odd, 2}}) {
    std::vector<std::uint8_t> sent = all;
    if (s.dataBits == 7) {
      for (auto& b : sent) b &= 0x7F;
    }
    const auto got = receiveBackToBack(s, s, sent);
    ASSERT_EQ(got.size(), sent.size()) << s.toString();
    EXPECT_EQ(values(got), sent) << s.toString();
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_FALSE(got[i].framingError || got[i].parityError) << s.toString() << " byte " << i;
      // The stop-bit sample lies inside the character's own time.
      const Instant charStart = s.charactersEnd(kTimeZero, static_cast<std::int64_t>(i));
      EXPECT_GT(got[i].at, charStart);
      EXPECT_LT(got[i].at, s.charactersEnd(kTimeZero, static_cast<std::int64_t>(i) + 1));
    }
  }
}

TEST(UartLineModel, ReceiverAtTwiceTheBaudSeesGarbageAndFramingErrors) {
  // 0x55 at 9600 looks like 0x?? pairs to a 19200 receiver: each transmitted
  // bit lasts two receiver cells.
  const std::vector<std::uint8_t> sent(20, 0xA5);
  const auto got = receiveBackToBack(serial8N1(9600), serial8N1(19200), sent);
  ASSERT_FALSE(got.empty());
  int framing = 0, wrong = 0;
  for (const auto& c : got) {
    framing += c.framingError;
    wrong += c.value != 0xA5;
  }
  EXPECT_EQ(wrong, static_cast<int>(got.size()));
  EXPECT_GT(framing, 0);
}

TEST(UartLineModel, ReceiverAtHalfTheBaudMergesCharacters) {
  // A 4800 receiver on a 9600 line sees fewer, wrong characters.
  const std::vector<std::uint8_t> sent(40, 0x42);
  const auto got = receiveBackToBack(serial8N1(9600), serial8N1(4800), sent);
  EXPECT_LT(got.size(), sent.size());
  EXPECT_GT(got.size(), 0u);
  for (const auto& c : got) EXPECT_NE(c.value, 0x42);
}

TEST(UartLineModel, HandComputedSampleOfASlowReceiver) {
  // One 0x00 at 19200 8N1 is low for 9 bit cells (start + 8 data) = 468.75 us.
  // A 9600 receiver samples its cells at 52, 156, 260, 365, 469, ... us:
  // start low, d0..d3 low (52..469 > 468.75 is high), so bits: d0=0 (156),
  // d1=0 (260), d2=0 (365), d3=1 (469), d4..d7=1, stop=1 -> 0xF8, no error.
  const auto got = receiveBackToBack(serial8N1(19200), serial8N1(9600), {0x00});
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].value, 0xF8);
  EXPECT_FALSE(got[0].framingError);
}

TEST(UartLineModel, ParityMismatchIsReported) {
  // 8N1 sender, 7E1 receiver at the same baud: the 8th data bit lands on the
  // parity slot, so about half the bytes fail parity.
  std::vector<std::uint8_t> sent;
  for (int i = 0; i < 64; ++i) sent.push_back(static_cast<std::uint8_t>(i * 3));
  const auto got = receiveBackToBack(serial8N1(9600), LineSettings{9600, 7, Parity::Even, 1}, sent);
  int parity = 0;
  for (const auto& c : got) parity += c.parityError;
  EXPECT_GT(parity, 0);
}

TEST(UartLineModel, IncrementalReceptionEqualsOneShot) {
  const LineSettings tx = serial8N1(9600), rx = serial8N1(14400);
  std::vector<std::uint8_t> sent;
  for (int i = 0; i < 50; ++i) sent.push_back(static_cast<std::uint8_t>(i * 37));
  const auto oneShot = receiveBackToBack(tx, rx, sent);
  UartLineModel model(tx, rx);
  std::vector<ReceivedCharacter> stepwise;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const Instant start = tx.charactersEnd(kTimeZero, static_cast<std::int64_t>(i));
    model.transmit(sent[i], start);
    for (const auto& c : model.receiveUntil(tx.charactersEnd(kTimeZero, static_cast<std::int64_t>(i) + 1))) {
      stepwise.push_back(c);
    }
  }
  for (const auto& c : model.receiveUntil(kTimeZero + 10s)) stepwise.push_back(c);
  ASSERT_EQ(stepwise.size(), oneShot.size());
  for (std::size_t i = 0; i < oneShot.size(); ++i) {
    EXPECT_EQ(stepwise[i].value, oneShot[i].value);
    EXPECT_EQ(stepwise[i].at, oneShot[i].at);
  }
}

}  // namespace
}  // namespace director::link
