// SPDX-License-Identifier: MIT
/// @file
/// @brief Link faults (core/link/faults.hpp): names, descriptions, and the injector firing each
///        fault once.
#include "core/link/faults.hpp"

#include <gtest/gtest.h>

namespace director::link {
namespace {

TEST(Faults, NamesRoundTrip) {
  for (auto k : {FaultKind::DropBytes, FaultKind::FlipBits, FaultKind::InsertGarbage, FaultKind::Truncate,
                 FaultKind::Stall, FaultKind::HangUp}) {
    EXPECT_EQ(parseFaultKind(faultKindName(k)), k);
  }
  EXPECT_FALSE(parseFaultKind("explode"));
}

TEST(Faults, DescribeSaysWhatWhereAndWhen) {
  Fault f{FaultKind::Stall, Direction::DeviceToHost, 120};
  f.stall = 500ms;
  f.label = "silence";
  EXPECT_EQ(f.describe(), "stall D>H at byte 120 for 500.000 ms (silence)");
}

TEST(Faults, InjectorCountsBytesAndFiresEachFaultOnce) {
  FaultInjector inj(Direction::DeviceToHost);
  inj.add(Fault{FaultKind::FlipBits, Direction::DeviceToHost, 1});
  std::vector<std::uint8_t> out;
  for (int i = 0; i < 4; ++i) out.push_back(inj.next(0x10, 1, kTimeZero).value);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0x10, 0x11, 0x10, 0x10}));
  EXPECT_EQ(inj.bytesSeen(), 4u);
  EXPECT_EQ(inj.fired().size(), 1u);
  EXPECT_EQ(inj.pending(), 0u);
}

}  // namespace
}  // namespace director::link
