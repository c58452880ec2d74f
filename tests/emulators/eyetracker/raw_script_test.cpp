// SPDX-License-Identifier: MIT
/// @file
/// @brief Raw eye scripts: parsing (with line-numbered errors), linear interpolation, lost spans,
///        holding at the ends, and looping.
#include "emulators/eyetracker/raw_script.hpp"

#include <gtest/gtest.h>

namespace director::eye {
namespace {

RawEyeScript parseOk(std::string_view text) {
  Status error;
  auto script = RawEyeScript::parse(text, &error);
  EXPECT_TRUE(script) << error.toString();
  return script ? *script : *RawEyeScript::parse("0 0 0 0 0 0", nullptr);
}

std::string parseError(std::string_view text) {
  Status error;
  EXPECT_FALSE(RawEyeScript::parse(text, &error)) << text;
  return error.reason();
}

constexpr std::string_view kTwoKeys = R"(
# a comment line
0.0   100 50  90 45  30    # trailing comment
1.0   200 70  95 50  40
)";

TEST(RawEyeScript, InterpolatesLinearlyBetweenKeysAndHoldsAtTheEnds) {
  const RawEyeScript s = parseOk(kTwoKeys);
  ASSERT_EQ(s.keys().size(), 2u);
  EXPECT_FALSE(s.loopPeriodS());
  EXPECT_DOUBLE_EQ(s.durationS(), 1.0);
  const EyeReading mid = s.at(0.25);
  EXPECT_DOUBLE_EQ(mid.pupilH, 125.0);
  EXPECT_DOUBLE_EQ(mid.pupilV, 55.0);
  EXPECT_DOUBLE_EQ(mid.crH, 91.25);
  EXPECT_DOUBLE_EQ(mid.crV, 46.25);
  EXPECT_DOUBLE_EQ(mid.pupilDiameter, 32.5);
  EXPECT_TRUE(mid.tracking);
  EXPECT_EQ(s.at(-3.0), s.keys().front().reading);
  EXPECT_EQ(s.at(0.0), s.keys().front().reading);
  EXPECT_EQ(s.at(1.0), s.keys().back().reading);
  EXPECT_EQ(s.at(99.0), s.keys().back().reading);
}

TEST(RawEyeScript, LostSpansHaveNoTrackAndTheValuesBeforeThemHold) {
  const RawEyeScript s = parseOk(
      "0.0 100 50 90 45 30\n"
      "1.0 lost\n"
      "1.5 200 70 95 50 40\n");
  EXPECT_TRUE(s.at(0.999).tracking);
  EXPECT_DOUBLE_EQ(s.at(0.5).pupilH, 100.0);  // towards a lost key: hold
  EXPECT_FALSE(s.at(1.0).tracking);
  EXPECT_FALSE(s.at(1.499).tracking);
  EXPECT_TRUE(s.at(1.5).tracking);
  EXPECT_DOUBLE_EQ(s.at(1.5).pupilH, 200.0);
}

TEST(RawEyeScript, LoopWrapsSeamlesslyThroughTheFirstKey) {
  const RawEyeScript s = parseOk(
      "0.0 100 50 90 45 30\n"
      "1.0 200 50 90 45 30\n"
      "loop 2\n");
  ASSERT_TRUE(s.loopPeriodS());
  EXPECT_DOUBLE_EQ(s.durationS(), 2.0);
  EXPECT_DOUBLE_EQ(s.at(0.5).pupilH, 150.0);
  EXPECT_DOUBLE_EQ(s.at(1.5).pupilH, 150.0);  // last key -> first key one period on
  EXPECT_DOUBLE_EQ(s.at(2.0).pupilH, 100.0);
  EXPECT_DOUBLE_EQ(s.at(4.5).pupilH, 150.0);
  EXPECT_DOUBLE_EQ(s.at(-0.5).pupilH, 150.0);

  // First key after zero: the wrap span runs from the last key to it.
  const RawEyeScript late = parseOk("1.0 100 0 0 0 0\n2.0 200 0 0 0 0\nloop 3\n");
  EXPECT_DOUBLE_EQ(late.at(0.0).pupilH, 150.0);  // half-way from 2.0 - 3 to 1.0
  EXPECT_DOUBLE_EQ(late.at(0.5).pupilH, 125.0);
  EXPECT_DOUBLE_EQ(late.at(2.5).pupilH, 175.0);
}

TEST(RawEyeScript, TheDefaultScriptParsesAndTourTheNineTargets) {
  const RawEyeScript s = parseOk(defaultRawEyeScript());
  EXPECT_DOUBLE_EQ(*s.loopPeriodS(), 10.0);
  // Target 4 (centre) carries the §2.8 worked-example values.
  const EyeReading centre = s.at(4.2);
  EXPECT_DOUBLE_EQ(centre.pupilH, 256.3);
  EXPECT_DOUBLE_EQ(centre.pupilV, 120.5);
  EXPECT_DOUBLE_EQ(centre.crH, 250.0);
  EXPECT_DOUBLE_EQ(centre.crV, 118.0);
  // Target 0 is up and left of target 8 in P - CR.
  const EyeReading t0 = s.at(0.5);
  const EyeReading t8 = s.at(8.5);
  EXPECT_LT(t0.pupilH - t0.crH, t8.pupilH - t8.crH);
  EXPECT_LT(t0.pupilV - t0.crV, t8.pupilV - t8.crV);
  // One 150 ms blink.
  EXPECT_FALSE(s.at(4.45).tracking);
  EXPECT_TRUE(s.at(4.56).tracking);
  int lostFields = 0;
  for (int k = 0; k < 600; ++k) lostFields += s.at((k + 0.5) / 60.0).tracking ? 0 : 1;
  EXPECT_EQ(lostFields, 9);  // 4.40 .. 4.55 s at 60 Hz
  EXPECT_EQ(s.at(10.5), s.at(0.5));
}

TEST(RawEyeScript, ErrorsNameTheLineAndTheProblem) {
  EXPECT_NE(parseError("0 1 2 3 4 x").find("line 1: 'x' is not a number"), std::string::npos);
  EXPECT_NE(parseError("0 1 2 3 4 5\n\n0 1 2 3 4 5").find("line 3: times must increase"),
            std::string::npos);
  EXPECT_NE(parseError("0 1 2 3").find("line 1: expected 'TIME PUPIL_H"), std::string::npos);
  EXPECT_NE(parseError("-1 1 2 3 4 5").find("negative"), std::string::npos);
  EXPECT_NE(parseError("0 1 2 3 4 -5").find("diameter"), std::string::npos);
  EXPECT_NE(parseError("loop 2").find("at least one key"), std::string::npos);
  EXPECT_NE(parseError("0 1 2 3 4 5\nloop 2\n3 lost").find("line 3: nothing may follow"),
            std::string::npos);
  EXPECT_NE(parseError("0 1 2 3 4 5\n5 lost\nloop 2").find("shorter"), std::string::npos);
  EXPECT_NE(parseError("0 1 2 3 4 5\nloop 0").find("positive"), std::string::npos);
  EXPECT_NE(parseError("# only a comment\n").find("no keys"), std::string::npos);
  EXPECT_NE(parseError("zero 1 2 3 4 5").find("expected a time"), std::string::npos);
}

TEST(ScriptedEyeSourceTest, ScriptTimeZeroIsTheOrigin) {
  ScriptedEyeSource source(parseOk(kTwoKeys), kTimeZero + 10s);
  EXPECT_DOUBLE_EQ(source.readingAt(kTimeZero + 10s).pupilH, 100.0);
  EXPECT_DOUBLE_EQ(source.readingAt(kTimeZero + 10s + 500ms).pupilH, 150.0);
  source.setOrigin(kTimeZero);
  EXPECT_DOUBLE_EQ(source.readingAt(kTimeZero + 500ms).pupilH, 150.0);
}

}  // namespace
}  // namespace director::eye
