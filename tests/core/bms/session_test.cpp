// SPDX-License-Identifier: MIT
/// @file
/// @brief Server session ⇄ client session in virtual time (no sockets): handshake, calibration,
///        stream and polled modes, CONFIGURE mid-session, errors, the bounded queue of a client
///        that stops reading (protocol § 7–9).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/bms/client_session.hpp"
#include "core/bms/session.hpp"
#include "core/bms/values.hpp"
#include "core/scheduler.hpp"
#include "tests/core/bms/synthetic.hpp"

namespace director::bms {
namespace {

using namespace std::chrono_literals;

using testing::kMidnight;
using testing::syntheticFrame;
using testing::testInfo;

/// One server session and one client session on a virtual clock, with a
/// 100 Hz model publishing synthetic frames into a hub.
struct Harness {
  explicit Harness(SessionLimits limits = {}, SourceInfo info = testInfo()) : hub(std::move(info)) {
    server = std::make_unique<ServerSession>(sched, hub, limits, 1, [this] { woken = true; });
  }

  void connect(SessionConfig config) {
    client = std::make_unique<ClientSession>(
        config, ClientSession::Handlers{[this](const Welcome& w) { welcome = w; },
                                        [this](const Calibration& c) { calibrations.push_back(c); },
                                        [this](const BodySample& s) { samples.push_back(s); },
                                        [this](const Status& s) { ended = s; }});
    send(client->hello());
  }
  void send(const bytes::Bytes& b) {
    server->onBytes(b);
    pump();
  }
  /// The transport: moves queued output to the client if it is reading.
  void pump() {
    if (!reading || !client || !server) return;
    for (const auto& m : server->takeOutput(sched.now(), 1000)) client->onBytes(m, sched.now());
  }
  void startModel(double hz = 100) {
    model.startHz(sched.now(), hz, [this](std::int64_t, Instant at) {
      hub.publish(syntheticFrame(++sequence, at));
      pump();
    });
  }
  void run(Duration d) {
    sched.runFor(d);
    pump();
  }

  VirtualScheduler sched;
  FrameHub hub;
  std::unique_ptr<ServerSession> server;
  std::unique_ptr<ClientSession> client;
  PeriodicTimer model{sched};
  std::uint64_t sequence = 0;
  bool woken = false;
  bool reading = true;
  std::optional<Welcome> welcome;
  std::vector<Calibration> calibrations;
  std::vector<BodySample> samples;
  std::optional<Status> ended;
};

constexpr body::PartMask kArmsAndTorso = body::kMaskLA | body::kMaskRA | body::kMaskTOR;

TEST(Session, HandshakeGivesWelcomeThenTheCalibrationBlock) {
  Harness h;
  h.connect({kArmsAndTorso, 50'000, Mode::Stream});
  ASSERT_TRUE(h.welcome);
  EXPECT_EQ(h.welcome->version, 1);
  EXPECT_EQ(h.welcome->sessionId, 1U);
  EXPECT_EQ(h.welcome->maxRateMilliHz, SessionLimits{}.maxRateMilliHz);
  EXPECT_EQ(h.welcome->modelRateMilliHz, 100'000U);
  EXPECT_EQ(h.welcome->midnightAt, kMidnight);
  EXPECT_EQ(h.welcome->rig, "test-rig");
  EXPECT_EQ(h.welcome->subject, "subject-1");
  ASSERT_EQ(h.calibrations.size(), 1U);
  const Calibration& c = h.calibrations[0];
  EXPECT_EQ(c.configSequence, 1U);
  EXPECT_EQ(c.config, (SessionConfig{kArmsAndTorso, 50'000, Mode::Stream}));
  EXPECT_EQ(c.limits, calibrationLimits(testInfo().ranges, kArmsAndTorso));
  EXPECT_EQ(c.limits.size(), 28U + 28U + 12U);
  // The thesis's elbow example (3.2.3): flexion 0..138.
  const auto flex =
      indexOf(kArmsAndTorso,
              {body::FieldKind::Angle, static_cast<std::uint8_t>(body::Dof::LeftElbowFlex), 0});
  EXPECT_EQ(c.limits[*flex], (Limit{0, 1380}));
  EXPECT_FALSE(h.ended);
}

TEST(Session, StreamDeliversTheNewestStateAtTheClientsRate) {
  Harness h;
  h.connect({kArmsAndTorso, 50'000, Mode::Stream});
  h.startModel();
  h.run(995ms);
  // 100 updates in [0, 1 s): every other one, sent at the instant it was published.
  ASSERT_EQ(h.samples.size(), 50U);
  for (std::size_t i = 0; i < h.samples.size(); ++i) {
    const BodySample& s = h.samples[i];
    EXPECT_EQ(s.record.frameSequence, 1 + 2 * i);
    EXPECT_EQ(s.record.recordSequence, i + 1);
    EXPECT_EQ(s.record.cause, Cause::Stream);
    EXPECT_EQ(s.record.sentAt, s.record.modelUpdatedAt);  // no scheduling delay
    EXPECT_EQ(s.receivedAt, s.record.modelUpdatedAt);
    EXPECT_EQ(s.record.timestamp, timestampOf(s.record.modelUpdatedAt, kMidnight));
    // The values are the published frame's, quantised.
    std::vector<std::int16_t> expected;
    quantizeFrame(syntheticFrame(s.record.frameSequence, s.record.modelUpdatedAt), kArmsAndTorso,
                  expected);
    EXPECT_EQ(s.record.values, expected);
  }
  EXPECT_EQ(h.client->stats().recordsMissed, 0U);
}

TEST(Session, MasksSelectExactlyTheRequestedParts) {
  for (body::PartMask mask : {body::kMaskLA, body::kMaskLH, body::kMaskRH | body::kMaskEYE,
                              body::kMaskHED, body::kMaskAll}) {
    Harness h;
    h.connect({mask, 100'000, Mode::Stream});
    h.startModel();
    h.run(95ms);
    ASSERT_EQ(h.samples.size(), 10U) << partList(mask);
    for (const auto& s : h.samples) {
      EXPECT_EQ(s.record.mask, mask);
      EXPECT_EQ(s.raw.size(), body::fieldCount(mask));
    }
    EXPECT_EQ(h.calibrations[0].limits.size(), body::fieldCount(mask));
  }
}

TEST(Session, StaleMaskIsTheFramesWithinTheClientsMask) {
  Harness h;
  h.connect({body::kMaskLA | body::kMaskRA, 100'000, Mode::Stream});
  auto frame = syntheticFrame(1, h.sched.now());
  frame.stale = body::kMaskRA | body::kMaskEYE;
  h.hub.publish(frame);
  h.pump();
  ASSERT_EQ(h.samples.size(), 1U);
  EXPECT_EQ(h.samples[0].record.stale, body::kMaskRA);
}

TEST(Session, PolledModeSendsARecordOnlyWhenAsked) {
  Harness h;
  h.connect({body::kMaskEYE, 0, Mode::Polled});
  h.startModel();
  h.run(95ms);
  EXPECT_TRUE(h.samples.empty());
  h.send(ClientSession::poll());
  ASSERT_EQ(h.samples.size(), 1U);
  EXPECT_EQ(h.samples[0].record.cause, Cause::Poll);
  EXPECT_EQ(h.samples[0].record.frameSequence, h.sequence);  // the newest update
  h.send(ClientSession::poll());  // no update in between: the same one again
  ASSERT_EQ(h.samples.size(), 2U);
  EXPECT_EQ(h.samples[1].record.frameSequence, h.sequence);
  EXPECT_EQ(h.samples[1].record.recordSequence, 2U);
  h.run(20ms);
  EXPECT_EQ(h.samples.size(), 2U);
}

TEST(Session, PollsBeforeTheFirstUpdateAreAnsweredByIt) {
  Harness h;
  h.connect({body::kMaskEYE, 0, Mode::Polled});
  h.send(ClientSession::poll());
  h.send(ClientSession::poll());
  EXPECT_TRUE(h.samples.empty());
  h.startModel();
  h.run(5ms);
  ASSERT_EQ(h.samples.size(), 2U);
  EXPECT_EQ(h.samples[0].record.frameSequence, 1U);
  EXPECT_EQ(h.samples[1].record.frameSequence, 1U);
}

TEST(Session, PollInStreamModeIsAnExtraRecord) {
  Harness h;
  h.connect({body::kMaskEYE, 10'000, Mode::Stream});
  h.startModel();
  h.run(55ms);
  ASSERT_EQ(h.samples.size(), 1U);
  h.send(ClientSession::poll());
  ASSERT_EQ(h.samples.size(), 2U);
  EXPECT_EQ(h.samples[1].record.cause, Cause::Poll);
  h.run(50ms);  // the 10 Hz schedule continues undisturbed
  EXPECT_EQ(h.samples.size(), 3U);
}

TEST(Session, ConfigureChangesMaskRateAndModeMidSession) {
  Harness h;
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.startModel();
  h.run(95ms);
  EXPECT_EQ(h.samples.size(), 10U);
  // To the eye and head at 20 Hz.
  h.send(h.client->configure({body::kMaskEYE | body::kMaskHED, 20'000, Mode::Stream}));
  ASSERT_EQ(h.calibrations.size(), 2U);
  EXPECT_EQ(h.calibrations[1].configSequence, 2U);
  EXPECT_EQ(h.calibrations[1].config.mask, body::kMaskEYE | body::kMaskHED);
  EXPECT_EQ(h.calibrations[1].limits.size(), 17U);
  h.run(500ms);
  ASSERT_EQ(h.samples.size(), 20U);
  for (std::size_t i = 10; i < 20; ++i)
    EXPECT_EQ(h.samples[i].record.mask, body::kMaskEYE | body::kMaskHED);
  // To polled: the stream stops.
  h.send(h.client->configure({body::kMaskEYE, 0, Mode::Polled}));
  h.run(500ms);
  EXPECT_EQ(h.samples.size(), 20U);
  h.send(ClientSession::poll());
  EXPECT_EQ(h.samples.size(), 21U);
  // And back to stream at 100 Hz.
  h.send(h.client->configure({body::kMaskEYE, 100'000, Mode::Stream}));
  h.run(100ms);
  EXPECT_EQ(h.samples.size(), 31U);
  EXPECT_FALSE(h.ended);
  EXPECT_EQ(h.server->stats().configurations, 4U);
}

struct BadInput {
  const char* name;
  bytes::Bytes bytes;
  ErrorCode code;
};

std::vector<BadInput> badInputs() {
  auto hello = encode(Hello{1, {body::kMaskLA, 50'000, Mode::Stream}});
  auto badMagic = hello;
  badMagic[4] = 'G';
  auto reserved = hello;
  reserved[1] = 1;
  return {
      {"garbage type", *bytes::fromHex("47 45 54 20"), ErrorCode::UnknownType},
      {"bad magic", badMagic, ErrorCode::BadMagic},
      {"reserved byte", reserved, ErrorCode::Malformed},
      {"short HELLO", *bytes::fromHex("01 00 00 02 42 4D"), ErrorCode::Malformed},
      {"rate above maximum", encode(Hello{1, {body::kMaskLA, 2'000'000, Mode::Stream}}),
       ErrorCode::OutOfRange},
      {"stream at 0 Hz", encode(Hello{1, {body::kMaskLA, 0, Mode::Stream}}), ErrorCode::OutOfRange},
      {"empty mask", encode(Hello{1, {0, 50'000, Mode::Stream}}), ErrorCode::OutOfRange},
      {"mask above TOR", encode(Hello{1, {0x180, 50'000, Mode::Stream}}), ErrorCode::OutOfRange},
      {"version 0", encode(Hello{0, {body::kMaskLA, 50'000, Mode::Stream}}),
       ErrorCode::UnsupportedVersion},
      {"POLL before HELLO", encode(Poll{}), ErrorCode::Unexpected},
      {"CONFIGURE before HELLO", encode(Configure{{body::kMaskLA, 50'000, Mode::Stream}}),
       ErrorCode::Unexpected},
  };
}

TEST(Session, BadInputGetsAnErrorWithAReasonAndCloses) {
  for (const BadInput& bad : badInputs()) {
    Harness h;
    std::vector<ServerMessage> got;
    h.server->onBytes(bad.bytes);
    EXPECT_TRUE(h.server->closing()) << bad.name;
    for (const auto& m : h.server->takeOutput(h.sched.now(), 100)) {
      got.push_back(std::get<ServerMessage>(decodeServerMessage(m)));
    }
    ASSERT_EQ(got.size(), 1U) << bad.name;  // no WELCOME: only the ERROR
    const auto& e = std::get<ErrorMessage>(got[0]);
    EXPECT_EQ(e.code, bad.code) << bad.name << ": " << e.reason;
    EXPECT_FALSE(e.reason.empty());
    EXPECT_EQ(h.server->closeReason()->code, bad.code);
    h.server->onBytes(encode(Poll{}));  // read nothing more
    EXPECT_FALSE(h.server->hasOutput());
  }
}

TEST(Session, ErrorsMidSessionComeAfterTheQueuedRecords) {
  Harness h;
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.startModel();
  h.reading = false;
  h.run(25ms);
  h.send(encode(Configure{{body::kMaskLA, 5'000'000, Mode::Stream}}));  // 5 kHz: out of range
  EXPECT_TRUE(h.server->closing());
  h.reading = true;
  h.pump();
  EXPECT_EQ(h.samples.size(), 3U);
  ASSERT_TRUE(h.ended);
  EXPECT_EQ(h.ended->code(), Errc::Closed);
  EXPECT_NE(h.ended->reason().find("out-of-range"), std::string::npos) << h.ended->reason();
  EXPECT_NE(h.ended->reason().find("5000.000 Hz"), std::string::npos) << h.ended->reason();
  h.run(100ms);  // no more records after the ERROR
  EXPECT_EQ(h.samples.size(), 3U);
}

TEST(Session, ASecondHelloIsUnexpected) {
  Harness h;
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.send(h.client->hello());
  ASSERT_TRUE(h.ended);
  EXPECT_NE(h.ended->reason().find("unexpected"), std::string::npos);
}

TEST(Session, PartsTheSourceCannotSupplyAreRefused) {
  SourceInfo info = testInfo();
  info.available = body::kMaskLA | body::kMaskTOR;
  Harness h({}, info);
  h.connect({body::kMaskLA | body::kMaskRH, 100'000, Mode::Stream});
  ASSERT_TRUE(h.ended);
  EXPECT_NE(h.ended->reason().find("part-unavailable"), std::string::npos) << h.ended->reason();
  EXPECT_NE(h.ended->reason().find("RH"), std::string::npos) << h.ended->reason();
}

TEST(Session, WelcomeSaysWhenModelTimeIsAReplays) {
  SourceInfo info = testInfo();
  info.replayTimeline = true;
  Harness h({}, info);
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  ASSERT_TRUE(h.welcome);
  EXPECT_EQ(h.welcome->flags, kWelcomeReplayTimeline);
}

TEST(Session, ALaterClientVersionIsAnsweredWithOurs) {
  Harness h;
  h.client = std::make_unique<ClientSession>(
      SessionConfig{body::kMaskLA, 100'000, Mode::Stream},
      ClientSession::Handlers{[&](const Welcome& w) { h.welcome = w; }});
  h.send(encode(Hello{9, {body::kMaskLA, 100'000, Mode::Stream}}));
  ASSERT_TRUE(h.welcome);
  EXPECT_EQ(h.welcome->version, 1);
  EXPECT_EQ(h.server->version(), 1);
}

TEST(Session, NoHelloWithinTheTimeoutCloses) {
  SessionLimits limits;
  limits.helloTimeout = 2s;
  Harness h(limits);
  h.sched.runFor(1999ms);
  EXPECT_FALSE(h.server->closing());
  h.sched.runFor(1ms);
  ASSERT_TRUE(h.server->closing());
  EXPECT_EQ(h.server->closeReason()->code, ErrorCode::HandshakeTimeout);
  EXPECT_TRUE(h.woken);
}

TEST(Session, HelloInTimeCancelsTheTimeout) {
  Harness h;
  h.connect({body::kMaskLA, 10'000, Mode::Stream});
  h.run(10s);
  EXPECT_FALSE(h.server->closing());
}

TEST(Session, ASlowClientsQueueIsBoundedAndDropsTheOldest) {
  SessionLimits limits;
  limits.queueRecords = 8;
  Harness h(limits);
  h.connect({body::kMaskAll, 100'000, Mode::Stream});
  h.startModel();
  h.reading = false;
  h.run(995ms);
  EXPECT_EQ(h.server->queuedRecords(), 8U);
  EXPECT_EQ(h.server->stats().recordsMade, 100U);
  EXPECT_EQ(h.server->stats().recordsDropped, 92U);
  // The client reads again: it gets the 8 newest, and sees the gap.
  h.reading = true;
  h.pump();
  ASSERT_EQ(h.samples.size(), 8U);
  EXPECT_EQ(h.samples.front().record.recordSequence, 93U);
  EXPECT_EQ(h.samples.back().record.frameSequence, 100U);
  h.run(100ms);
  EXPECT_EQ(h.samples.size(), 18U);
  EXPECT_EQ(h.client->stats().recordsMissed, 92U);
}

TEST(Session, ConfiguresWithoutReadingAreBounded) {
  SessionLimits limits;
  limits.queueRecords = 4;
  Harness h(limits);
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.reading = false;
  for (int i = 0; i < 20 && !h.server->closing(); ++i) {
    h.send(encode(Configure{{body::kMaskLA, 50'000, Mode::Stream}}));
  }
  ASSERT_TRUE(h.server->closing());
  EXPECT_EQ(h.server->closeReason()->code, ErrorCode::TooManyRequests);
}

TEST(Session, ShuttingDownSendsTheReasonLast) {
  Harness h;
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.startModel();
  h.run(50ms);
  h.server->close(ErrorCode::ShuttingDown, "server stopping (SIGTERM)");
  h.pump();
  ASSERT_TRUE(h.ended);
  EXPECT_EQ(h.ended->reason(),
            "server closed the session (shutting-down): server stopping (SIGTERM)");
  const auto before = h.samples.size();
  h.run(100ms);
  EXPECT_EQ(h.samples.size(), before);
}

TEST(Session, TwoSessionsOnOneSourceAreIndependent) {
  Harness h;
  ServerSession other(h.sched, h.hub, {}, 2, [] {});
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  other.onBytes(*bytes::fromHex("47 45 54 20"));  // garbage: only `other` closes
  EXPECT_TRUE(other.closing());
  h.startModel();
  h.run(95ms);
  EXPECT_EQ(h.samples.size(), 10U);
  EXPECT_FALSE(h.ended);
}

TEST(Session, DestroyingASessionUnsubscribesIt) {
  Harness h;
  h.connect({body::kMaskLA, 100'000, Mode::Stream});
  h.startModel();
  h.run(15ms);
  h.server.reset();
  h.run(100ms);  // publishing to a hub whose listener is gone must be safe
  EXPECT_EQ(h.hub.published(), 12U);
}

// A server's work budget per turn: serve() handles at most that many
// messages and keeps the rest for the next turn, so a client sending
// thousands of POLLs in one read costs one budget per turn.
TEST(Session, ServeHandlesAtMostItsBudgetAndKeepsTheRest) {
  Harness h;
  h.connect({body::kMaskEYE, 0, Mode::Polled});
  h.startModel();
  h.run(20ms);
  bytes::Bytes polls;
  for (int i = 0; i < 50; ++i) {
    const auto one = encode(Poll{});
    polls.insert(polls.end(), one.begin(), one.end());
  }
  const auto before = h.server->stats().messagesIn;
  h.server->feed(polls);
  EXPECT_TRUE(h.server->serve(16));
  EXPECT_EQ(h.server->stats().messagesIn, before + 16);
  EXPECT_TRUE(h.server->serve(16));
  EXPECT_TRUE(h.server->serve(16));
  EXPECT_FALSE(h.server->serve(16));  // the last two, then it needs more
  EXPECT_EQ(h.server->stats().messagesIn, before + 50);
  EXPECT_FALSE(h.server->serve(16));
}

TEST(Session, AdmissionAtHelloRefusesWithServerFullBeforeAnythingIsSent) {
  Harness h;
  h.server->setAdmission([] { return std::optional<std::string>("server full: at most 0"); });
  h.connect({body::kMaskLA, 50'000, Mode::Stream});
  ASSERT_TRUE(h.ended);
  EXPECT_FALSE(h.welcome);
  EXPECT_NE(h.ended->reason().find("server-full"), std::string::npos) << h.ended->reason();
  EXPECT_TRUE(h.server->closing());
}

}  // namespace
}  // namespace director::bms
