// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the raw TCP device end (server) and host end (client) on loopback.
#include "io/tcp.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>

#include "io/link_spec.hpp"
#include "tests/io/io_test_support.hpp"

namespace director::io {
namespace {

using test::collect;
using test::Collected;
using test::everyByteValue;
using test::floodFor;

class TcpTest : public ::testing::Test {
 protected:
  std::unique_ptr<TcpDeviceLink> listen(const link::LineSettings& s, bool reconnect) {
    DeviceLinkOptions options;
    options.waitForReconnect = reconnect;
    Status status;
    auto server = TcpDeviceLink::listen(runner, "127.0.0.1", 0, s, options, status);
    EXPECT_TRUE(status) << status.toString();
    return server;
  }
  std::unique_ptr<TcpHostEnd> connect(const TcpDeviceLink& server) {
    Status status;
    auto client =
        TcpHostEnd::connect(runner, "127.0.0.1", server.port(), link::serial8N1(9600), status);
    EXPECT_TRUE(status) << status.toString();
    return client;
  }
  RealtimeRunner runner;
};

TEST_F(TcpTest, RoundTripIsIntactAndPaced) {
  const auto settings = link::serial8N1(115200);
  auto server = listen(settings, false);
  EXPECT_EQ(server->path(), "127.0.0.1:" + std::to_string(server->port()));
  auto client = connect(*server);
  ASSERT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  Collected atHost, atDevice;
  collect(*client, atHost);
  collect(server->device(), atDevice);
  const auto down = everyByteValue(2000);
  const auto up = everyByteValue(3000);
  const Instant start = runner.now();
  server->device().write(down);
  client->write(up);
  ASSERT_TRUE(runner.runUntil(
      [&] { return atHost.bytes.size() >= down.size() && atDevice.bytes.size() >= up.size(); },
      5s));
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_EQ(atDevice.bytes, up);
  // 2000 characters at 115200 8N1 take 173.6 ms on the line.
  EXPECT_GE(atHost.at.back(), settings.charactersEnd(start, 2000));
}

// A host writing to an emulator's socket as fast as the kernel takes it:
// the device end holds at most the host's transmit buffer (4 KiB) and one
// read, and reads again only as the line carries the bytes, so what the
// device gets is what was written, in order, at the line's pace (the rest
// waits in the kernel's socket buffers, or in the host's write).
TEST_F(TcpTest, AHostWritingFasterThanTheLineIsHeldBackNotBuffered) {
  const auto settings = link::serial8N1(115200);
  auto server = listen(settings, false);
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(server->port());
  ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);  // EINPROGRESS
  ASSERT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  Collected atDevice;
  collect(server->device(), atDevice);
  const auto data = everyByteValue(8 << 20);  // far ahead of an 11.5 KB/s line
  const Instant start = runner.now();
  const auto [written, mostHeld] = floodFor(runner, fd, data, *server, 1s);
  const double seconds = toSeconds(runner.now() - start);
  EXPECT_LE(mostHeld, 4096u + 4096u);
  // The line kept carrying, at its pace (11 520 bytes a second), resuming
  // the reads as it went (more than the first 8 KiB arrived).
  EXPECT_GT(static_cast<double>(atDevice.bytes.size()), 0.8 * 11520 * seconds);
  EXPECT_LT(static_cast<double>(atDevice.bytes.size()), 1.1 * 11520 * seconds + 64);
  EXPECT_GT(written, atDevice.bytes.size() + 4096) << "the host was never ahead of the line";
  EXPECT_TRUE(std::equal(atDevice.bytes.begin(), atDevice.bytes.end(), data.begin()));
  EXPECT_EQ(server->counters().bytesDroppedOverflow, 0u);
  ::close(fd);
}

TEST_F(TcpTest, NoLineSettingsOrModemLinesOverRawTcp) {
  auto server = listen(link::serial8N1(9600), false);
  auto client = connect(*server);
  EXPECT_EQ(client->setLineSettings(link::serial8N1(19200)).code(), Errc::Unsupported);
  const Status rts = client->setRts(true);
  EXPECT_EQ(rts.code(), Errc::Unsupported);
  EXPECT_NE(rts.reason().find("RFC 2217"), std::string::npos);
  EXPECT_EQ(client->setDtr(true).code(), Errc::Unsupported);
  EXPECT_EQ(client->modemStatus(), std::nullopt);
  EXPECT_EQ(server->hostLineSettings(), std::nullopt);
  EXPECT_EQ(server->modemControl(), std::nullopt);
  EXPECT_EQ(client->capabilities().kind, "tcp");
}

TEST_F(TcpTest, HostDisconnectIsAHangupAtTheDevice) {
  auto server = listen(link::serial8N1(9600), false);
  auto client = connect(*server);
  ASSERT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  Collected atDevice;
  collect(server->device(), atDevice);
  client->close();
  ASSERT_TRUE(runner.runUntil([&] { return !atDevice.hangups.empty(); }, 2s));
  EXPECT_NE(atDevice.hangups[0].reason.find("disconnected"), std::string::npos);
  EXPECT_FALSE(server->isOpen());
}

TEST_F(TcpTest, DeviceCloseIsAHangupAtTheHost) {
  auto server = listen(link::serial8N1(9600), false);
  auto client = connect(*server);
  ASSERT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  Collected atHost;
  collect(*client, atHost);
  server->device().close();
  ASSERT_TRUE(runner.runUntil([&] { return !atHost.hangups.empty(); }, 2s));
  EXPECT_NE(atHost.hangups[0].reason.find("closed the connection"), std::string::npos);
  EXPECT_FALSE(client->isOpen());
}

TEST_F(TcpTest, ServesOneHostAtATimeAndTheNextAfterTheFirstLeaves) {
  auto server = listen(link::serial8N1(115200), true);
  auto first = connect(*server);
  ASSERT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  Collected atDevice;
  collect(server->device(), atDevice);
  // The second connects (the kernel's backlog) but is not served yet.
  auto second = connect(*server);
  second->write(std::vector<std::uint8_t>{2, 2});
  first->write(std::vector<std::uint8_t>{1});
  ASSERT_TRUE(runner.runUntil([&] { return atDevice.bytes.size() >= 1; }, 2s));
  EXPECT_EQ(atDevice.bytes, std::vector<std::uint8_t>{1});
  first->close();
  ASSERT_TRUE(runner.runUntil(
      [&] { return server->attachCount() == 2 && atDevice.bytes.size() >= 3; }, 2s));
  EXPECT_EQ(atDevice.bytes, (std::vector<std::uint8_t>{1, 2, 2}));
  EXPECT_TRUE(atDevice.hangups.empty());
  Collected atSecond;
  collect(*second, atSecond);
  server->device().write(std::vector<std::uint8_t>{7, 8, 9});
  ASSERT_TRUE(runner.runUntil([&] { return atSecond.bytes.size() >= 3; }, 2s));
  EXPECT_EQ(atSecond.bytes, (std::vector<std::uint8_t>{7, 8, 9}));
}

TEST_F(TcpTest, LinkSpecsOpenBothSides) {
  Status status;
  auto server =
      openDeviceLink(runner, *LinkSpec::parse("tcp:127.0.0.1:0"), link::serial8N1(9600), status);
  ASSERT_TRUE(server) << status.toString();
  auto client = openHostLink(runner, *LinkSpec::parse("tcp:" + server->path()),
                             link::serial8N1(9600), status);
  ASSERT_TRUE(client) << status.toString();
  EXPECT_TRUE(runner.runUntil([&] { return server->hostAttached(); }, 2s));
  auto refused =
      openHostLink(runner, *LinkSpec::parse("tcp:127.0.0.1:1"), link::serial8N1(9600), status);
  EXPECT_FALSE(refused);
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_NE(status.reason().find("cannot connect to 127.0.0.1:1"), std::string::npos);
}

}  // namespace
}  // namespace director::io
