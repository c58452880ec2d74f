// SPDX-License-Identifier: MIT
/// @file
/// @brief Segmenter files: every field round-trips through format and parse,
///        defaults are the thesis's, and each kind of bad field is refused
///        with the file, line and field named.
#include <gtest/gtest.h>

#include "core/segment/segmenter_file.hpp"

namespace director::segment {
namespace {

using namespace std::chrono_literals;

TEST(SegmenterFile, EveryFieldRoundTrips) {
  SegmenterConfig c;
  c.model = AttentionModel::Power;
  c.threshold = 123.456789;
  c.cutoffHz = 0.45;
  c.minSegment = 1750ms;
  c.maxSegment = 12s;
  c.velocitySpan = 80ms;
  c.inertia = {1.0, 0.5, 0.125, 0.3};
  c.mass = {1.0, 0.6, 0.2, 0.04};
  const std::string text = formatSegmenterFile(c, "from test");
  SegmenterConfig back;
  ASSERT_TRUE(parseSegmenterFile(text, "t.yaml", &back)) << text;
  EXPECT_TRUE(sameSettings(c, back)) << text;
  EXPECT_EQ(formatSegmenterFile(back, "from test"), text);
  EXPECT_NE(text.find("# from test"), std::string::npos);

  // Unset threshold and minimum length stay unset (the model's default,
  // the cut-off period).
  const std::string defaults = formatSegmenterFile(SegmenterConfig{});
  EXPECT_EQ(defaults.find("threshold:"), std::string::npos);
  SegmenterConfig d;
  d.threshold = 5.0;
  ASSERT_TRUE(parseSegmenterFile(defaults, "d.yaml", &d));
  EXPECT_EQ(d.threshold, 5.0) << "an absent field keeps what the caller had";
  d.threshold.reset();
  EXPECT_TRUE(sameSettings(d, SegmenterConfig{}));
}

TEST(SegmenterFile, AHandWrittenFileSetsOnlyWhatItSays) {
  SegmenterConfig c;
  ASSERT_TRUE(parseSegmenterFile("segmenter: 1\nmodel: momentum\nthreshold: 4\n"
                                 "weights: {finger: 0.5}\n",
                                 "hand.yaml", &c));
  EXPECT_EQ(c.model, AttentionModel::Momentum);
  EXPECT_EQ(c.thresholdValue(), 4.0);
  EXPECT_EQ(c.inertia[3], 0.5);
  EXPECT_EQ(c.inertia[0], 1.0);
  EXPECT_EQ(c.minSegmentValue(), fromSeconds(3.0));
}

TEST(SegmenterFile, BadFieldsNameTheFileLineAndField) {
  struct BadFile {
    const char* text;
    const char* expected;
  };
  const BadFile cases[] = {
      {"segmenter: 1\nmodel: kinetic\n", "f.yaml: line 2, column 8: model: unknown attention model"},
      {"segmenter: 1\nmodel: kinetic-enrgy\n", "did you mean 'kinetic-energy'?"},
      {"segmenter: 1\nthreshold: -3\n", "f.yaml: line 2, column 12: threshold:"},
      {"segmenter: 1\nthreshold: lots\n", "line 2, column 12: threshold: expected a number"},
      {"segmenter: 1\ncutoff_hz: 0\n", "line 2, column 12: cutoff_hz:"},
      {"segmenter: 1\nweights: {shoulder: 1, elbw: 2}\n", "line 2, column 24: weights: unknown field 'elbw'"},
      {"segmenter: 1\nweights: {wrist: -1}\n", "weights.wrist"},
      {"segmenter: 1\nweights: [1, 2]\n", "line 2, column 10: weights:"},
      {"segmenter: 1\nthreshhold: 3\n", "did you mean 'threshold'?"},
      {"model: power\n", "segmenter"},
      {"segmenter: 2\n", "line 1, column 12: segmenter: format version 2 is not known"},
      {"segmenter: 1\nmin_length_s: 40\nmax_length_s: 30\n", "line 2, column 15: min_length_s:"},
      {"segmenter: 1\nmodel: [\n", "f.yaml: line"},
      {"- 1\n- 2\n", "f.yaml: line 1, column 1: expected a map"},
  };
  for (const BadFile& k : cases) {
    SegmenterConfig c;
    c.threshold = 7.0;
    const Status s = parseSegmenterFile(k.text, "f.yaml", &c);
    ASSERT_FALSE(s) << k.text;
    EXPECT_NE(s.reason().find(k.expected), std::string::npos) << k.text << "\n -> " << s.reason();
    EXPECT_EQ(c.threshold, 7.0) << "a bad file changes nothing";
  }
}

}  // namespace
}  // namespace director::segment
