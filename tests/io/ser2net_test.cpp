// SPDX-License-Identifier: MIT
/// @file
/// @brief Interop: ser2net (Debian 12's 4.3.11) between our RFC 2217 client and our device ends.
///
///   pty:    Rfc2217HostEnd ─ TCP ─ ser2net telnet(rfc2217) ─ serialdev ─ pty slave ═ PtyDeviceLink
///   chain:  Rfc2217HostEnd ─ TCP ─ ser2net telnet(rfc2217) ─ telnet(rfc2217) client ─ TCP ─
///   Rfc2217DeviceLink
///
/// The first is ser2net serving a port the way it serves a real one (here a
/// pty: no modem lines). The second is ser2net's own RFC 2217 client side
/// against our server: RTS and DTR go all the way through.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "io/pty.hpp"
#include "io/rfc2217.hpp"
#include "tests/io/io_test_support.hpp"
#include "tests/io/ser2net_support.hpp"

namespace director::io {
namespace {

using test::collect;
using test::Collected;
using test::everyByteValue;
using test::Ser2net;

class Ser2netTest : public ::testing::Test {
 protected:
  std::unique_ptr<Rfc2217HostEnd> connect(std::uint16_t port, const link::LineSettings& s) {
    Status status;
    HostLinkOptions options;
    options.rfc2217ReplyTimeout = 300ms;
    options.onWarning = [this](const std::string& w) { warnings.push_back(w); };
    auto client = Rfc2217HostEnd::connect(runner, "127.0.0.1", port, s, status, options);
    EXPECT_TRUE(status) << status.toString();
    return client;
  }
  RealtimeRunner runner;
  std::vector<std::string> warnings;
};

TEST_F(Ser2netTest, ServesAPtyTransparentlyWithItsLineSettings) {
  const auto device = link::serial8N1(115200);
  const std::string symlink = "/tmp/director-ser2net-pty-" + std::to_string(::getpid());
  Status status;
  auto pty = PtyDeviceLink::open(runner, device, symlink, {}, status);
  ASSERT_TRUE(pty) << status.toString();
  Ser2net ser2net(
      "connection: &dev\n"
      "  accepter: telnet(rfc2217),tcp,127.0.0.1,${PORT}\n"
      "  connector: serialdev," +
      symlink + ",9600n81,local\n");
  ASSERT_TRUE(ser2net.start());
  auto client = connect(ser2net.port(), device);
  ASSERT_TRUE(client);
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 2s)) << ser2net.log();
  EXPECT_EQ(client->serverSignature(), "ser2net");
  // ser2net set the pty to what we asked (seen through the master).
  EXPECT_EQ(pty->hostLineSettings(), device);
  EXPECT_TRUE(client->capabilities().lineSettings);
  // A pty has no modem lines; ser2net does not answer RTS/DTR then.
  EXPECT_FALSE(client->capabilities().modemLines);
  const Status rts = client->setRts(true);
  EXPECT_EQ(rts.code(), Errc::Unsupported);
  EXPECT_NE(rts.reason().find("did not answer SET-CONTROL RTS ON"), std::string::npos)
      << rts.reason();

  Collected atHost, atDevice;
  collect(*client, atHost);
  collect(pty->device(), atDevice);
  const auto down = everyByteValue(1500);  // 0xFF (IAC), CR NUL among them
  const auto up = everyByteValue(1200);
  pty->device().write(down);
  client->write(up);
  ASSERT_TRUE(runner.runUntil(
      [&] { return atHost.bytes.size() >= down.size() && atDevice.bytes.size() >= up.size(); }, 5s))
      << "host got " << atHost.bytes.size() << ", device got " << atDevice.bytes.size();
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_EQ(atDevice.bytes, up);

  // A glove's baud change, remotely.
  ASSERT_TRUE(client->setLineSettings(link::serial8N1(38400)));
  EXPECT_EQ(pty->hostLineSettings(), link::serial8N1(38400));
  // 1.5 stop bits cannot be asked for; an odd baud ser2net takes (termios2).
  EXPECT_TRUE(client->setLineSettings(link::serial8N1(12345)));
  ASSERT_TRUE(client->flushInput());
}

TEST_F(Ser2netTest, Ser2netsClientSideAgainstOurServerCarriesRtsAndDtr) {
  // Our server on a thread of its own: the client's calls wait for ser2net,
  // which waits for our server.
  test::RunnerThread peer;
  const auto device = link::serial8N1(115200);
  std::vector<link::ModemControl> seen;  // on the server's thread
  auto server = peer.call([&] {
    Status status;
    auto link = Rfc2217DeviceLink::listen(peer.runner(), "127.0.0.1", 0, device, {}, status);
    EXPECT_TRUE(status) << status.toString();
    if (link) link->onModemControl([&](link::ModemControl mc, Instant) { seen.push_back(mc); });
    return link;
  });
  ASSERT_TRUE(server);
  auto onServer = [&](auto fn) { return peer.call(fn); };
  Ser2net ser2net(
      "connection: &chain\n"
      "  accepter: telnet(rfc2217),tcp,127.0.0.1,${PORT}\n"
      "  connector: telnet(rfc2217),tcp,127.0.0.1," +
      std::to_string(onServer([&] { return server->port(); })) + "\n");
  ASSERT_TRUE(ser2net.start());
  auto client = connect(ser2net.port(), device);
  ASSERT_TRUE(client) << ser2net.log();
  ASSERT_TRUE(test::eventually(
      runner, [&] { return onServer([&] { return server->hostAttached(); }); }, 2s))
      << ser2net.log();
  EXPECT_TRUE(client->capabilities().modemLines) << (warnings.empty() ? "" : warnings.front());
  ASSERT_TRUE(client->setRts(true));
  ASSERT_TRUE(client->setRts(false));
  ASSERT_TRUE(client->setDtr(false));
  ASSERT_TRUE(test::eventually(
      runner,
      [&] {
        return onServer([&] { return *server->modemControl(); }) ==
               link::ModemControl{false, false};
      },
      2s));
  EXPECT_TRUE(onServer([&] {
    return std::find(seen.begin(), seen.end(), link::ModemControl{true, true}) != seen.end();
  }));
  ASSERT_TRUE(client->setLineSettings(link::LineSettings{9600, 8, link::Parity::Even, 1}));
  EXPECT_EQ(onServer([&] { return server->hostLineSettings(); }),
            (link::LineSettings{9600, 8, link::Parity::Even, 1}));

  onServer([&] {
    server->device().setLineSettings(link::LineSettings{9600, 8, link::Parity::Even, 1});
  });
  Collected atHost;
  const auto down = everyByteValue(100);  // 0.11 s at 9600 8E1
  const auto up = everyByteValue(100);
  EXPECT_EQ(test::exchangeWithPeer(runner, peer, *client, server->device(), down, up, atHost), up);
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_EQ(client->protocol().counters().abandoned, 0U);
  client.reset();
  onServer([&] { server.reset(); });
}

}  // namespace
}  // namespace director::io
