// SPDX-License-Identifier: MIT
/// @file
/// @brief The serial-port host end on a pty slave: what it can and cannot do there.
#include "io/serial_port.hpp"

#include <gtest/gtest.h>

#include "io/pty.hpp"

namespace director::io {
namespace {

class SerialPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Status status;
    DeviceLinkOptions options;
    options.waitForReconnect = false;
    pty = PtyDeviceLink::open(runner, link::serial8N1(9600), {}, options, status);
    ASSERT_TRUE(status) << status.toString();
    host = SerialPortHostEnd::open(runner, pty->path(), link::serial8N1(9600), status);
    ASSERT_TRUE(status) << status.toString();
  }
  RealtimeRunner runner;
  std::unique_ptr<PtyDeviceLink> pty;
  std::unique_ptr<SerialPortHostEnd> host;
};

TEST_F(SerialPortTest, RtsAndDtrOnAPtyAreUnsupportedWithAReason) {
  EXPECT_TRUE(host->isPty());
  EXPECT_EQ(host->capabilities().kind, "pty");
  EXPECT_FALSE(host->capabilities().modemLines);
  for (const Status& s : {host->setRts(false), host->setDtr(true)}) {
    EXPECT_EQ(s.code(), Errc::Unsupported);
    EXPECT_NE(s.reason().find("pty"), std::string::npos) << s.reason();
    EXPECT_NE(s.reason().find(pty->path()), std::string::npos) << s.reason();
  }
  EXPECT_EQ(host->modemStatus(), std::nullopt);
  EXPECT_EQ(pty->modemControl(), std::nullopt);
  EXPECT_TRUE(host->isOpen());
}

TEST_F(SerialPortTest, NonStandardBaudIsRejectedClearly) {
  const Status s = host->setLineSettings(link::serial8N1(12345));
  EXPECT_EQ(s.code(), Errc::InvalidArgument);
  EXPECT_NE(s.reason().find("12345"), std::string::npos);
  EXPECT_EQ(host->lineSettings(), link::serial8N1(9600));
}

TEST_F(SerialPortTest, SetLineSettingsReachesTheDeviceSide) {
  ASSERT_TRUE(host->setLineSettings(*link::LineSettings::parse("57600 7O2")));
  // Baud and stop bits reach the device side; a pty forces 8N (pty_test).
  EXPECT_EQ(pty->hostLineSettings(), link::LineSettings::parse("57600 8N2"));
  EXPECT_EQ(host->lineSettings(), link::LineSettings::parse("57600 7O2"));
}

TEST_F(SerialPortTest, OpeningAMissingPortSaysSo) {
  Status status;
  auto missing =
      SerialPortHostEnd::open(runner, "/dev/ttyDOESNOTEXIST9", link::serial8N1(9600), status);
  EXPECT_FALSE(missing);
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_NE(status.reason().find("/dev/ttyDOESNOTEXIST9"), std::string::npos);
}

TEST_F(SerialPortTest, FlushInputDiscardsWaitingBytes) {
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 2s));
  host->setReceiving(false);
  pty->device().write(std::vector<std::uint8_t>{1, 2, 3});
  // Wait until the device end has handed all three to the pty.
  ASSERT_TRUE(runner.runUntil(
      [&] { return pty->stats(link::Direction::DeviceToHost).bytesDelivered == 3; }, 2s));
  EXPECT_TRUE(host->flushInput());
  std::vector<std::uint8_t> got;
  host->onReceive(
      [&](std::span<const std::uint8_t> b, Instant) { got.insert(got.end(), b.begin(), b.end()); });
  host->setReceiving(true);
  pty->device().write(std::vector<std::uint8_t>{9});
  ASSERT_TRUE(runner.runUntil([&] { return !got.empty(); }, 2s));
  EXPECT_EQ(got, std::vector<std::uint8_t>{9});
}

}  // namespace
}  // namespace director::io
