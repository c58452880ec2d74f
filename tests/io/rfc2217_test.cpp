// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the RFC 2217 client (Rfc2217HostEnd) against the RFC 2217 server
///        (Rfc2217DeviceLink) on loopback: negotiation, transparent bytes, line settings and modem
///        lines seen at the device end, refusals reported with their reason, purges, and a server
///        that does not speak Telnet at all.
#include "io/rfc2217.hpp"

#include <gtest/gtest.h>

#include "io/link_spec.hpp"
#include "tests/io/io_test_support.hpp"

namespace director::io {
namespace {

using test::collect;
using test::Collected;
using test::everyByteValue;

/// The server runs on a thread of its own: the client's calls wait for its
/// answers, so it cannot share the client's runner (docs/links.md).
class Rfc2217Test : public ::testing::Test {
 protected:
  void TearDown() override {
    onServer([this] {
      server.reset();
      raw.reset();
    });
  }
  template <typename F>
  auto onServer(F&& fn) -> decltype(fn()) {
    return peer.call(std::forward<F>(fn));
  }
  void serve(const link::LineSettings& s) {
    server = onServer([&] {
      Status status;
      auto link = Rfc2217DeviceLink::listen(peer.runner(), "127.0.0.1", 0, s, {}, status);
      EXPECT_TRUE(status) << status.toString();
      return link;
    });
    ASSERT_TRUE(server);
    port = onServer([this] { return server->port(); });
  }
  bool attached() {
    return test::eventually(
        runner, [this] { return onServer([this] { return server->hostAttached(); }); }, 2s);
  }
  /// Connects (the handshake runs inside connect) and waits until the
  /// server has seen the host attach.
  std::unique_ptr<Rfc2217HostEnd> connect(const link::LineSettings& s) {
    Status status;
    HostLinkOptions options;
    options.onWarning = [this](const std::string& w) { warnings.push_back(w); };
    auto client = Rfc2217HostEnd::connect(runner, "127.0.0.1", port, s, status, options);
    EXPECT_TRUE(status) << status.toString();
    if (client) {
      EXPECT_TRUE(attached());
    }
    return client;
  }
  link::ModemControl serverLines() {
    return onServer([this] { return *server->modemControl(); });
  }
  std::optional<link::LineSettings> serverHostSettings() {
    return onServer([this] { return server->hostLineSettings(); });
  }

  test::RunnerThread peer;
  RealtimeRunner runner;
  std::unique_ptr<Rfc2217DeviceLink> server;
  std::unique_ptr<TcpDeviceLink> raw;
  std::uint16_t port = 0;
  std::vector<std::string> warnings;
};

TEST_F(Rfc2217Test, NegotiatesTheLineAndTheModemLines) {
  serve(link::serial8N1(115200));
  std::vector<std::pair<link::ModemControl, Instant>> seen;  // on the server's thread
  onServer([&] {
    server->onModemControl([&](link::ModemControl mc, Instant at) { seen.emplace_back(mc, at); });
  });
  EXPECT_EQ(serverLines(), (link::ModemControl{false, false}));  // nobody connected
  auto client = connect(link::LineSettings{38400, 7, link::Parity::Even, 2});
  ASSERT_TRUE(client);
  EXPECT_EQ(client->capabilities().kind, "rfc2217");
  EXPECT_TRUE(client->capabilities().lineSettings);
  EXPECT_TRUE(client->capabilities().modemLines);
  EXPECT_EQ(client->name(), "rfc2217:127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(client->serverSignature(), "Director emulator");
  // The device end sees what the host asked for, as through a pty master.
  EXPECT_EQ(serverHostSettings(), (link::LineSettings{38400, 7, link::Parity::Even, 2}));
  EXPECT_EQ(serverLines(), (link::ModemControl{true, true}));
  EXPECT_EQ(client->modemControl(), (link::ModemControl{true, true}));
  // The Flock's reset: RTS down after up; the device end is told, with
  // the instant (both clocks are CLOCK_MONOTONIC).
  const Instant before = runner.now();
  ASSERT_TRUE(client->setRts(false));
  EXPECT_EQ(serverLines(), (link::ModemControl{false, true}));
  onServer([&] {
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back().first, (link::ModemControl{false, true}));
    EXPECT_GE(seen.back().second, before);
  });
  ASSERT_TRUE(client->setDtr(false));
  EXPECT_EQ(serverLines(), (link::ModemControl{false, false}));
  EXPECT_EQ(client->modemControl(), (link::ModemControl{false, false}));
  ASSERT_TRUE(client->setLineSettings(link::serial8N1(9600)));
  EXPECT_EQ(serverHostSettings(), link::serial8N1(9600));
  EXPECT_EQ(client->lineSettings(), link::serial8N1(9600));
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  // Leaving closes the port: the lines drop.
  client->close();
  ASSERT_TRUE(test::eventually(
      runner, [&] { return onServer([&] { return !server->hostAttached(); }); }, 2s));
  EXPECT_EQ(serverLines(), (link::ModemControl{false, false}));
  EXPECT_EQ(serverHostSettings(), std::nullopt);
}

TEST_F(Rfc2217Test, EveryByteValueBothWaysPacedAtTheDeviceBaud) {
  const auto settings = link::serial8N1(115200);
  serve(settings);
  auto client = connect(settings);
  ASSERT_TRUE(client);
  Collected atHost;
  const auto down = everyByteValue(2000);  // every value, 0xFF (IAC) and CR among them
  const auto up = everyByteValue(3000);
  const Instant start = runner.now();
  EXPECT_EQ(test::exchangeWithPeer(runner, peer, *client, server->device(), down, up, atHost), up);
  EXPECT_EQ(atHost.bytes, down);
  EXPECT_GE(atHost.at.back(), settings.charactersEnd(start, 2000));
  EXPECT_EQ(client->counters().bytesReceived, down.size());
  EXPECT_EQ(onServer([&] { return server->counters().framingErrors; }), 0U);
}

TEST_F(Rfc2217Test, WhatTheServerRefusesIsUnsupportedWithItsReason) {
  serve(link::serial8N1(115200));
  auto client = connect(link::serial8N1(115200));
  ASSERT_TRUE(client);
  // 12345 baud: a UART has no such rate; the server keeps 115200 and says so.
  const Status s = client->setLineSettings(link::serial8N1(12345));
  EXPECT_EQ(s.code(), Errc::Unsupported);
  EXPECT_NE(s.reason().find("answered SET-BAUDRATE 115200 to SET-BAUDRATE 12345"),
            std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("the port is at 115200 8N1"), std::string::npos) << s.reason();
  EXPECT_EQ(client->lineSettings(), link::serial8N1(115200));
  EXPECT_EQ(serverHostSettings(), link::serial8N1(115200));
  EXPECT_EQ(client->protocol().counters().refused, 1U);
}

TEST_F(Rfc2217Test, OpeningAtSettingsTheServerKeepsFails) {
  serve(link::serial8N1(115200));
  Status status;
  auto client = Rfc2217HostEnd::connect(runner, "127.0.0.1", port, link::serial8N1(12345), status);
  EXPECT_FALSE(client);
  EXPECT_EQ(status.code(), Errc::Unsupported);
  EXPECT_NE(status.reason().find("asked for 12345 8N1"), std::string::npos) << status.reason();
}

TEST_F(Rfc2217Test, FlushDropsWhatTheDeviceSentBeforeIt) {
  const auto settings = link::serial8N1(921600);
  serve(settings);
  auto client = connect(settings);
  ASSERT_TRUE(client);
  Collected atHost;
  collect(*client, atHost);
  onServer([&] { server->device().write(std::vector<std::uint8_t>(200, 0x55)); });
  ASSERT_TRUE(test::eventually(
      runner, [&] { return atHost.bytes.size() >= 200; }, 2s));
  // These reach the client while it is not receiving: they wait in it, and
  // the flush drops them with whatever is still on its way.
  client->setReceiving(false);
  onServer([&] { server->device().write(std::vector<std::uint8_t>(100, 0x66)); });
  ASSERT_TRUE(test::eventually(
      runner,
      [&] { return onServer([&] { return server->transmitIdleAt() < peer.runner().now(); }); },
      2s));
  ASSERT_TRUE(client->flushInput());
  client->setReceiving(true);
  const std::vector<std::uint8_t> fresh = {1, 2, 3};
  onServer([&] { server->device().write(fresh); });
  ASSERT_TRUE(test::eventually(
      runner, [&] { return atHost.bytes.size() >= 203; }, 2s));
  EXPECT_EQ(std::vector<std::uint8_t>(atHost.bytes.begin() + 200, atHost.bytes.end()), fresh);
}

TEST_F(Rfc2217Test, ModemStatusIsNotifiedToTheClient) {
  serve(link::serial8N1(115200));
  auto client = connect(link::serial8N1(115200));
  ASSERT_TRUE(client);
  EXPECT_EQ(client->modemStatus(), (link::ModemStatus{}));
  onServer([&] { server->device().setModemStatus(link::ModemStatus{true, true, false, false}); });
  ASSERT_TRUE(test::eventually(
      runner,
      [&] {
        return client->modemStatus() == link::ModemStatus{true, true, false, false};
      },
      2s));
}

TEST_F(Rfc2217Test, AServerWithoutTelnetIsADataPathWithAWarning) {
  // A raw TCP port (what tcp: is for) answers no negotiation at all.
  raw = onServer([&] {
    Status status;
    return TcpDeviceLink::listen(peer.runner(), "127.0.0.1", 0, link::serial8N1(9600), {}, status);
  });
  ASSERT_TRUE(raw);
  HostLinkOptions options;
  options.rfc2217ReplyTimeout = 100ms;
  options.onWarning = [this](const std::string& w) { warnings.push_back(w); };
  Status status;
  auto client = Rfc2217HostEnd::connect(runner, "127.0.0.1", onServer([&] { return raw->port(); }),
                                        link::serial8N1(9600), status, options);
  ASSERT_TRUE(client) << status.toString();
  EXPECT_FALSE(client->capabilities().lineSettings);
  EXPECT_FALSE(client->capabilities().modemLines);
  const Status rts = client->setRts(true);
  EXPECT_EQ(rts.code(), Errc::Unsupported);
  EXPECT_NE(rts.reason().find("did not answer the Telnet negotiation"), std::string::npos)
      << rts.reason();
  EXPECT_NE(rts.reason().find("tcp:HOST:PORT"), std::string::npos);
  ASSERT_TRUE(runner.runUntil([&] { return !warnings.empty(); }, 2s));
  EXPECT_NE(warnings[0].find("did not answer"), std::string::npos);
}

TEST_F(Rfc2217Test, LinkSpecsOpenBothSides) {
  std::string error;
  const auto serverSpec = LinkSpec::parse("rfc2217-server:127.0.0.1:0", &error);
  ASSERT_TRUE(serverSpec) << error;
  Status status;
  auto device = onServer(
      [&] { return openDeviceLink(peer.runner(), *serverSpec, link::serial8N1(57600), status); });
  ASSERT_TRUE(device) << status.toString();
  EXPECT_EQ(device->capabilities().kind, "rfc2217");
  const auto clientSpec = LinkSpec::parse("rfc2217:" + device->path(), &error);
  ASSERT_TRUE(clientSpec) << error;
  auto client = openHostLink(runner, *clientSpec, link::serial8N1(57600), status);
  ASSERT_TRUE(client) << status.toString();
  EXPECT_TRUE(client->capabilities().modemLines);
  // The wrong side of each is a clear error.
  EXPECT_FALSE(openHostLink(runner, *serverSpec, link::serial8N1(9600), status));
  EXPECT_NE(status.reason().find("a driver opens rfc2217:"), std::string::npos);
  EXPECT_FALSE(openDeviceLink(runner, *clientSpec, link::serial8N1(9600), status));
  EXPECT_NE(status.reason().find("rfc2217-server:"), std::string::npos);
  client.reset();
  onServer([&] { device.reset(); });
}

}  // namespace
}  // namespace director::io
