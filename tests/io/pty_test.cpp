// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the pty device end against the serial-port host end, over a real pty pair and
///        the wall clock.
#include "io/pty.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <iostream>

#include "io/serial_port.hpp"
#include "tests/io/io_test_support.hpp"

namespace director::io {
namespace {

using test::collect;
using test::Collected;
using test::everyByteValue;
using test::floodFor;

DeviceLinkOptions noReconnect() {
  DeviceLinkOptions o;
  o.waitForReconnect = false;
  return o;
}

class PtyTest : public ::testing::Test {
 protected:
  std::unique_ptr<PtyDeviceLink> openPty(const link::LineSettings& s,
                                         const DeviceLinkOptions& o = noReconnect(),
                                         const std::string& symlink = {}) {
    Status status;
    auto pty = PtyDeviceLink::open(runner, s, symlink, o, status);
    EXPECT_TRUE(status) << status.toString();
    return pty;
  }
  /// The slave opened as a bare host would (non-blocking, raw, at the
  /// settings the link gave it), without a host end: -1 if it cannot be.
  static int openBareHost(const PtyDeviceLink& pty) {
    const int fd = ::open(pty.path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return -1;
    termios t{};
    if (::tcgetattr(fd, &t) == 0) {
      ::cfmakeraw(&t);
      if (::tcsetattr(fd, TCSANOW, &t) == 0) return fd;
    }
    ::close(fd);
    return -1;
  }
  std::unique_ptr<SerialPortHostEnd> openHost(const std::string& path,
                                              const link::LineSettings& s) {
    Status status;
    auto host = SerialPortHostEnd::open(runner, path, s, status);
    EXPECT_TRUE(status) << status.toString();
    return host;
  }
  /// Opens the host and waits until the device end has seen it attach.
  std::unique_ptr<SerialPortHostEnd> attach(PtyDeviceLink& pty, const link::LineSettings& s) {
    auto host = openHost(pty.path(), s);
    EXPECT_TRUE(runner.runUntil([&] { return pty.hostAttached(); }, 2s));
    return host;
  }
  RealtimeRunner runner;
};

TEST_F(PtyTest, BytesArriveIntactInBothDirections) {
  const auto settings = link::serial8N1(4000000);  // fast: the test is about content
  auto pty = openPty(settings);
  auto host = attach(*pty, settings);
  Collected atHost, atDevice;
  collect(*host, atHost);
  collect(pty->device(), atDevice);
  const auto down = everyByteValue(8192);
  const auto up = everyByteValue(6000);
  pty->device().write(down);
  host->write(up);
  ASSERT_TRUE(runner.runUntil(
      [&] { return atHost.bytes.size() >= down.size() && atDevice.bytes.size() >= up.size(); },
      5s));
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_EQ(atDevice.bytes, up);
  EXPECT_EQ(pty->counters().bytesReceived, up.size());
  EXPECT_EQ(host->counters().bytesReceived, down.size());
  EXPECT_EQ(pty->counters().framingErrors, 0u);
}

// Issue 2: a 1000-byte burst at 9600 baud arrives over 10000 / 9600 =
// 1.0417 s. Never faster than the wire (every delivery no earlier than its
// bytes' stop bits); no more than 15 % slower on a loaded machine.
TEST_F(PtyTest, ThousandByteBurstAt9600TakesItsLineTime) {
  const auto settings = link::serial8N1(9600);
  auto pty = openPty(settings);
  auto host = attach(*pty, settings);
  Collected atHost;
  collect(*host, atHost);
  const auto data = everyByteValue(1000);
  const Instant start = runner.now();
  pty->device().write(data);
  EXPECT_GE(pty->transmitIdleAt(), settings.charactersEnd(start, 1000));
  EXPECT_LT(pty->transmitIdleAt(), settings.charactersEnd(start, 1000) + 5ms);
  ASSERT_TRUE(runner.runUntil([&] { return atHost.bytes.size() >= 1000; }, 5s));
  const Duration took = atHost.at.back() - start;
  const Duration wire = settings.charactersEnd(start, 1000) - start;  // 1.041666 s
  std::cout << "1000 bytes at 9600 8N1: " << formatDuration(took) << " (wire "
            << formatDuration(wire) << ", " << atHost.at.size() << " reads)\n";
  EXPECT_EQ(atHost.bytes, data);
  EXPECT_GE(took, wire - wire / 100);
  EXPECT_LE(took, wire + wire * 15 / 100);
  for (std::size_t i = 0; i < atHost.at.size(); ++i) {
    const auto n = static_cast<std::int64_t>(atHost.countAfterRead[i]);
    ASSERT_GE(atHost.at[i], settings.charactersEnd(start, n)) << "read " << i << " came early";
  }
}

TEST_F(PtyTest, HostClosingTheSlaveIsAHangupAtTheDevice) {
  auto pty = openPty(link::serial8N1(115200));
  auto host = attach(*pty, link::serial8N1(115200));
  Collected atDevice;
  collect(pty->device(), atDevice);
  host->close();
  ASSERT_TRUE(runner.runUntil([&] { return !atDevice.hangups.empty(); }, 2s));
  EXPECT_NE(atDevice.hangups[0].reason.find("host closed the pty slave"), std::string::npos)
      << atDevice.hangups[0].reason;
  EXPECT_FALSE(pty->isOpen());
  // Writes after the hang-up are discarded and counted.
  pty->device().write(everyByteValue(10));
  EXPECT_EQ(pty->counters().bytesDiscardedNoPeer, 10u);
}

TEST_F(PtyTest, DeviceClosingIsAHangupAtTheHost) {
  auto pty = openPty(link::serial8N1(115200));
  auto host = attach(*pty, link::serial8N1(115200));
  Collected atHost;
  collect(*host, atHost);
  pty->device().close();
  ASSERT_TRUE(runner.runUntil([&] { return !atHost.hangups.empty(); }, 2s));
  EXPECT_NE(atHost.hangups[0].reason.find("closed the pty"), std::string::npos)
      << atHost.hangups[0].reason;
  EXPECT_FALSE(host->isOpen());
}

TEST_F(PtyTest, WaitForReconnectDiscardsWhileDetachedAndResumes) {
  DeviceLinkOptions options;
  options.waitForReconnect = true;
  const auto settings = link::serial8N1(115200);
  auto pty = openPty(settings, options);
  Collected atDevice;
  collect(pty->device(), atDevice);
  // Nobody attached yet: bytes go into the unplugged cable.
  pty->device().write(everyByteValue(5));
  EXPECT_EQ(pty->counters().bytesDiscardedNoPeer, 5u);
  {
    auto first = attach(*pty, settings);
    first->close();
  }
  ASSERT_TRUE(runner.runUntil([&] { return !pty->hostAttached(); }, 2s));
  EXPECT_TRUE(pty->isOpen());
  EXPECT_TRUE(atDevice.hangups.empty());
  pty->device().write(everyByteValue(7));
  EXPECT_EQ(pty->counters().bytesDiscardedNoPeer, 12u);

  auto second = attach(*pty, settings);
  EXPECT_EQ(pty->attachCount(), 2u);
  Collected atHost;
  collect(*second, atHost);
  const auto data = everyByteValue(300);
  pty->device().write(data);
  second->write(data);
  ASSERT_TRUE(runner.runUntil(
      [&] { return atHost.bytes.size() >= 300 && atDevice.bytes.size() >= 300; }, 3s));
  EXPECT_EQ(atHost.bytes, data);
  EXPECT_EQ(atDevice.bytes, data);
}

TEST_F(PtyTest, StableSymlinkPointsAtTheSlaveAndIsRemovedOnClose) {
  const std::string link = "/tmp/director-pty-test-" + std::to_string(::getpid());
  auto pty = openPty(link::serial8N1(9600), noReconnect(), link);
  ASSERT_TRUE(pty);
  EXPECT_EQ(pty->path(), link);
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), pty->slavePath());
  auto host = attach(*pty, link::serial8N1(9600));
  EXPECT_TRUE(host->isOpen());
  pty->close();
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

TEST_F(PtyTest, SymlinkOverARegularFileIsRefused) {
  const std::string path = "/tmp/director-pty-file-" + std::to_string(::getpid());
  {
    const int fd = ::open(path.c_str(), O_CREAT | O_WRONLY, 0644);
    ::close(fd);
  }
  Status status;
  auto pty = PtyDeviceLink::open(runner, link::serial8N1(9600), path, noReconnect(), status);
  EXPECT_FALSE(pty);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("not a symlink"), std::string::npos);
  std::filesystem::remove(path);
}

// Linux answers tcgetattr on a pty master with the slave's termios: the
// baud and stop bits the host set are what the device end sees.
TEST_F(PtyTest, HostLineSettingsAreReadThroughTheMaster) {
  auto pty = openPty(link::serial8N1(9600));
  EXPECT_EQ(pty->hostLineSettings(), link::serial8N1(9600));  // the slave starts at the device's
  for (const char* text : {"19200 8N2", "38400 8N1", "115200 8N2", "1200 8N1"}) {
    const auto wanted = *link::LineSettings::parse(text);
    auto host = openHost(pty->path(), wanted);
    EXPECT_EQ(pty->hostLineSettings(), wanted) << text;
  }
}

// Data bits and parity do not survive on a pty: Linux's pty_set_termios
// forces CS8 and clears PARENB, so the slave itself reports 8N. The device
// end therefore reports the host's baud and stop bits with its own data
// bits and parity.
TEST_F(PtyTest, PtyDriverForcesEightBitsNoParity) {
  auto pty = openPty(*link::LineSettings::parse("9600 7E1"));
  auto host = openHost(pty->path(), *link::LineSettings::parse("19200 7O2"));
  const int slave = ::open(pty->slavePath().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  termios t{};
  ASSERT_EQ(::tcgetattr(slave, &t), 0);
  ::close(slave);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & PARENB, 0u);
  EXPECT_NE(t.c_cflag & CSTOPB, 0u);
  EXPECT_EQ(pty->hostLineSettings(), link::LineSettings::parse("19200 7E2"));
}

// Host at 19200, device at 9600: neither direction gets clean data.
TEST_F(PtyTest, BaudMismatchGarblesBothDirections) {
  auto pty = openPty(link::serial8N1(9600));
  auto host = attach(*pty, link::serial8N1(19200));
  Collected atHost, atDevice;
  collect(*host, atHost);
  collect(pty->device(), atDevice);
  const std::vector<std::uint8_t> data(40, 0x55);
  pty->device().write(data);
  host->write(data);
  // The same line model as SimWire: what the host gets is what the UART
  // model says a 19200 receiver makes of back-to-back 9600 characters.
  const auto expected =
      link::receiveBackToBack(link::serial8N1(9600), link::serial8N1(19200), data);
  std::vector<std::uint8_t> expectedValues;
  for (const auto& c : expected) expectedValues.push_back(c.value);
  ASSERT_TRUE(runner.runUntil([&] { return atHost.bytes.size() >= expectedValues.size(); }, 3s));
  EXPECT_EQ(atHost.bytes, expectedValues);
  EXPECT_NE(atHost.bytes, data);
  // The host's 19200 characters arrive at a 9600 receiver: garbage too.
  ASSERT_TRUE(runner.runUntil(
      [&] { return pty->stats(link::Direction::HostToDevice).bytesDelivered > 0; }, 3s));
  EXPECT_NE(atDevice.bytes, data);
  EXPECT_GT(pty->stats(link::Direction::DeviceToHost).framingErrors +
                pty->stats(link::Direction::HostToDevice).framingErrors,
            0u);
}

TEST_F(PtyTest, ReceiveBufferHoldsWhileNotReceivingAndDropsOverflow) {
  DeviceLinkOptions options = noReconnect();
  options.receiveBuffer = 16;
  const auto settings = link::serial8N1(4000000);
  auto pty = openPty(settings, options);
  auto host = attach(*pty, settings);
  Collected atDevice;
  collect(pty->device(), atDevice);
  pty->device().setReceiving(false);
  host->write(everyByteValue(40));
  ASSERT_TRUE(runner.runUntil([&] { return pty->counters().bytesDroppedOverflow == 24; }, 2s));
  EXPECT_TRUE(atDevice.bytes.empty());
  pty->device().setReceiving(true);
  ASSERT_TRUE(runner.runUntil([&] { return atDevice.bytes.size() == 16; }, 2s));
  const auto sent = everyByteValue(40);
  EXPECT_EQ(atDevice.bytes, std::vector<std::uint8_t>(sent.begin(), sent.begin() + 16));
}

// A host writing to an emulator's pty as fast as the kernel takes it (a pty
// ignores the baud): the emulator holds at most the host's transmit buffer
// (4 KiB) and one read, stops reading the pty beyond it, so the host's
// writes wait as on a real 9600-baud port; what arrives is what was
// written, in order, at the line's pace.
TEST_F(PtyTest, AHostWritingFasterThanTheLineIsHeldBackNotBuffered) {
  const auto settings = link::serial8N1(9600);
  auto pty = openPty(settings);
  const int fd = openBareHost(*pty);
  ASSERT_GE(fd, 0);
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 2s));
  Collected atDevice;
  collect(pty->device(), atDevice);
  const auto data = everyByteValue(4 << 20);
  const auto [written, mostHeld] = floodFor(runner, fd, data, *pty, 1500ms);
  // What the kernel's pty buffers take (tens of KiB), the 4 KiB transmit
  // buffer, one 4 KiB read and 1.5 s of a 960-byte-a-second line.
  EXPECT_LT(written, 160'000u) << "the emulator kept reading a host faster than its line";
  EXPECT_LE(mostHeld, 4096u + 4096u);
  EXPECT_GT(atDevice.bytes.size(), 900u);   // the line kept carrying meanwhile
  EXPECT_LT(atDevice.bytes.size(), 1700u);  // at its pace: 1.5 s of 960 bytes a second
  EXPECT_TRUE(std::equal(atDevice.bytes.begin(), atDevice.bytes.end(), data.begin()));
  EXPECT_EQ(pty->counters().bytesDroppedOverflow, 0u);
  ::close(fd);
}

// A host that opens the pty and never reads: the kernel's pty buffers fill,
// then the device end holds at most hostReceiveBuffer (64 KiB) and loses
// the rest, counted, as the host's UART would overrun; what the host reads
// when it does is the start of what was sent, in order.
TEST_F(PtyTest, AHostThatDoesNotReadLosesWhatIsBeyondItsReceiveBuffer) {
  const auto settings = link::serial8N1(4000000);
  auto pty = openPty(settings);
  const int fd = openBareHost(*pty);
  ASSERT_GE(fd, 0);
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 2s));
  constexpr std::size_t kSent = 256 * 1024;
  const auto data = everyByteValue(kSent);
  pty->device().write(data);
  ASSERT_TRUE(runner.runUntil(
      [&] { return pty->stats(link::Direction::DeviceToHost).bytesDelivered == kSent; }, 5s));
  const std::uint64_t lost = pty->counters().bytesDiscardedNoPeer;
  EXPECT_LE(lost, kSent - 64 * 1024) << "lost before the receive buffer was full";
  EXPECT_GE(lost, 64 * 1024u) << "the kernel cannot hold " << kSent - lost - 64 * 1024;
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 4096> chunk{};
  runner.runUntil(
      [&] {
        for (ssize_t n; (n = ::read(fd, chunk.data(), chunk.size())) > 0;)
          got.insert(got.end(), chunk.begin(), chunk.begin() + n);
        return got.size() >= kSent - lost;
      },
      3s);
  EXPECT_EQ(got.size(), kSent - lost);
  EXPECT_TRUE(std::equal(got.begin(), got.end(), data.begin()));
  ::close(fd);
}

TEST_F(PtyTest, WireFaultsApplyOverThePty) {
  const auto settings = link::serial8N1(4000000);
  auto pty = openPty(settings);
  link::Fault flip;
  flip.kind = link::FaultKind::FlipBits;
  flip.direction = link::Direction::DeviceToHost;
  flip.atByte = 3;
  flip.flipMask = 0x80;
  pty->addFault(flip);
  link::Fault drop;
  drop.kind = link::FaultKind::DropBytes;
  drop.direction = link::Direction::HostToDevice;
  drop.atByte = 0;
  drop.count = 2;
  pty->addFault(drop);
  auto host = attach(*pty, settings);
  Collected atHost, atDevice;
  collect(*host, atHost);
  collect(pty->device(), atDevice);
  pty->device().write(std::vector<std::uint8_t>{1, 2, 3, 4, 5});
  host->write(std::vector<std::uint8_t>{10, 11, 12, 13});
  ASSERT_TRUE(
      runner.runUntil([&] { return atHost.bytes.size() == 5 && atDevice.bytes.size() == 2; }, 2s));
  EXPECT_EQ(atHost.bytes, (std::vector<std::uint8_t>{1, 2, 3, 4 ^ 0x80, 5}));
  EXPECT_EQ(atDevice.bytes, (std::vector<std::uint8_t>{12, 13}));
  EXPECT_EQ(pty->firedFaults().size(), 2u);
}

TEST_F(PtyTest, HangupFaultClosesThePtyForBothEnds) {
  const auto settings = link::serial8N1(115200);
  auto pty = openPty(settings);
  link::Fault cut;
  cut.kind = link::FaultKind::HangUp;
  cut.direction = link::Direction::DeviceToHost;
  cut.atByte = 10;
  pty->addFault(cut);
  auto host = attach(*pty, settings);
  Collected atHost, atDevice;
  collect(*host, atHost);
  collect(pty->device(), atDevice);
  pty->device().write(everyByteValue(20));
  ASSERT_TRUE(
      runner.runUntil([&] { return !atHost.hangups.empty() && !atDevice.hangups.empty(); }, 2s));
  // Bytes 0..9 were on the line before the cut and arrive; nothing after.
  EXPECT_EQ(atHost.bytes, everyByteValue(10));
  EXPECT_NE(atDevice.hangups[0].reason.find("hang-up fault"), std::string::npos);
  EXPECT_EQ(pty->counters().bytesDiscardedNoPeer, 10u);
}

}  // namespace
}  // namespace director::io
