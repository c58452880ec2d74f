// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of core/bytes.hpp: Explicit-offset, explicit-byte-order field access and hex text.
#include "core/bytes.hpp"

#include <gtest/gtest.h>

namespace director::bytes {
namespace {

TEST(Bytes, ExplicitByteOrder) {
  const Bytes b{0x34, 0x12, 0x78, 0x56};
  EXPECT_EQ(getU16LE(b, 0), 0x1234);
  EXPECT_EQ(getU16BE(b, 0), 0x3412);
  EXPECT_EQ(getU32LE(b, 0), 0x56781234u);
  Bytes out;
  putU16BE(out, 0x0480);
  putU32LE(out, 0x01020304);
  EXPECT_EQ(out, (Bytes{0x04, 0x80, 0x04, 0x03, 0x02, 0x01}));
}

TEST(Bytes, HexRoundTripAndRejects) {
  EXPECT_EQ(toHex(Bytes{0xE3, 0x11, 0x0E}), "E3 11 0E");
  EXPECT_EQ(fromHex("e3 11,0E"), (Bytes{0xE3, 0x11, 0x0E}));
  EXPECT_EQ(fromHex("e3110e"), (Bytes{0xE3, 0x11, 0x0E}));
  EXPECT_FALSE(fromHex("E3 1"));
  EXPECT_FALSE(fromHex("ZZ"));
  EXPECT_EQ(toPrintable(Bytes{'O', 0x01, 'k'}), "O.k");
}

}  // namespace
}  // namespace director::bytes
