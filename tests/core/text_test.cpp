// SPDX-License-Identifier: MIT
/// @file
/// @brief The text helpers of core/text.hpp: words, numbers and durations of the line-based
///        formats.
#include "core/text.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace director::text {
namespace {

TEST(Text, WordsSplitOnSpacesTabsAndCarriageReturns) {
  EXPECT_EQ(words("  fly 30\t0.5  0.5\r"),
            (std::vector<std::string_view>{"fly", "30", "0.5", "0.5"}));
  EXPECT_TRUE(words(" \t\r").empty());
  EXPECT_EQ(trim(" \t a b \r"), "a b");
}

TEST(Text, NumbersFillTheWholeWordAndAreFinite) {
  EXPECT_EQ(parseNumber("0.5"), 0.5);
  EXPECT_EQ(parseNumber("-3"), -3.0);
  EXPECT_EQ(parseNumber("1e-3"), 1e-3);
  EXPECT_FALSE(parseNumber("0.5x"));
  EXPECT_FALSE(parseNumber(""));
  EXPECT_FALSE(parseNumber("inf"));
  EXPECT_FALSE(parseNumber("nan"));
  EXPECT_EQ(parseInteger<int>("-12"), -12);
  EXPECT_FALSE(parseInteger<std::uint32_t>("-1"));
  EXPECT_FALSE(parseInteger<std::uint8_t>("256"));
  EXPECT_FALSE(parseInteger<int>("1.5"));
}

TEST(Text, DurationsTakeUnitsAndAreNotNegative) {
  EXPECT_EQ(parseDuration("250us"), fromSeconds(250e-6));
  EXPECT_EQ(parseDuration("200ms"), fromSeconds(0.2));
  EXPECT_EQ(parseDuration("1.5s"), fromSeconds(1.5));
  EXPECT_EQ(parseDuration("2"), fromSeconds(2.0));
  EXPECT_FALSE(parseDuration("-1s"));
  EXPECT_FALSE(parseDuration("ms"));
  EXPECT_FALSE(parseDuration("3min"));
}

TEST(Text, PrintableEscapesControlsAndBrokenUtf8ButKeepsText) {
  EXPECT_EQ(printable("plain text, 100%"), "plain text, 100%");
  EXPECT_EQ(printable("\x1b[2J\a\r\n\x7f"), "\\x1B[2J\\x07\\x0D\\x0A\\x7F");
  EXPECT_EQ(printable("back\\slash"), "back\\\\slash");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac");  // é €
  EXPECT_EQ(printable("\xc2\x9b"), "\\xC2\\x9B");           // U+009B, the C1 CSI: a control
  EXPECT_EQ(printable("\xc3"), "\\xC3");                    // cut short
  EXPECT_EQ(printable("\xe0\x80\xaf"), "\\xE0\\x80\\xAF");  // overlong
  EXPECT_EQ(printable(std::string_view("\0x", 2)), "\\x00x");
}

TEST(Text, PrintableCutsAtACharacterAndSaysSo) {
  EXPECT_EQ(printable("abcdef", 6), "abcdef");
  EXPECT_EQ(printable("abcdefg", 6), "abc...");
  EXPECT_EQ(printable("ab\x01"
                      "cdef",
                      8),
            "ab...");  // never half of "\x01"
  EXPECT_EQ(printable("ab\xc3\xa9\xc3\xa9xyz", 8), "ab\xc3\xa9...");
}

TEST(Text, LineSplitterTakesLinesUpToItsLimitAndNoMore) {
  LineSplitter lines(5);
  std::string line;
  lines.feed("abc\r\nhello\nwor");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::Line);
  EXPECT_EQ(line, "abc");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::Line);
  EXPECT_EQ(line, "hello");  // exactly the limit
  EXPECT_EQ(lines.next(line), LineSplitter::Step::NeedMore);
  EXPECT_EQ(lines.buffered(), 3u);
  lines.feed("ld\r");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::NeedMore);  // the limit and a CR still to end
  lines.feed("\n");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::Line);
  EXPECT_EQ(line, "world");
  lines.feed("toolong");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::TooLong);
  lines.feed("\nok\n");
  EXPECT_EQ(lines.next(line), LineSplitter::Step::TooLong);  // for good
  EXPECT_EQ(lines.buffered(), 0u);

  LineSplitter fed(4);
  fed.feed("12345\n");  // a whole line over the limit, in one fragment
  EXPECT_EQ(fed.next(line), LineSplitter::Step::TooLong);
}

TEST(Text, LineSplitterHoldsOnlyThePartialLine) {
  LineSplitter lines(1 << 20);
  std::string line;
  const std::string many(100'000, '\n');
  lines.feed(many + "partial");
  std::size_t count = 0;
  while (lines.next(line) == LineSplitter::Step::Line) ++count;
  EXPECT_EQ(count, many.size());
  EXPECT_EQ(lines.buffered(), 7u);
}

}  // namespace
}  // namespace director::text
