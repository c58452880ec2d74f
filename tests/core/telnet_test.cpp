// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 1: the Telnet codec (core/link/telnet.hpp) on the RFCs' own examples, replayed at
///        every chunk size, and RFC 1143's negotiation rules.
#include "core/link/telnet.hpp"

#include <gtest/gtest.h>

namespace director::link::telnet {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Everything an endpoint makes of `input` fed in chunks of `chunk` bytes:
/// its events (consecutive data joined) and what it answered.
struct Decoded {
  Bytes data;
  std::vector<Event> other;
  Bytes answered;
};

Decoded feedInChunks(Endpoint& e, const Bytes& input, std::size_t chunk) {
  Decoded d;
  std::vector<Event> events;
  for (std::size_t i = 0; i < input.size(); i += chunk) {
    const std::size_t n = std::min(chunk, input.size() - i);
    e.receive(std::span<const std::uint8_t>(input.data() + i, n), events, d.answered);
  }
  for (Event& ev : events) {
    if (ev.kind == Event::Kind::Data) {
      d.data.insert(d.data.end(), ev.bytes.begin(), ev.bytes.end());
    } else {
      d.other.push_back(std::move(ev));
    }
  }
  return d;
}

Endpoint::Policy binaryBothWays() {
  Endpoint::Policy p;
  p.local[kBinary] = p.remote[kBinary] = true;
  return p;
}

/// An endpoint with BINARY agreed in both directions.
Endpoint binaryEndpoint() {
  Endpoint e(binaryBothWays());
  Bytes wire;
  std::vector<Event> events;
  const Bytes peerAgrees = {kIac, kWill, kBinary, kIac, kDo, kBinary};
  e.receive(peerAgrees, events, wire);
  return e;
}

TEST(Telnet, DataByte255IsDoubledAndUndoubledAtEveryChunkSize) {
  // RFC 854: "the data byte 255 ... must be doubled" (IAC IAC).
  const Bytes data = {0x01, 0xFF, 0x02, 0xFF, 0xFF, 0x03};
  Bytes wire;
  appendData(wire, data, true);
  EXPECT_EQ(wire, (Bytes{0x01, 0xFF, 0xFF, 0x02, 0xFF, 0xFF, 0xFF, 0xFF, 0x03}));
  for (std::size_t chunk = 1; chunk <= wire.size(); ++chunk) {
    Endpoint e = binaryEndpoint();
    const Decoded d = feedInChunks(e, wire, chunk);
    EXPECT_EQ(d.data, data) << "chunk " << chunk;
    EXPECT_TRUE(d.other.empty());
    EXPECT_EQ(e.counters().protocolErrors, 0U);
  }
}

TEST(Telnet, EveryByteValueSurvivesBothModes) {
  Bytes all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  all.insert(all.end(), {13, 0, 13, 10, 13, 13, 255, 13});  // CR NUL, CR LF, CR CR, IAC, a final CR
  for (const bool binary : {true, false}) {
    Bytes wire;
    appendData(wire, all, binary);
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, wire.size()}) {
      Endpoint e = binary ? binaryEndpoint() : Endpoint(Endpoint::Policy{});
      EXPECT_EQ(feedInChunks(e, wire, chunk).data, all)
          << "binary " << binary << " chunk " << chunk;
    }
  }
}

TEST(Telnet, BareCarriageReturnIsCrNulInTheNvt) {
  // RFC 854: "CR NUL" is a carriage return alone; CR LF is end of line.
  Bytes wire;
  appendData(wire, Bytes{'a', 13, 'b', 13, 10}, false);
  EXPECT_EQ(wire, (Bytes{'a', 13, 0, 'b', 13, 0, 10}));
  Endpoint nvt{Endpoint::Policy{}};
  EXPECT_EQ(feedInChunks(nvt, Bytes{'x', 13, 0, 'y', 13, 10}, 1).data,
            (Bytes{'x', 13, 'y', 13, 10}));
  // In binary mode a NUL after CR is data.
  Endpoint bin = binaryEndpoint();
  EXPECT_EQ(feedInChunks(bin, Bytes{13, 0}, 1).data, (Bytes{13, 0}));
}

TEST(Telnet, SubnegotiationOfRfc1091TerminalTypeSend) {
  // RFC 1091's example: IAC SB TERMINAL-TYPE SEND IAC SE.
  const Bytes wire = {kIac, kSb, 24, 1, kIac, kSe};
  Bytes built;
  appendSubnegotiation(built, 24, Bytes{1});
  EXPECT_EQ(built, wire);
  for (std::size_t chunk = 1; chunk <= wire.size(); ++chunk) {
    Endpoint e{Endpoint::Policy{}};
    const Decoded d = feedInChunks(e, wire, chunk);
    ASSERT_EQ(d.other.size(), 1U);
    EXPECT_EQ(d.other[0].kind, Event::Kind::Subnegotiation);
    EXPECT_EQ(d.other[0].option, 24);
    EXPECT_EQ(d.other[0].bytes, Bytes{1});
  }
}

TEST(Telnet, Byte255InsideASubnegotiationIsDoubled) {
  // RFC 855: parameters containing 255 double it.
  Bytes wire;
  appendSubnegotiation(wire, kComPortOption, Bytes{11, 0xFF});
  EXPECT_EQ(wire, (Bytes{kIac, kSb, 44, 11, 0xFF, 0xFF, kIac, kSe}));
  Endpoint e{Endpoint::Policy{}};
  const Decoded d = feedInChunks(e, wire, 1);
  ASSERT_EQ(d.other.size(), 1U);
  EXPECT_EQ(d.other[0].bytes, (Bytes{11, 0xFF}));
}

TEST(Telnet, EventsKeepStreamOrder) {
  const Bytes wire = {'a', kIac, kNop, 'b', kIac, kSb, 44, 6, 2, kIac, kSe, 'c', kIac, kAyt};
  for (std::size_t chunk = 1; chunk <= wire.size(); ++chunk) {
    Endpoint e{Endpoint::Policy{}};
    std::vector<Event> events;
    Bytes answered;
    for (std::size_t i = 0; i < wire.size(); i += chunk) {
      e.receive(std::span<const std::uint8_t>(wire.data() + i, std::min(chunk, wire.size() - i)),
                events, answered);
    }
    std::string order;
    for (const Event& ev : events) {
      if (ev.kind == Event::Kind::Data) order += std::string(ev.bytes.begin(), ev.bytes.end());
      if (ev.kind == Event::Kind::Command) order += ev.command == kNop ? "<nop>" : "<ayt>";
      if (ev.kind == Event::Kind::Subnegotiation) order += "<sb>";
    }
    EXPECT_EQ(order, "a<nop>b<sb>c<ayt>") << "chunk " << chunk;
  }
}

TEST(Telnet, MalformedInputIsCountedAndTheStreamGoesOn) {
  Endpoint e{Endpoint::Policy{}};
  // IAC SE with no SB; IAC before a non-command byte (kept as data); a
  // subnegotiation cut by IAC NOP (dropped); then clean data.
  const Bytes wire = {kIac, kSe, 'a', kIac, 'b', kIac, kSb, 44, 1, 2, kIac, kNop, 'c'};
  const Decoded d = feedInChunks(e, wire, 1);
  EXPECT_EQ(d.data, (Bytes{'a', 'b', 'c'}));
  ASSERT_EQ(d.other.size(), 1U);
  EXPECT_EQ(d.other[0].command, kNop);
  EXPECT_EQ(e.counters().protocolErrors, 3U);
  EXPECT_EQ(e.counters().subnegotiationsDropped, 1U);
}

TEST(Telnet, OverlongSubnegotiationIsDropped) {
  Endpoint e{Endpoint::Policy{}};
  Bytes wire = {kIac, kSb, 44};
  wire.insert(wire.end(), kMaxSubnegotiation + 10, 'x');
  wire.insert(wire.end(), {kIac, kSe, 'z'});
  const Decoded d = feedInChunks(e, wire, 100);
  EXPECT_TRUE(d.other.empty());
  EXPECT_EQ(d.data, Bytes{'z'});
  EXPECT_EQ(e.counters().subnegotiationsDropped, 1U);
}

TEST(Telnet, RefusesWhatThePolicyDoesNotAllow) {
  Endpoint e{Endpoint::Policy{}};
  const Decoded d = feedInChunks(e, Bytes{kIac, kWill, kEcho, kIac, kDo, 24}, 1);
  EXPECT_EQ(d.answered, (Bytes{kIac, kDont, kEcho, kIac, kWont, 24}));
  EXPECT_FALSE(e.enabled(Side::Remote, kEcho));
  EXPECT_TRUE(d.other.empty());  // nothing changed
}

TEST(Telnet, AgreesOnceAndNeverAnswersAnAcknowledgement) {
  Endpoint e(binaryBothWays());
  Decoded d = feedInChunks(e, Bytes{kIac, kWill, kBinary}, 1);
  EXPECT_EQ(d.answered, (Bytes{kIac, kDo, kBinary}));
  ASSERT_EQ(d.other.size(), 1U);
  EXPECT_EQ(d.other[0].kind, Event::Kind::OptionChanged);
  EXPECT_TRUE(d.other[0].enabled);
  // RFC 1143: a WILL for an option already enabled is not answered.
  d = feedInChunks(e, Bytes{kIac, kWill, kBinary}, 1);
  EXPECT_TRUE(d.answered.empty());
  // WONT disables and is acknowledged once with DONT.
  d = feedInChunks(e, Bytes{kIac, kWont, kBinary}, 1);
  EXPECT_EQ(d.answered, (Bytes{kIac, kDont, kBinary}));
  EXPECT_FALSE(e.enabled(Side::Remote, kBinary));
}

TEST(Telnet, OurRequestAnsweredOrRefused) {
  Endpoint e(binaryBothWays());
  Bytes wire;
  e.request(Side::Local, kBinary, true, wire);
  EXPECT_EQ(wire, (Bytes{kIac, kWill, kBinary}));
  EXPECT_EQ(e.state(Side::Local, kBinary), OptionState::WantYes);
  wire.clear();
  e.request(Side::Local, kBinary, true, wire);  // already asked: nothing more
  EXPECT_TRUE(wire.empty());
  Decoded d = feedInChunks(e, Bytes{kIac, kDo, kBinary}, 1);
  EXPECT_TRUE(d.answered.empty());  // the DO acknowledges our WILL
  EXPECT_TRUE(e.enabled(Side::Local, kBinary));

  e.request(Side::Remote, kBinary, true, wire);
  EXPECT_EQ(wire, (Bytes{kIac, kDo, kBinary}));
  d = feedInChunks(e, Bytes{kIac, kWont, kBinary}, 1);
  EXPECT_TRUE(d.answered.empty());  // a refusal is not answered either
  ASSERT_EQ(d.other.size(), 1U);
  EXPECT_FALSE(d.other[0].enabled);
  EXPECT_EQ(e.state(Side::Remote, kBinary), OptionState::No);
}

TEST(Telnet, QueuedOppositeRequestFollowsTheAnswer) {
  // RFC 1143 §7: asking to disable while an enable is on its way queues
  // the disable; the peer's agreement to the enable then sends it.
  Endpoint e(binaryBothWays());
  Bytes wire;
  e.request(Side::Local, kBinary, true, wire);
  e.request(Side::Local, kBinary, false, wire);
  EXPECT_EQ(wire, (Bytes{kIac, kWill, kBinary}));
  const Decoded d = feedInChunks(e, Bytes{kIac, kDo, kBinary}, 1);
  EXPECT_EQ(d.answered, (Bytes{kIac, kWont, kBinary}));
  EXPECT_EQ(e.state(Side::Local, kBinary), OptionState::WantNo);
  feedInChunks(e, Bytes{kIac, kDont, kBinary}, 1);
  EXPECT_EQ(e.state(Side::Local, kBinary), OptionState::No);
}

TEST(Telnet, TwoEndpointsAskingAtOnceSettleWithoutLooping) {
  // Both sides ask for BINARY both ways at the same instant; the messages
  // cross. RFC 1143's point: it ends, with both agreeing.
  Endpoint a(binaryBothWays());
  Endpoint b(binaryBothWays());
  Bytes toB, toA;
  a.request(Side::Local, kBinary, true, toB);
  a.request(Side::Remote, kBinary, true, toB);
  b.request(Side::Local, kBinary, true, toA);
  b.request(Side::Remote, kBinary, true, toA);
  int rounds = 0;
  std::vector<Event> ignored;
  while ((!toA.empty() || !toB.empty()) && rounds < 10) {
    Bytes nextToA, nextToB;
    a.receive(toA, ignored, nextToB);
    b.receive(toB, ignored, nextToA);
    toA.swap(nextToA);
    toB.swap(nextToB);
    ++rounds;
  }
  EXPECT_LE(rounds, 2);
  for (Endpoint* e : {&a, &b}) {
    EXPECT_TRUE(e->enabled(Side::Local, kBinary));
    EXPECT_TRUE(e->enabled(Side::Remote, kBinary));
  }
}

}  // namespace
}  // namespace director::link::telnet
