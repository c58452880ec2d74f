// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 1: RFC 2217 messages and the client's and server's protocol state, on the RFC's
///        message layouts and on a transcript of what ser2net 4.3.11 (Debian 12) sends, replayed at
///        every chunk size.
#include "core/link/rfc2217.hpp"

#include <gtest/gtest.h>

namespace director::link::rfc2217 {
namespace {

using Bytes = std::vector<std::uint8_t>;
using telnet::kDo;
using telnet::kDont;
using telnet::kIac;
using telnet::kSb;
using telnet::kSe;
using telnet::kWill;
using telnet::kWont;

Bytes wireOf(const Message& m) {
  Bytes wire;
  appendMessage(wire, m);
  return wire;
}

TEST(Rfc2217, MessagesAreLaidOutAsTheRfcSays) {
  // §2: IAC SB COM-PORT-OPTION SET-BAUDRATE <value(4)> IAC SE, network order.
  EXPECT_EQ(wireOf(setBaudRate(9600)),
            (Bytes{kIac, kSb, 44, 1, 0x00, 0x00, 0x25, 0x80, kIac, kSe}));
  EXPECT_EQ(wireOf(setBaudRate(115200)),
            (Bytes{kIac, kSb, 44, 1, 0x00, 0x01, 0xC2, 0x00, kIac, kSe}));
  EXPECT_EQ(wireOf(setDataSize(7)), (Bytes{kIac, kSb, 44, 2, 7, kIac, kSe}));
  EXPECT_EQ(wireOf(setParity(Parity::Even)), (Bytes{kIac, kSb, 44, 3, 3, kIac, kSe}));
  EXPECT_EQ(wireOf(setStopSize(2)), (Bytes{kIac, kSb, 44, 4, 2, kIac, kSe}));
  // §3: SET-CONTROL RTS ON is value 11, DTR OFF 9.
  EXPECT_EQ(wireOf(setControl(control::kRtsOn)), (Bytes{kIac, kSb, 44, 5, 11, kIac, kSe}));
  EXPECT_EQ(wireOf(setControl(control::kDtrOff)), (Bytes{kIac, kSb, 44, 5, 9, kIac, kSe}));
  EXPECT_EQ(wireOf(purgeData(purge::kReceiveBuffer)), (Bytes{kIac, kSb, 44, 12, 1, kIac, kSe}));
  // §4: a mask of 255 is an IAC inside the subnegotiation: doubled.
  EXPECT_EQ(wireOf(setModemStateMask(0xFF)), (Bytes{kIac, kSb, 44, 11, 0xFF, 0xFF, kIac, kSe}));
  // The server's answer is the command + 100.
  EXPECT_EQ(wireOf(answer(Command::SetBaudRate, {0, 0, 0x25, 0x80})),
            (Bytes{kIac, kSb, 44, 101, 0x00, 0x00, 0x25, 0x80, kIac, kSe}));
  // A baud whose bytes hold 255 (16777215 = 00 FF FF FF).
  EXPECT_EQ(wireOf(setBaudRate(0xFFFFFF)),
            (Bytes{kIac, kSb, 44, 1, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, kIac, kSe}));
}

TEST(Rfc2217, ParsesAndRefusesWithAReason) {
  const auto m = parseMessage(Bytes{101, 0, 1, 0xC2, 0});
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->fromServer);
  EXPECT_EQ(m->command, Command::SetBaudRate);
  EXPECT_EQ(baudOf(m->value), 115200U);
  EXPECT_EQ(describe(*m), "SET-BAUDRATE 115200");
  std::string why;
  EXPECT_FALSE(parseMessage(Bytes{113}, &why));
  EXPECT_NE(why.find("unknown"), std::string::npos);
  EXPECT_FALSE(parseMessage(Bytes{101, 0, 1}, &why));
  EXPECT_NE(why.find("SET-BAUDRATE with a 2-byte value"), std::string::npos);
  // pySerial notes sredird answering a baud in 8 bytes: its first 4 count.
  const auto eight = parseMessage(Bytes{101, 0, 0, 0x25, 0x80, 0, 0, 0, 0});
  ASSERT_TRUE(eight);
  EXPECT_EQ(baudOf(eight->value), 9600U);
  EXPECT_EQ(describe(setControl(control::kRtsOn)), "SET-CONTROL RTS ON");
}

TEST(Rfc2217, ControlValuesGroupAndLineSettingsMap) {
  EXPECT_EQ(controlGroup(control::kRtsOn), ControlGroup::Rts);
  EXPECT_EQ(controlGroup(control::kRequestRts), ControlGroup::Rts);
  EXPECT_EQ(controlGroup(control::kDtrOff), ControlGroup::Dtr);
  EXPECT_EQ(controlGroup(control::kFlowNone), ControlGroup::OutboundFlow);
  EXPECT_EQ(controlGroup(control::kFlowDsr), ControlGroup::OutboundFlow);
  EXPECT_EQ(controlGroup(control::kInboundFlowDtr), ControlGroup::InboundFlow);
  EXPECT_EQ(controlGroup(control::kBreakOn), ControlGroup::Break);
  EXPECT_EQ(controlGroup(20), std::nullopt);
  EXPECT_EQ(parityOf(4), std::nullopt);    // mark: not a link::Parity
  EXPECT_EQ(stopBitsOf(3), std::nullopt);  // 1.5
  LineSettings line = serial8N1(9600);
  for (const Message& request : lineRequests(LineSettings{38400, 7, Parity::Odd, 2})) {
    Message a = request;
    a.fromServer = true;
    EXPECT_TRUE(applyAnswer(a, line)) << describe(request);
  }
  EXPECT_EQ(line, (LineSettings{38400, 7, Parity::Odd, 2}));
  const ModemStatus on{true, true, true, false};
  EXPECT_EQ(modemStatusOf(modemStateByte(on, {})), on);
  EXPECT_EQ(modemStateByte(on, {}), modemstate::kCts | modemstate::kDsr |
                                        modemstate::kCarrierDetect | modemstate::kDeltaCts |
                                        modemstate::kDeltaDsr | modemstate::kDeltaCarrierDetect);
}

/// Feeds `wire` to a client in chunks; returns its events and answers.
std::vector<ClientProtocol::Event> feed(ClientProtocol& c, const Bytes& wire, std::size_t chunk,
                                        Bytes& answered) {
  std::vector<ClientProtocol::Event> events;
  for (std::size_t i = 0; i < wire.size(); i += chunk) {
    c.receive(std::span<const std::uint8_t>(wire.data() + i, std::min(chunk, wire.size() - i)),
              events, answered);
  }
  return events;
}

TEST(Rfc2217Client, OpensAsTheRfcSays) {
  ClientProtocol c;
  Bytes wire;
  c.open(wire);
  // §1: the client WILLs COM-PORT-OPTION; BINARY both ways (RFC 856), SGA.
  EXPECT_EQ(wire,
            (Bytes{kIac, kWill, 44, kIac, kDo, 0, kIac, kWill, 0, kIac, kDo, 3, kIac, kWill, 3}));
  EXPECT_EQ(c.comPort(), ComPortState::Negotiating);
}

TEST(Rfc2217Client, Ser2netOpeningTranscriptAtEveryChunkSize) {
  // What ser2net 4.3.11 sends on connecting to a telnet(rfc2217) accepter:
  // WILL SGA, DO SGA, WILL ECHO, DONT ECHO, DO BINARY, WILL BINARY, DO
  // COM-PORT-OPTION; then, once we have said WILL, NOTIFY-MODEMSTATE 0.
  const Bytes opening = {0xff, 0xfb, 0x03, 0xff, 0xfd, 0x03, 0xff, 0xfb, 0x01, 0xff,
                         0xfe, 0x01, 0xff, 0xfd, 0x00, 0xff, 0xfb, 0x00, 0xff, 0xfd,
                         0x2c, 0xff, 0xfa, 0x2c, 0x6b, 0x00, 0xff, 0xf0};
  for (std::size_t chunk = 1; chunk <= opening.size(); ++chunk) {
    ClientProtocol c;
    Bytes wire;
    c.open(wire);
    Bytes answered;
    const auto events = feed(c, opening, chunk, answered);
    // Only ECHO is refused; everything else answers what we asked.
    EXPECT_EQ(answered, (Bytes{kIac, kDont, 1})) << "chunk " << chunk;
    EXPECT_EQ(c.comPort(), ComPortState::Agreed);
    ASSERT_EQ(events.size(), 2U);
    EXPECT_EQ(events[0].kind, ClientProtocol::Event::Kind::ComPortAgreed);
    EXPECT_EQ(events[1].kind, ClientProtocol::Event::Kind::ModemState);
    EXPECT_EQ(events[1].state, 0);
    EXPECT_TRUE(c.telnet().enabled(telnet::Side::Local, telnet::kBinary));
    EXPECT_TRUE(c.telnet().enabled(telnet::Side::Remote, telnet::kBinary));
  }
}

TEST(Rfc2217Client, AnswersAcceptRefuseAndComeInAnyOrder) {
  ClientProtocol c;
  Bytes wire;
  c.open(wire);
  const std::uint64_t baud = c.send(setBaudRate(115200), wire);
  const std::uint64_t rts = c.send(setControl(control::kRtsOn), wire);
  const std::uint64_t dtr = c.send(setControl(control::kDtrOn), wire);
  const std::uint64_t stop = c.send(setStopSize(2), wire);
  EXPECT_EQ(c.pending().size(), 4U);
  // The server answers DTR first, keeps 1 stop bit, and never answers RTS
  // (what ser2net does when its port has no modem lines).
  Bytes in;
  appendMessage(in, answer(Command::SetControl, {control::kDtrOn}));
  appendMessage(in, answer(Command::SetStopSize, {1}));
  appendMessage(in, answer(Command::SetBaudRate, {0, 1, 0xC2, 0}));
  in.insert(in.end(), {'o', 'k', 0xFF, 0xFF});
  Bytes answered;
  const auto events = feed(c, in, in.size(), answered);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].id, dtr);
  EXPECT_TRUE(events[0].accepted);
  EXPECT_EQ(events[1].id, stop);
  EXPECT_FALSE(events[1].accepted);
  EXPECT_EQ(events[1].message.value, Bytes{1});
  EXPECT_EQ(events[2].id, baud);
  EXPECT_TRUE(events[2].accepted);
  EXPECT_EQ(events[3].kind, ClientProtocol::Event::Kind::Data);
  EXPECT_EQ(events[3].bytes, (Bytes{'o', 'k', 0xFF}));
  ASSERT_EQ(c.pending().size(), 1U);
  EXPECT_TRUE(c.isPending(rts));
  c.abandon(rts);
  EXPECT_TRUE(c.pending().empty());
  EXPECT_EQ(c.counters().refused, 1U);
  EXPECT_EQ(c.counters().abandoned, 1U);
}

TEST(Rfc2217Client, QueriesAcceptAnyValueAndUnaskedAnswersAreUnsolicited) {
  ClientProtocol c;
  Bytes wire;
  const std::uint64_t q = c.send(setBaudRate(0), wire);
  Bytes in;
  appendMessage(in, answer(Command::SetBaudRate, {0, 0, 0x30, 0x39}));
  appendMessage(in, answer(Command::SetParity, {3}));
  Bytes answered;
  const auto events = feed(c, in, 3, answered);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].id, q);
  EXPECT_TRUE(events[0].accepted);
  EXPECT_EQ(baudOf(events[0].message.value), 12345U);
  EXPECT_EQ(events[1].kind, ClientProtocol::Event::Kind::Unsolicited);
  EXPECT_EQ(events[1].message.command, Command::SetParity);
}

TEST(Rfc2217Client, NotificationsFlowControlAndSignature) {
  ClientProtocol c("me");
  Bytes in;
  appendMessage(in, answer(Command::NotifyLineState, {linestate::kFramingError}));
  appendMessage(in, answer(Command::FlowControlSuspend, {}));
  appendMessage(in, answer(Command::FlowControlResume, {}));
  appendMessage(in, answer(Command::Signature, {}));  // the server asks for ours
  appendMessage(in, Message{Command::SetBaudRate, false, {0, 0, 0, 1}});  // a client command
  Bytes answered;
  const auto events = feed(c, in, 2, answered);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, ClientProtocol::Event::Kind::LineState);
  EXPECT_EQ(events[0].state, linestate::kFramingError);
  EXPECT_EQ(events[1].kind, ClientProtocol::Event::Kind::Suspend);
  EXPECT_EQ(events[2].kind, ClientProtocol::Event::Kind::Resume);
  EXPECT_EQ(events[3].kind, ClientProtocol::Event::Kind::Malformed);
  EXPECT_EQ(answered, wireOf(Message{Command::Signature, false, {'m', 'e'}}));
}

TEST(Rfc2217Client, ServerRefusingTheOptionLeavesADataPath) {
  ClientProtocol c;
  Bytes wire;
  c.open(wire);
  Bytes answered;
  const auto events = feed(c, Bytes{kIac, kDont, 44, 'x'}, 1, answered);
  EXPECT_EQ(c.comPort(), ComPortState::Refused);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].kind, ClientProtocol::Event::Kind::ComPortRefused);
  EXPECT_EQ(events[1].bytes, Bytes{'x'});
}

/// Moves bytes between a client and a server until neither has more.
struct Pair {
  ClientProtocol client;
  ServerProtocol server;
  std::vector<ClientProtocol::Event> atClient;
  std::vector<ServerProtocol::Event> atServer;
  void pump(Bytes toServer, Bytes toClient) {
    for (int i = 0; i < 8 && (!toServer.empty() || !toClient.empty()); ++i) {
      Bytes nextToServer, nextToClient;
      server.receive(toServer, atServer, nextToClient);
      client.receive(toClient, atClient, nextToServer);
      toServer.swap(nextToServer);
      toClient.swap(nextToClient);
    }
  }
};

TEST(Rfc2217Pair, ClientAndServerAgreeAndTalk) {
  Pair p;
  Bytes toServer, toClient;
  p.client.open(toServer);
  p.server.open(toClient);
  p.pump(toServer, toClient);
  EXPECT_EQ(p.client.comPort(), ComPortState::Agreed);
  EXPECT_EQ(p.server.comPort(), ComPortState::Agreed);
  toServer.clear();
  const std::uint64_t rts = p.client.send(setControl(control::kRtsOn), toServer);
  p.client.send(setModemStateMask(0xFF), toServer);
  p.client.encodeData(Bytes{0xFF, 13, 0}, toServer);
  p.pump(toServer, {});
  // The server hands over the request and the data; the mask it answers.
  ASSERT_GE(p.atServer.size(), 3U);
  const auto& request = p.atServer[p.atServer.size() - 2];
  EXPECT_EQ(request.kind, ServerProtocol::Event::Kind::Request);
  EXPECT_EQ(request.message, setControl(control::kRtsOn));
  EXPECT_EQ(p.atServer.back().bytes, (Bytes{0xFF, 13, 0}));
  toClient.clear();
  p.server.reply(Command::SetControl, {control::kRtsOn}, toClient);
  p.server.modemState(ModemStatus{true, false, false, false}, toClient);
  p.pump({}, toClient);
  bool rtsAccepted = false;
  std::optional<std::uint8_t> modem;
  for (const auto& e : p.atClient) {
    if (e.kind == ClientProtocol::Event::Kind::Answer && e.id == rts) rtsAccepted = e.accepted;
    if (e.kind == ClientProtocol::Event::Kind::ModemState) modem = e.state;
  }
  EXPECT_TRUE(rtsAccepted);
  EXPECT_EQ(modem, modemstate::kCts | modemstate::kDeltaCts);
  EXPECT_TRUE(p.client.pending().empty());
}

TEST(Rfc2217Server, NotifiesOnlyWhatTheMaskLetsThrough) {
  ServerProtocol s;
  Bytes wire;
  s.open(wire);
  std::vector<ServerProtocol::Event> events;
  Bytes answered;
  s.receive(Bytes{kIac, kWill, 44}, events, answered);
  ASSERT_EQ(s.comPort(), ComPortState::Agreed);
  Bytes mask;
  appendMessage(mask, setModemStateMask(modemstate::kDsr | modemstate::kDeltaDsr));
  appendMessage(mask, setLineStateMask(linestate::kParityError));
  answered.clear();
  s.receive(mask, events, answered);
  EXPECT_EQ(answered, [] {
    Bytes b;
    appendMessage(b,
                  answer(Command::SetModemStateMask, {modemstate::kDsr | modemstate::kDeltaDsr}));
    appendMessage(b, answer(Command::SetLineStateMask, {linestate::kParityError}));
    return b;
  }());
  Bytes out;
  s.modemState(ModemStatus{true, false, false, false}, out);  // CTS: masked out
  EXPECT_TRUE(out.empty());
  s.modemState(ModemStatus{true, true, false, false}, out);  // DSR rises
  EXPECT_EQ(out,
            wireOf(answer(Command::NotifyModemState, {modemstate::kDsr | modemstate::kDeltaDsr})));
  out.clear();
  s.lineState(linestate::kFramingError, out);
  EXPECT_TRUE(out.empty());
  s.lineState(linestate::kParityError | linestate::kFramingError, out);
  EXPECT_EQ(out, wireOf(answer(Command::NotifyLineState, {linestate::kParityError})));
  // The client ending the option is an event.
  events.clear();
  s.receive(Bytes{kIac, kWont, 44}, events, answered);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, ServerProtocol::Event::Kind::ComPortEnded);
}

}  // namespace
}  // namespace director::link::rfc2217
