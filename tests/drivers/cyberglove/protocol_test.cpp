// SPDX-License-Identifier: MIT
/// @file
/// @brief The tables of spec §1.1, §3, §4.3, §4.4, §5 and §6.1 as the code holds them.
#include "drivers/cyberglove/protocol.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "core/bytes.hpp"

namespace director::glove {
namespace {

std::vector<Sensor> order(std::uint32_t mask, std::size_t n) {
  std::array<Sensor, kMaskBits> out{};
  const std::size_t k = recordOrder(mask, n, out);
  return {out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k)};
}

TEST(GloveProtocol, MasksAreTheSpecsAndTravelByte0First) {
  EXPECT_EQ(bytes::toHex(maskToBytes(kMask18)), "3F BB 7B");  // §5 CG_MASK18
  EXPECT_EQ(bytes::toHex(maskToBytes(kMask22)), "7F FF 7F");  // §5 CG_MASK22
  EXPECT_EQ(popcount24(kMask18), 18);
  EXPECT_EQ(popcount24(kMask22), 22);
  const std::array<std::uint8_t, 3> b{0x3F, 0xBB, 0x7B};
  EXPECT_EQ(maskFromBytes(b), kMask18);
  EXPECT_EQ(hardwareMaskFor(18), kMask18);
  EXPECT_EQ(hardwareMaskFor(22), kMask22);
  EXPECT_FALSE(hardwareMaskFor(16));
}

TEST(GloveProtocol, EighteenSensorRecordOrderIsTable5_1) {
  using S = Sensor;
  const std::vector<Sensor> expected{S::ThumbRotation,  S::ThumbMcp,   S::ThumbIp,
                                     S::ThumbAbduction, S::IndexMcp,   S::IndexPip,
                                     S::MiddleMcp,      S::MiddlePip,  S::MiddleIndexAbduction,
                                     S::RingMcp,        S::RingPip,    S::RingMiddleAbduction,
                                     S::PinkyMcp,       S::PinkyPip,   S::PinkyRingAbduction,
                                     S::PalmArch,       S::WristPitch, S::WristYaw};
  EXPECT_EQ(order(kMask18, 18), expected);
}

TEST(GloveProtocol, TwentyTwoSensorRecordOrderIsTable5_2) {
  using S = Sensor;
  const std::vector<Sensor> expected{S::ThumbRotation,
                                     S::ThumbMcp,
                                     S::ThumbIp,
                                     S::ThumbAbduction,
                                     S::IndexMcp,
                                     S::IndexPip,
                                     S::IndexDip,
                                     S::MiddleMcp,
                                     S::MiddlePip,
                                     S::MiddleDip,
                                     S::MiddleIndexAbduction,
                                     S::RingMcp,
                                     S::RingPip,
                                     S::RingDip,
                                     S::RingMiddleAbduction,
                                     S::PinkyMcp,
                                     S::PinkyPip,
                                     S::PinkyDip,
                                     S::PinkyRingAbduction,
                                     S::PalmArch,
                                     S::WristPitch,
                                     S::WristYaw};
  EXPECT_EQ(order(kMask22, 22), expected);
  // N smaller than the mask: only the first N (VISTA, §4.1).
  EXPECT_EQ(order(kMask22, 3), (std::vector<Sensor>{S::ThumbRotation, S::ThumbMcp, S::ThumbIp}));
}

TEST(GloveProtocol, SensorIdsAreUniqueAndRoundTrip) {
  std::set<std::string_view> ids;
  for (const SensorInfo& s : sensorTable()) {
    EXPECT_TRUE(ids.insert(s.id).second) << s.id;
    EXPECT_EQ(sensorFromId(s.id), s.sensor);
    EXPECT_EQ(&sensorInfo(s.sensor), &s);
  }
  EXPECT_FALSE(sensorFromId("elbow"));
}

TEST(GloveProtocol, CommandTableIsConsistent) {
  std::set<std::uint8_t> letters;
  std::set<std::uint8_t> ascii;
  for (const CommandSpec& c : commandTable()) {
    EXPECT_TRUE(letters.insert(c.letter).second) << c.letter;
    if (c.ascii) {
      EXPECT_TRUE(ascii.insert(c.ascii).second) << c.ascii;
      EXPECT_EQ(c.ascii, c.letter - 'A' + 'a') << "ASCII form is the lower-case letter (§2)";
    }
    EXPECT_EQ(findCommand(c.letter), &c);
    if (c.role == CommandRole::Set) {
      EXPECT_NE(c.reply, PayloadShape::None) << "every settable parameter is queryable (§3.2)";
    }
    if (c.boolean) {
      EXPECT_EQ(c.argBytes, 1);
    }
    EXPECT_FALSE(c.section.empty());
  }
  // §3.2: `Y` and `y` are different binary commands; there is no E and no R command.
  EXPECT_NE(findCommand('Y'), findCommand('y'));
  EXPECT_EQ(findCommand('E'), nullptr);
  EXPECT_EQ(findCommand('R')->role, CommandRole::QueryOnly);
  EXPECT_EQ(findCommand('T')->argBytes, 4);
  EXPECT_EQ(findCommand('M')->argBytes, 3);
  EXPECT_EQ(queryPayloadBytes(*findCommand('C'), 22), 44u);
  EXPECT_EQ(queryPayloadBytes(*findCommand('V'), 18), 4u);
  EXPECT_FALSE(queryPayloadBytes(*findCommand('i'), 18));
  EXPECT_EQ(findAsciiCommand('t'), findCommand('T'));
  EXPECT_EQ(findAsciiCommand('y'), nullptr);
}

TEST(GloveProtocol, StatusByteIsTable4_4) {
  EXPECT_EQ(encodeStatusByte({true, false, false}), 0x81);
  EXPECT_EQ(encodeStatusByte({true, true, true}), 0x87);
  EXPECT_EQ(encodeStatusByte({false, false, false}), 0x80);
  EXPECT_EQ(decodeStatusByte(0x87), (GloveStatus{true, true, true}));
  EXPECT_EQ(decodeStatusByte(0x82), (GloveStatus{false, true, false}));
}

TEST(GloveProtocol, TimestampOfWorkedExample8_3) {
  const auto ts = encodeTimestamp(0x00012345);
  EXPECT_EQ(bytes::toHex(ts), "88 45 23 01 01");
  EXPECT_EQ(decodeTimestamp(ts), 0x00012345u);
}

TEST(GloveProtocol, TimestampNeverCarriesZeroAndDecodesEveryVariant) {
  for (std::uint32_t v : {0u, 1u, 0x100u, 0x10000u, 0x01000000u, 0xFFFFFFFFu, 0x00FF00FFu,
                          0x80000000u, 0x12003400u}) {
    const auto ts = encodeTimestamp(v);
    EXPECT_NE(ts[0] & 0x80, 0);
    for (std::size_t i = 1; i < 5; ++i) EXPECT_NE(ts[i], 0) << v;
    EXPECT_EQ(decodeTimestamp(ts), v);
    // VISTA hardware never set bit 7 of the flag byte (§4.3): still decodes.
    auto noBit7 = ts;
    noBit7[0] &= 0x7F;
    EXPECT_EQ(decodeTimestamp(noBit7), v);
  }
  // A stand-in other than 0x01 (VISTA sets flagged bytes to zero whatever they hold).
  const std::array<std::uint8_t, 5> other{0x8A, 0x45, 0x7E, 0x01, 0x33};
  EXPECT_EQ(decodeTimestamp(other), 0x00010045u);  // bits 1 and 3: ts2 and ts4 are really 0
}

TEST(GloveProtocol, TimerCountsAt115200HzAndWraps) {
  EXPECT_EQ(timerCount(kTimeZero, kTimeZero + 1s), 115200u);
  EXPECT_EQ(timerCount(kTimeZero, kTimeZero + 8680ns), 0u);  // one count is 8.68 µs
  EXPECT_EQ(timerCount(kTimeZero, kTimeZero + 8681ns), 1u);
  EXPECT_EQ(timerCount(kTimeZero, kTimeZero + 1s, 0xFFFFFFFFu), 115199u);
  EXPECT_EQ(ticksToDuration(115200), 1s);
}

TEST(GloveProtocol, SamplePeriodsOfTable6_1) {
  struct Row {
    double hz;
    std::uint16_t w1, w2;
  };
  for (const Row& r : {Row{1, 57600, 2}, Row{2, 57600, 1}, Row{10, 11520, 1}, Row{15, 7680, 1},
                       Row{30, 3840, 1}, Row{45, 2560, 1}, Row{60, 1920, 1}, Row{75, 1536, 1},
                       Row{80, 1440, 1}, Row{100, 1152, 1}}) {
    const auto p = SamplePeriod::nearestTo(r.hz);
    ASSERT_TRUE(p) << r.hz;
    EXPECT_EQ(*p, (SamplePeriod{r.w1, r.w2})) << r.hz;
    EXPECT_DOUBLE_EQ(p->rateHz(), r.hz);
  }
  // 85 Hz (the thesis rig) is not exact: 1355 counts = 85.018 Hz.
  const auto p85 = SamplePeriod::nearestTo(85);
  EXPECT_EQ(*p85, (SamplePeriod{1355, 1}));
  EXPECT_NEAR(p85->rateHz(), 85.018, 0.001);
  EXPECT_EQ(bytes::toHex((SamplePeriod{1152, 1}).toBytes()), "04 80 00 01");  // §6.1 example
  EXPECT_EQ((SamplePeriod{1152, 1}).period(), 10ms);
  EXPECT_TRUE((SamplePeriod{1152, 0}.fastest()));
  EXPECT_FALSE(SamplePeriod::nearestTo(0));
  EXPECT_FALSE(SamplePeriod::nearestTo(200000));
}

TEST(GloveProtocol, AcquisitionModelMatchesTable6_2) {
  // 1/f = wire time + N × 0.25 ms (+ 0.1256 ms per sensor with the filter).
  auto rate = [](std::uint32_t baud, std::size_t sensors, bool filter) {
    const Duration wire = Duration{static_cast<std::int64_t>((sensors + 2) * 10 * 1e9 / baud)};
    return 1.0 / toSeconds(wire + acquisitionTime(sensors, filter));
  };
  EXPECT_NEAR(rate(115200, 18, false), 160, 1);
  EXPECT_NEAR(rate(115200, 18, true), 118, 1);
  EXPECT_NEAR(rate(115200, 22, false), 132, 1);
  EXPECT_NEAR(rate(115200, 22, true), 97, 1);
  EXPECT_NEAR(rate(38400, 18, false), 103, 1);
  EXPECT_NEAR(rate(38400, 18, true), 84, 1);
  EXPECT_NEAR(rate(38400, 22, false), 85, 1);
  EXPECT_NEAR(rate(9600, 18, false), 39, 1);
}

TEST(GloveProtocol, BaudCodesOfTable1_1UseTheVtLayout) {
  struct Row {
    std::uint32_t baud;
    std::uint8_t code;
  };
  for (const Row& r : {Row{115200, 0x00}, Row{57600, 0x01}, Row{38400, 0x10}, Row{19200, 0x11},
                       Row{9600, 0x12}, Row{28800, 0x20}}) {
    EXPECT_EQ(codeForBaud(r.baud), r.code) << r.baud;
    EXPECT_EQ(baudFromCode(r.code), r.baud) << r.baud;
  }
  EXPECT_FALSE(baudFromCode(0x08));  // a FREEVR-layout code: bit 3 is outside VT's 0x37
  EXPECT_FALSE(baudFromCode(0x40));
  EXPECT_FALSE(codeForBaud(12345));
  for (std::uint32_t b : listedBauds()) EXPECT_TRUE(codeForBaud(b)) << b;
}

TEST(GloveProtocol, ErrorSetOrderIsVtsTail) {
  ErrorSet e;
  e.add(ErrorCode::GloveNotPlugged);
  e.add(ErrorCode::SamplingTooFast);
  EXPECT_EQ(e.count(), 2);
  const auto o = e.ordered();
  EXPECT_EQ(o[0], ErrorCode::SamplingTooFast);  // `e s e g 00` (§4.5)
  EXPECT_EQ(o[1], ErrorCode::GloveNotPlugged);
  EXPECT_FALSE(o[2]);
  EXPECT_EQ(errorCodeFromByte('y'), ErrorCode::SyncTooFast);
  EXPECT_FALSE(errorCodeFromByte('x'));
}

}  // namespace
}  // namespace director::glove
