// SPDX-License-Identifier: MIT
/// @file
/// @brief Raw-value glove scripts (emulators/cyberglove/raw_script.hpp): parsing, linear
///        interpolation, repeats, 22-sensor columns.
#include "emulators/cyberglove/raw_script.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace director::glove {
namespace {

constexpr std::string_view kScript = R"(# a fist and back, 18-sensor glove
sensors 18
default 77
0.0   10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27
1.0   110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127
2.0   10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27   # back
switch 0.5 down
switch 0.75 up
plugged 1.5 no
plugged 1.75 yes
)";

TEST(GloveRawScript, ParsesAndInterpolatesLinearly) {
  std::string error;
  const auto s = RawScript::parse(kScript, &error);
  ASSERT_TRUE(s) << error;
  EXPECT_EQ(s->columns().size(), 18u);
  EXPECT_EQ(s->columns()[8], Sensor::MiddleIndexAbduction);  // §5.1 index 8
  EXPECT_EQ(s->rows().size(), 3u);
  EXPECT_DOUBLE_EQ(s->durationSeconds(), 2.0);
  const SensorFrame a = s->at(0.0);
  EXPECT_EQ(a.raw[static_cast<std::size_t>(Sensor::ThumbRotation)], 10);
  EXPECT_EQ(a.raw[static_cast<std::size_t>(Sensor::WristYaw)], 27);
  EXPECT_EQ(a.raw[static_cast<std::size_t>(Sensor::IndexDip)], 77);  // not a column: the default
  const SensorFrame h = s->at(0.25);
  EXPECT_EQ(h.raw[static_cast<std::size_t>(Sensor::ThumbRotation)], 35);
  EXPECT_EQ(s->at(1.0).raw[static_cast<std::size_t>(Sensor::WristYaw)], 127);
  EXPECT_EQ(s->at(1.5).raw[static_cast<std::size_t>(Sensor::ThumbRotation)], 60);
  EXPECT_EQ(s->at(-3).raw[0], 10);  // before the first row
  EXPECT_EQ(s->at(99).raw[0], 10);  // after the last
  EXPECT_FALSE(s->at(0.4).switchPressed);
  EXPECT_TRUE(s->at(0.5).switchPressed);
  EXPECT_FALSE(s->at(0.8).switchPressed);
  EXPECT_TRUE(s->at(1.4).plugged);
  EXPECT_FALSE(s->at(1.6).plugged);
  EXPECT_TRUE(s->at(1.8).plugged);
}

TEST(GloveRawScript, RepeatLoopsOverTheLastRowsTime) {
  const auto s = RawScript::parse("columns wrist_pitch\nrepeat\n0 0\n1 100\n2 0\n", nullptr);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->repeats());
  EXPECT_EQ(s->at(0.5).raw[static_cast<std::size_t>(Sensor::WristPitch)], 50);
  EXPECT_EQ(s->at(2.5).raw[static_cast<std::size_t>(Sensor::WristPitch)], 50);
  EXPECT_EQ(s->at(601.0).raw[static_cast<std::size_t>(Sensor::WristPitch)], 100);
  EXPECT_EQ(s->at(0.5).raw[0], 128);  // the default default
}

TEST(GloveRawScript, TwentyTwoSensorColumns) {
  std::string rows = "sensors 22\n0";
  for (int i = 0; i < 22; ++i) rows += " " + std::to_string(i + 1);
  const auto s = RawScript::parse(rows, nullptr);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->at(0).raw[static_cast<std::size_t>(Sensor::IndexDip)], 7);  // §5.2 index 6
}

TEST(GloveRawScript, ErrorsNameTheLine) {
  struct Bad {
    const char* text;
    const char* message;
  };
  const Bad cases[] = {
      {"0 1 2", "line 1: declare 'sensors 18|22'"},
      {"sensors 20\n", "line 1: a glove has 18 or 22 sensors"},
      {"columns wrist_pitch\n0 1 2\n", "line 2: expected 1 values, found 2"},
      {"columns wrist_pitch\n0 300\n", "line 2: raw values are integers 0..255"},
      {"columns wrist_pitch\n1 3\n0.5 4\n", "line 3: row times must increase"},
      {"columns elbow\n", "line 1: unknown sensor id 'elbow'"},
      {"columns wrist_pitch wrist_pitch\n", "line 1: sensor 'wrist_pitch' is listed twice"},
      {"columns wrist_pitch\nswitch 1 sideways\n0 1\n", "line 2: the switch is 'down' or 'up'"},
      {"columns wrist_pitch\nfrobnicate\n", "line 2: unknown statement 'frobnicate'"},
      {"sensors 18\n# nothing\n", "the script has no rows"},
      {"sensors 18\nsensors 22\n", "line 2: columns are already declared"},
  };
  for (const Bad& b : cases) {
    std::string error;
    EXPECT_FALSE(RawScript::parse(b.text, &error)) << b.text;
    EXPECT_EQ(error.rfind(b.message, 0), 0u) << error;
  }
}

TEST(GloveRawScript, SourcePlaysFromItsStart) {
  auto s = RawScript::parse("columns thumb_rotation\n0 0\n1 100\n", nullptr);
  ASSERT_TRUE(s);
  RawScriptSource src(*s, kTimeZero + 10s);
  EXPECT_EQ(src.read(kTimeZero + 10s + 500ms).raw[0], 50);
  EXPECT_EQ(src.read(kTimeZero).raw[0], 0);
}

TEST(GloveRawScript, ShippedScenarioScriptsParse) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(DIRECTOR_SOURCE_DIR) / "scenarios/cyberglove")) {
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    std::string error;
    EXPECT_TRUE(RawScript::parse(text.str(), &error)) << entry.path() << ": " << error;
    ++n;
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace director::glove
