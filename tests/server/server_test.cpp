// SPDX-License-Identifier: MIT
/// @file
/// @brief The Body Model Server and its clients in one process over loopback TCP, in real time:
///        stream and polled, masks, rate changes mid-session, many clients, malformed requests, a
///        client that stops reading, clients that come and go while the server keeps serving the
///        others.
#include <gtest/gtest.h>
#include <malloc.h>

#include <map>
#include <memory>

#include "core/bms/values.hpp"
#include "server/bms_client.hpp"
#include "server/bms_server.hpp"
#include "server/playback.hpp"
#include "server/recorder.hpp"
#include "tests/core/bms/synthetic.hpp"
#include "tests/support/bms_abuse.hpp"
#include "tests/support/temp_file.hpp"

namespace director::server {
namespace {

using namespace std::chrono_literals;
using bms::testing::expectedValues;
using bms::testing::syntheticFrame;
using bms::testing::testInfo;
namespace ip = boost::asio::ip;

/// A server on a free loopback port, fed by a synthetic model.
struct Live {
  explicit Live(ServerConfig config = {}) : hub(testInfo()) {
    config.port = 0;
    server = std::make_unique<BodyModelServer>(runner, hub, config);
    const Status s = server->start();
    EXPECT_TRUE(s) << s.toString();
  }
  void startModel(double hz = 100) {
    // Model instants are the scheduled ticks, so the stream rule is exact.
    model.startHz(runner.now(), hz, [this](std::int64_t, Instant at) {
      hub.publish(syntheticFrame(++sequence, at));
    });
  }
  [[nodiscard]] std::string endpoint() const {
    return "127.0.0.1:" + std::to_string(server->port());
  }
  bool waitFor(const std::function<bool()>& done, Duration timeout = 5s) {
    return runner.runUntil(done, timeout);
  }

  io::RealtimeRunner runner;
  bms::FrameHub hub;
  std::unique_ptr<BodyModelServer> server;
  PeriodicTimer model{runner};
  std::uint64_t sequence = 0;
};

/// A library client that keeps everything it receives.
struct Recorded {
  Recorded(Live& live, bms::SessionConfig config)
      : Recorded(live.runner, options(live.endpoint(), config)) {}
  Recorded(io::RealtimeRunner& runner, const ClientOptions& options,
           SessionRecorder* recorder = nullptr) {
    Status status;
    BodyModelClient::Handlers handlers{
        [this](const bms::Welcome& w) { welcome = w; },
        [this](const bms::Calibration& c) { calibrations.push_back(c); },
        [this](const bms::BodySample& s) { samples.push_back(s); },
        [this](const Status& s) { ended = s; }};
    client = BodyModelClient::open(runner, options, recorder ? recorder->wrap(handlers) : handlers,
                                   status);
    EXPECT_TRUE(status) << status.toString();
  }
  static ClientOptions options(const std::string& endpoint, bms::SessionConfig config) {
    ClientOptions o;
    o.connect = endpoint;
    o.config = config;
    return o;
  }
  std::unique_ptr<BodyModelClient> client;
  std::optional<bms::Welcome> welcome;
  std::vector<bms::Calibration> calibrations;
  std::vector<bms::BodySample> samples;
  std::optional<Status> ended;
};

/// A hand-driven socket: sends whatever bytes a test likes, reads (or not).
struct RawClient {
  RawClient(Live& live, int receiveBuffer = 0) : socket(live.runner.context()) {
    socket.open(ip::tcp::v4());
    if (receiveBuffer > 0)
      socket.set_option(boost::asio::socket_base::receive_buffer_size(receiveBuffer));
    socket.connect({ip::make_address("127.0.0.1"), live.server->port()});
  }
  void send(const bytes::Bytes& b) { boost::asio::write(socket, boost::asio::buffer(b)); }
  void startReading() {
    socket.async_read_some(boost::asio::buffer(buffer),
                           [this](const boost::system::error_code& e, std::size_t n) {
                             if (e) {
                               closed = true;
                               return;
                             }
                             decoder.feed(bytes::ByteSpan(buffer.data(), n));
                             bms::ServerMessage m;
                             while (decoder.next(m) == bms::ClientSideDecoder::Step::Message)
                               messages.push_back(m);
                             startReading();
                           });
  }
  template <typename T>
  [[nodiscard]] std::vector<T> all() const {
    std::vector<T> out;
    for (const auto& m : messages) {
      if (const auto* x = std::get_if<T>(&m)) out.push_back(*x);
    }
    return out;
  }
  ip::tcp::socket socket;
  std::array<std::uint8_t, 4096> buffer{};
  bms::ClientSideDecoder decoder;
  std::vector<bms::ServerMessage> messages;
  bool closed = false;
};

constexpr body::PartMask kArmsAndTorso = body::kMaskLA | body::kMaskRA | body::kMaskTOR;

TEST(Server, BindsToLoopbackAndRefusesANonAddressOrARemoteOneUnlessAllowed) {
  Live live;
  EXPECT_EQ(live.server->endpoint().rfind("127.0.0.1:", 0), 0U) << live.server->endpoint();
  bms::FrameHub hub;
  const auto startOn = [&](const std::string& address, bool allowRemote) {
    ServerConfig config;
    config.address = address;
    config.port = 0;
    config.allowRemote = allowRemote;
    auto server = std::make_unique<BodyModelServer>(live.runner, hub, config);
    return std::make_pair(server->start(), std::move(server));
  };
  EXPECT_EQ(startOn("localhost-ish", false).first.code(), Errc::InvalidArgument);
  const auto [local, localServer] = startOn("localhost", false);
  EXPECT_TRUE(local) << local.toString();
  EXPECT_EQ(localServer->endpoint().rfind("127.0.0.1:", 0), 0U) << localServer->endpoint();
  const auto [remote, unused] = startOn("0.0.0.0", false);
  EXPECT_EQ(remote.code(), Errc::InvalidArgument);
  EXPECT_NE(remote.reason().find("--allow-remote"), std::string::npos) << remote.reason();
  EXPECT_TRUE(startOn("0.0.0.0", true).first);
}

TEST(Server, StreamClientGetsTimestampedRecordsAtItsRate) {
  Live live;
  Recorded c(live, {kArmsAndTorso, 50'000, bms::Mode::Stream});
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] { return c.samples.size() >= 25; }));
  ASSERT_TRUE(c.welcome);
  EXPECT_EQ(c.welcome->rig, "test-rig");
  ASSERT_EQ(c.calibrations.size(), 1U);
  EXPECT_EQ(c.calibrations[0].limits, bms::calibrationLimits(testInfo().ranges, kArmsAndTorso));
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    const auto& s = c.samples[i];
    EXPECT_EQ(s.record.mask, kArmsAndTorso);
    EXPECT_EQ(s.record.values, expectedValues(s.record.frameSequence, kArmsAndTorso));
    EXPECT_EQ(s.record.timestamp,
              bms::timestampOf(s.record.modelUpdatedAt, bms::testing::kMidnight));
    // One clock: model updated <= sent <= received, so latency is measurable.
    EXPECT_LE(s.record.modelUpdatedAt, s.record.sentAt);
    EXPECT_LE(s.record.sentAt, s.receivedAt);
    EXPECT_LT(s.receivedAt - s.record.modelUpdatedAt, 1s);  // sanity, not a performance check
    if (i > 0) {
      EXPECT_EQ(s.record.frameSequence - c.samples[i - 1].record.frameSequence, 2U);
    }
  }
  EXPECT_EQ(c.client->session().stats().recordsMissed, 0U);
  EXPECT_FALSE(c.ended);
}

TEST(Server, PolledClientGetsARecordPerPoll) {
  Live live;
  Recorded c(live, {body::kMaskEYE | body::kMaskHED, 0, bms::Mode::Polled});
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] { return !c.calibrations.empty() && live.sequence >= 5; }));
  EXPECT_TRUE(c.samples.empty());
  for (std::size_t i = 1; i <= 10; ++i) {
    c.client->poll();
    ASSERT_TRUE(live.waitFor([&] { return c.samples.size() == i; }));
    EXPECT_EQ(c.samples.back().record.cause, bms::Cause::Poll);
    EXPECT_EQ(c.samples.back().record.mask, body::kMaskEYE | body::kMaskHED);
    EXPECT_EQ(c.samples.back().record.values, expectedValues(c.samples.back().record.frameSequence,
                                                             body::kMaskEYE | body::kMaskHED));
  }
  // No poll, no record.
  const std::uint64_t until = live.sequence + 5;
  ASSERT_TRUE(live.waitFor([&] { return live.sequence >= until; }));
  EXPECT_EQ(c.samples.size(), 10U);
}

TEST(Server, RateMaskAndModeChangeMidSession) {
  Live live;
  Recorded c(live, {body::kMaskLA, 100'000, bms::Mode::Stream});
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] { return c.samples.size() >= 10; }));
  c.client->reconfigure({body::kMaskRH | body::kMaskTOR, 20'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] {
    return c.calibrations.size() == 2 && !c.samples.empty() &&
           c.samples.back().record.mask != body::kMaskLA && c.samples.size() >= 20;
  }));
  EXPECT_EQ(c.calibrations[1].configSequence, 2U);
  EXPECT_EQ(c.calibrations[1].limits.size(), 24U + 12U);
  // After the change: the new mask, every fifth update (100 Hz model, 20 Hz client).
  std::vector<std::uint32_t> after;
  for (const auto& s : c.samples) {
    if (s.record.mask == (body::kMaskRH | body::kMaskTOR)) after.push_back(s.record.frameSequence);
  }
  ASSERT_GE(after.size(), 3U);
  for (std::size_t i = 1; i < after.size(); ++i) EXPECT_EQ(after[i] - after[i - 1], 5U);
  // To polled: the stream stops.
  c.client->reconfigure({body::kMaskEYE, 0, bms::Mode::Polled});
  ASSERT_TRUE(live.waitFor([&] { return c.calibrations.size() == 3; }));
  const std::size_t count = c.samples.size();
  const std::uint64_t until = live.sequence + 10;
  ASSERT_TRUE(live.waitFor([&] { return live.sequence >= until; }));
  EXPECT_EQ(c.samples.size(), count);
  c.client->poll();
  ASSERT_TRUE(live.waitFor([&] { return c.samples.size() == count + 1; }));
  EXPECT_EQ(c.samples.back().record.mask, body::kMaskEYE);
  EXPECT_FALSE(c.ended);
}

TEST(Server, ManyClientsEachWithTheirOwnMaskRateAndMode) {
  Live live;
  struct Want {
    body::PartMask mask;
    std::uint32_t rateMilliHz;
    std::uint32_t step;  ///< frame sequence step at that rate
  };
  const std::vector<Want> wants = {{body::kMaskLA, 100'000, 1},
                                   {body::kMaskLH, 50'000, 2},
                                   {body::kMaskRA | body::kMaskRH, 25'000, 4},
                                   {body::kMaskEYE, 20'000, 5},
                                   {body::kMaskAll, 10'000, 10}};
  std::vector<std::unique_ptr<Recorded>> clients;
  for (int copy = 0; copy < 4; ++copy) {
    for (const Want& w : wants)
      clients.push_back(std::make_unique<Recorded>(
          live, bms::SessionConfig{w.mask, w.rateMilliHz, bms::Mode::Stream}));
  }
  ASSERT_TRUE(live.waitFor([&] { return live.server->stats().clients == clients.size(); }));
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] {
    for (const auto& c : clients) {
      if (c->samples.size() < 5) return false;
    }
    return true;
  }));
  for (std::size_t i = 0; i < clients.size(); ++i) {
    const Want& w = wants[i % wants.size()];
    const auto& samples = clients[i]->samples;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      EXPECT_EQ(samples[k].record.mask, w.mask);
      EXPECT_EQ(samples[k].record.values, expectedValues(samples[k].record.frameSequence, w.mask));
      if (k > 0) {
        EXPECT_EQ(samples[k].record.frameSequence - samples[k - 1].record.frameSequence, w.step)
            << i;
      }
    }
    EXPECT_FALSE(clients[i]->ended);
  }
}

TEST(Server, MalformedRequestsGetAReasonAndOnlyTheirConnectionCloses) {
  Live live;
  Recorded steady(live, {body::kMaskLA, 100'000, bms::Mode::Stream});
  live.startModel();
  const std::vector<std::pair<bytes::Bytes, bms::ErrorCode>> bad = {
      {*bytes::fromHex("47 45 54 20 2F 20 48 54 54 50"),
       bms::ErrorCode::UnknownType},  // "GET / HTTP"
      {bms::encode(bms::Hello{1, {body::kMaskLA, 5'000'000, bms::Mode::Stream}}),
       bms::ErrorCode::OutOfRange},
      {bms::encode(bms::Poll{}), bms::ErrorCode::Unexpected},
      {*bytes::fromHex("01 00 00 14 58 58 58 58 01 00 00 00 00 00 00 01 00 00 C3 50 00 00 00 00"),
       bms::ErrorCode::BadMagic},
  };
  for (const auto& [data, code] : bad) {
    RawClient raw(live);
    raw.startReading();
    raw.send(data);
    ASSERT_TRUE(live.waitFor([&] { return raw.closed; })) << "the server did not close";
    const auto errors = raw.all<bms::ErrorMessage>();
    ASSERT_EQ(errors.size(), 1U);
    EXPECT_EQ(errors[0].code, code) << errors[0].reason;
    EXPECT_FALSE(errors[0].reason.empty());
    EXPECT_EQ(raw.messages.size(), 1U);  // only the ERROR
  }
  const std::size_t before = steady.samples.size();
  ASSERT_TRUE(live.waitFor([&] { return steady.samples.size() >= before + 10; }));
  EXPECT_FALSE(steady.ended);
  EXPECT_EQ(steady.client->session().stats().recordsMissed, 0U);
}

TEST(Server, ASilentConnectionIsClosedAfterTheHandshakeTimeout) {
  ServerConfig config;
  config.session.helloTimeout = 200ms;
  Live live(config);
  RawClient raw(live);
  raw.startReading();
  ASSERT_TRUE(live.waitFor([&] { return raw.closed; }));
  const auto errors = raw.all<bms::ErrorMessage>();
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].code, bms::ErrorCode::HandshakeTimeout);
}

TEST(Server, TheClientBeyondTheLimitIsToldTheServerIsFull) {
  ServerConfig config;
  config.maxClients = 2;
  Live live(config);
  Recorded a(live, {body::kMaskLA, 10'000, bms::Mode::Stream});
  Recorded b(live, {body::kMaskLA, 10'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] { return a.welcome && b.welcome; }));
  Recorded c(live, {body::kMaskLA, 10'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] { return c.ended.has_value(); }));
  EXPECT_NE(c.ended->reason().find("server-full"), std::string::npos) << c.ended->reason();
  EXPECT_EQ(live.server->stats().refusedFull, 1U);
  // A place frees up: the next client is served.
  a.client->close();
  ASSERT_TRUE(live.waitFor([&] { return live.server->stats().clients == 1; }));
  Recorded d(live, {body::kMaskLA, 10'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] { return d.welcome.has_value(); }));
}

TEST(Server, AClientThatStopsReadingGetsABoundedQueueAndCountedDrops) {
  ServerConfig config;
  config.sendBufferBytes = 4096;
  config.session.queueRecords = 8;
  Live live(config);
  Recorded steady(live, {body::kMaskEYE, 1'000'000, bms::Mode::Stream});
  RawClient slow(live, 4096);
  slow.send(bms::encode(bms::Hello{1, {body::kMaskAll, 1'000'000, bms::Mode::Stream}}));
  live.startModel(1000);  // 1 kHz of 302-byte records fills the socket buffers fast
  ASSERT_TRUE(live.waitFor([&] { return live.server->stats().recordsDropped >= 200; }, 20s));
  std::uint32_t slowId = 0;
  for (const auto& info : live.server->clients()) {
    if (info.config.mask == body::kMaskAll) {
      slowId = info.id;
      EXPECT_LE(info.queuedRecords, 8U);  // bounded, however long it does not read
      EXPECT_GT(info.stats.recordsDropped, 0U);
    }
  }
  ASSERT_NE(slowId, 0U);
  // Meanwhile the reading client missed nothing.
  EXPECT_EQ(steady.client->session().stats().recordsMissed, 0U);
  EXPECT_GT(steady.samples.size(), 100U);
  EXPECT_FALSE(steady.ended);

  // Stop the model; the slow client reads everything that is left. The gaps
  // it sees in the record sequence are exactly the records the server dropped.
  live.model.stop();
  slow.startReading();
  auto slowInfo = [&] {
    for (const auto& info : live.server->clients()) {
      if (info.id == slowId) return info;
    }
    return ClientInfo{};
  };
  ASSERT_TRUE(live.waitFor([&] {
    const auto data = slow.all<bms::DataRecord>();
    return !data.empty() && data.back().recordSequence == slowInfo().stats.recordsMade;
  }));
  const auto data = slow.all<bms::DataRecord>();
  std::uint64_t gaps = data.front().recordSequence - 1;
  for (std::size_t i = 1; i < data.size(); ++i)
    gaps += data[i].recordSequence - data[i - 1].recordSequence - 1;
  EXPECT_EQ(gaps, slowInfo().stats.recordsDropped);
  for (const auto& d : data) EXPECT_EQ(d.values, expectedValues(d.frameSequence, body::kMaskAll));
}

TEST(Server, ClientsComeAndGoWhileTheServerKeepsServingWithBoundedMemory) {
  Live live;
  Recorded steady(live, {body::kMaskLA, 100'000, bms::Mode::Stream});
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] { return steady.samples.size() >= 3; }));
  const auto heapInUse = [] { return mallinfo2().uordblks; };
  std::size_t heapAfterWarmUp = 0;
  constexpr int kRounds = 200;
  for (int round = 0; round < kRounds; ++round) {
    if (round % 10 == 9) {
      // An abrupt one: half a HELLO, then gone.
      RawClient raw(live);
      raw.send(*bytes::fromHex("01 00 00 14 42 4D"));
      raw.socket.close();
    } else {
      Recorded c(live, {body::kMaskTOR | body::kMaskHED, 50'000, bms::Mode::Stream});
      ASSERT_TRUE(live.waitFor([&] { return !c.calibrations.empty(); })) << "round " << round;
      c.client->close();
    }
    if (round == 49) {
      ASSERT_TRUE(live.waitFor([&] { return live.server->stats().clients == 1; }));
      heapAfterWarmUp = heapInUse();
    }
  }
  ASSERT_TRUE(live.waitFor(
      [&] { return live.server->stats().clients == 1 && live.server->stats().closed == kRounds; }));
  EXPECT_EQ(live.server->clients().size(), 1U);
  // The steady client never noticed.
  EXPECT_EQ(steady.client->session().stats().recordsMissed, 0U);
  EXPECT_FALSE(steady.ended);
  for (std::size_t i = 1; i < steady.samples.size(); ++i) {
    EXPECT_EQ(steady.samples[i].record.frameSequence,
              steady.samples[i - 1].record.frameSequence + 1);
  }
  // 150 more connections did not grow the heap (mallinfo2 is 0 under ASan).
  if (heapAfterWarmUp > 0) {
    EXPECT_LT(heapInUse(), heapAfterWarmUp + 256 * 1024);
  }
}

// Sockets that connect and never say HELLO (a port scanner, a stuck
// client) fill only the handshake budget, oldest out first: a real client
// that says HELLO at once is always served.
TEST(Server, SilentSocketsCannotKeepARealClientOut) {
  ServerConfig config;
  config.maxClients = 4;
  config.maxHandshaking = 4;
  Live live(config);
  std::vector<std::unique_ptr<RawClient>> silent;
  for (int i = 0; i < 40; ++i) {
    silent.push_back(std::make_unique<RawClient>(live));
    silent.back()->startReading();
  }
  ASSERT_TRUE(live.waitFor([&] { return live.server->stats().evicted >= 36; }));
  Recorded real(live, {body::kMaskLA, 10'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] { return real.welcome.has_value() || real.ended.has_value(); }, 2s));
  EXPECT_TRUE(real.welcome) << (real.ended ? real.ended->reason() : "");
  EXPECT_LE(live.server->stats().handshaking, 4U);
  ASSERT_TRUE(live.waitFor([&] { return silent.front()->closed; }));
  const auto errors = silent.front()->all<bms::ErrorMessage>();
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].code, bms::ErrorCode::HandshakeTimeout);
  EXPECT_NE(errors[0].reason.find("to make room"), std::string::npos) << errors[0].reason;
  // Past HELLO the client limit still holds: five sessions for four places.
  std::vector<std::unique_ptr<Recorded>> more;
  for (int i = 0; i < 4; ++i)
    more.push_back(std::make_unique<Recorded>(
        live, bms::SessionConfig{body::kMaskLA, 10'000, bms::Mode::Stream}));
  ASSERT_TRUE(live.waitFor([&] {
    int settled = 0;
    for (const auto& c : more) settled += (c->welcome || c->ended) ? 1 : 0;
    return settled == 4;
  }));
  int full = 0;
  for (const auto& c : more) {
    if (c->ended && c->ended->reason().find("server-full") != std::string::npos) ++full;
  }
  EXPECT_EQ(full, 1);
}

// A reader that pauses for seconds is not handed the backlog of those
// seconds when it resumes: the server keeps little in the kernel (SO_SNDBUF),
// drops the oldest records beyond its queue, and the client sees gaps,
// then records of now.
TEST(Server, AReaderThatResumesGetsFreshRecordsAfterCountedGaps) {
  Live live;
  RawClient slow(live, 16 * 1024);
  slow.send(bms::encode(bms::Hello{1, {body::kMaskAll, 100'000, bms::Mode::Stream}}));
  live.startModel(100);
  ASSERT_TRUE(live.waitFor([&] { return live.sequence >= 500; }, 20s));  // 5 s unread
  std::vector<std::pair<bms::DataRecord, Instant>> got;                  ///< with when it was read
  slow.startReading();
  ASSERT_TRUE(live.waitFor(
      [&] {
        const auto data = slow.all<bms::DataRecord>();
        if (data.size() > got.size()) {
          for (std::size_t i = got.size(); i < data.size(); ++i)
            got.emplace_back(data[i], live.runner.now());
        }
        return !got.empty() && got.back().second - got.back().first.modelUpdatedAt < 50ms;
      },
      10s));
  // What the kernel held when the client stopped reading comes first (those
  // bytes cannot be taken back): about (32 KiB + 32 KiB) / 302 B records.
  // Then one gap, the records the queue dropped, and then the queue's 32
  // newest records, less than half a second old.
  std::size_t gapAt = 0;
  std::uint64_t gaps = got.front().first.recordSequence - 1;
  for (std::size_t i = 1; i < got.size(); ++i) {
    const std::uint64_t gap = got[i].first.recordSequence - got[i - 1].first.recordSequence - 1;
    if (gap > 0 && gapAt == 0) gapAt = i;
    gaps += gap;
  }
  ASSERT_GT(gapAt, 0U) << "no record was dropped";
  EXPECT_LT(gapAt, 250U) << "records the kernel held";
  const Duration afterGap = got[gapAt].second - got[gapAt].first.modelUpdatedAt;
  EXPECT_LT(afterGap, 1s) << "the first record after the gap was " << toSeconds(afterGap)
                          << " s old";
  EXPECT_LT(got.size() - gapAt, 100U);
  EXPECT_GT(gaps, 200U);  // the 5 s it did not read, less what it was given
  std::printf("resumed reader: %zu records the kernel held, then a gap of %llu, then fresh\n",
              gapAt, static_cast<unsigned long long>(gaps));
}

// Eight clients flooding POLLs (four read the answers, four never read) and
// a hundred that connect and drop do not starve the model's timer or a
// steady 100 Hz stream client: every connection gets a budget per turn.
TEST(Server, FloodsAndChurnDoNotStarveTheModelOrAStreamClient) {
  Live live;
  Recorded steady(live, {body::kMaskAll, 100'000, bms::Mode::Stream});
  ASSERT_TRUE(live.waitFor([&] { return steady.welcome.has_value(); }));
  live.startModel(100);
  testing::Abuse abuse(live.server->port());
  for (int i = 0; i < 8; ++i) abuse.flood(i % 2 == 0);
  abuse.churn(33);
  const Instant start = live.runner.now();
  const std::uint64_t firstSequence = live.sequence;
  live.runner.runUntil([] { return false; }, 3s);
  const Duration elapsed = live.runner.now() - start;
  abuse.stop();
  const double expected = toSeconds(elapsed) * 100;
  // The model's 100 Hz timer kept its rate...
  EXPECT_GE(static_cast<double>(live.sequence - firstSequence), 0.95 * expected);
  // ...and so did the stream client, with no record dropped and no backlog.
  std::vector<Duration> latency;
  for (const auto& s : steady.samples) {
    if (s.record.modelUpdatedAt >= start) latency.push_back(s.receivedAt - s.record.modelUpdatedAt);
  }
  EXPECT_GE(static_cast<double>(latency.size()), 0.95 * expected) << "of " << expected;
  EXPECT_EQ(steady.client->session().stats().recordsMissed, 0U);
  std::sort(latency.begin(), latency.end());
  ASSERT_FALSE(latency.empty());
  EXPECT_LT(latency[latency.size() * 99 / 100], 50ms);
  EXPECT_FALSE(steady.ended);
  EXPECT_GT(abuse.counts.pollsSent.load(), 10'000U);
  EXPECT_GE(abuse.counts.connections.load(), 80U);
}

// `director play --speed max` paces itself by drained(): a client that does
// not read is a slow reader after slowReaderAfter and no longer holds the
// others back; it gets the newest records when it reads.
TEST(Server, AsFastAsPossibleIsNotHeldBackByAClientThatDoesNotRead) {
  const auto path = testing::tempFile("server", "max.bodydata");
  {
    Status status;
    auto writer =
        RecordingWriter::create(path, {{"rig", "thesis"}, {"model-rate-mhz", "100000"}}, status);
    ASSERT_TRUE(writer) << status.toString();
    bms::Calibration c;
    c.config = {body::kMaskAll, 100'000, bms::Mode::Stream};
    c.limits = bms::calibrationLimits(testInfo().ranges, body::kMaskAll);
    ASSERT_TRUE(writer->append(Instant{}, bms::encode(c)));
    for (std::uint32_t n = 1; n <= 3000; ++n) {
      const auto frame = syntheticFrame(n, Instant{std::chrono::milliseconds(10 * n)});
      bms::DataRecord d;
      d.frameSequence = n;
      d.recordSequence = n;
      d.mask = body::kMaskAll;
      d.modelUpdatedAt = frame.updatedAt;
      bms::quantizeFrame(frame, body::kMaskAll, d.values);
      ASSERT_TRUE(writer->append(frame.updatedAt, bms::encode(d)));
    }
    ASSERT_TRUE(writer->close());
  }
  io::RealtimeRunner runner;
  Status status;
  auto playback = PlaybackSource::open(runner, path, {0.0, false}, status);
  ASSERT_TRUE(playback) << status.toString();
  ServerConfig config;
  config.port = 0;
  BodyModelServer server(runner, *playback, config);
  ASSERT_TRUE(server.start());
  playback->setReady([&] { return server.drained(); });  // as cmd_play.cpp
  server.setDrainedHandler([&] { playback->resume(); });
  bool over = false;
  playback->setEndHandler([&](const std::optional<std::string>&) { over = true; });

  ip::tcp::socket idle(runner.context());
  idle.open(ip::tcp::v4());
  idle.set_option(boost::asio::socket_base::receive_buffer_size(4096));
  idle.connect({ip::make_address("127.0.0.1"), server.port()});
  boost::asio::write(idle, boost::asio::buffer(bms::encode(
                               bms::Hello{1, {body::kMaskAll, 1'000'000, bms::Mode::Stream}})));
  Recorded reader(runner, Recorded::options("127.0.0.1:" + std::to_string(server.port()),
                                            {body::kMaskAll, 1'000'000, bms::Mode::Stream}));
  ASSERT_TRUE(runner.runUntil([&] { return server.stats().clients == 2 && reader.welcome; }, 5s));
  const Instant start = runner.now();
  playback->start();
  ASSERT_TRUE(runner.runUntil([&] { return over; }, 30s))
      << "played " << playback->published() << " of 3000";
  EXPECT_EQ(playback->published(), 3000U);
  ASSERT_TRUE(runner.runUntil([&] { return reader.samples.size() == 3000; }, 5s));
  EXPECT_EQ(reader.client->session().stats().recordsMissed, 0U);
  EXPECT_LT(runner.now() - start, 20s);
  const auto info = server.clients();
  std::uint64_t dropped = 0;
  for (const auto& c : info) dropped += c.stats.recordsDropped;
  EXPECT_GT(dropped, 2000U);  // the idle one's, oldest first
}

// `director client` and every library user: a server that accepts and
// never answers, or goes quiet, ends the session with a reason.
TEST(Server, AClientGivesUpOnAServerThatNeverWelcomesOrGoesQuiet) {
  io::RealtimeRunner runner;
  ip::tcp::acceptor mute(runner.context(), {ip::make_address("127.0.0.1"), 0});
  std::vector<ip::tcp::socket> accepted;
  std::function<void()> acceptMore = [&] {
    mute.async_accept([&](const boost::system::error_code& e, ip::tcp::socket s) {
      if (e) return;
      accepted.push_back(std::move(s));  // never read, never written
      acceptMore();
    });
  };
  acceptMore();
  ClientOptions options;
  options.connect = "127.0.0.1:" + std::to_string(mute.local_endpoint().port());
  options.handshakeTimeout = 300ms;
  std::optional<Status> ended;
  Status status;
  auto client = BodyModelClient::open(runner, options,
                                      {{}, {}, {}, [&](const Status& s) { ended = s; }}, status);
  ASSERT_TRUE(status);
  const Instant start = runner.now();
  ASSERT_TRUE(runner.runUntil([&] { return ended.has_value(); }, 5s));
  EXPECT_EQ(ended->code(), Errc::Timeout);
  EXPECT_NE(ended->reason().find("no WELCOME"), std::string::npos) << ended->reason();
  EXPECT_LT(runner.now() - start, 2s);

  // A real server whose model never publishes: WELCOME and CALIBRATION,
  // then nothing.
  Live live;
  ClientOptions quiet =
      Recorded::options(live.endpoint(), {body::kMaskLA, 50'000, bms::Mode::Stream});
  quiet.idleTimeout = 300ms;
  Recorded c(live.runner, quiet);
  ASSERT_TRUE(live.waitFor([&] { return c.ended.has_value(); }));
  EXPECT_TRUE(c.welcome);
  EXPECT_EQ(c.ended->code(), Errc::Timeout);
  EXPECT_NE(c.ended->reason().find("nothing from"), std::string::npos) << c.ended->reason();
}

TEST(Server, ShutdownTellsEveryClientWhy) {
  Live live;
  Recorded a(live, {body::kMaskLA, 50'000, bms::Mode::Stream});
  Recorded b(live, {body::kMaskEYE, 0, bms::Mode::Polled});
  live.startModel();
  ASSERT_TRUE(live.waitFor([&] { return a.samples.size() >= 2 && b.welcome; }));
  bool done = false;
  live.server->shutdown("server stopping (test)", [&] { done = true; });
  ASSERT_TRUE(live.waitFor([&] { return done && a.ended && b.ended; }));
  EXPECT_EQ(a.ended->reason(), "server closed the session (shutting-down): server stopping (test)");
  EXPECT_NE(b.ended->reason().find("shutting-down"), std::string::npos);
  EXPECT_EQ(live.server->stats().clients, 0U);
}

TEST(Server, AClientOfNoServerIsToldSo) {
  io::RealtimeRunner runner;
  ip::tcp::acceptor probe(runner.context(), {ip::make_address("127.0.0.1"), 0});
  const auto port = probe.local_endpoint().port();
  probe.close();  // nobody listens there now
  std::optional<Status> ended;
  ClientOptions options;
  options.connect = "127.0.0.1:" + std::to_string(port);
  Status status;
  auto client = BodyModelClient::open(runner, options,
                                      {{}, {}, {}, [&](const Status& s) { ended = s; }}, status);
  ASSERT_TRUE(status);
  ASSERT_TRUE(runner.runUntil([&] { return ended.has_value(); }, 5s));
  EXPECT_NE(ended->reason().find("cannot connect"), std::string::npos) << ended->reason();
  options.connect = "no-port-here";
  EXPECT_FALSE(BodyModelClient::open(runner, options, {}, status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> framesAndTimestamps(
    const std::vector<bms::BodySample>& samples) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& s : samples) out.emplace_back(s.record.frameSequence, s.record.timestamp);
  return out;
}

/// Records 60 updates of a live server (at 100 Hz) into `path`.
std::vector<bms::BodySample> recordLive(const std::filesystem::path& path,
                                        body::PartMask mask = body::kMaskAll) {
  Live live;
  Status status;
  auto recorder =
      SessionRecorder::create(live.runner, path, {{"created-by", "server_test"}}, status);
  EXPECT_TRUE(status) << status.toString();
  Recorded c(live.runner, Recorded::options(live.endpoint(), {mask, 100'000, bms::Mode::Stream}),
             recorder.get());
  live.startModel();
  EXPECT_TRUE(live.waitFor([&] { return c.samples.size() >= 60; }));
  live.model.stop();
  bool done = false;
  live.server->shutdown("recording over", [&] { done = true; });
  EXPECT_TRUE(live.waitFor([&] { return done && c.ended; }));
  EXPECT_TRUE(recorder->close());
  EXPECT_EQ(recorder->records(), c.samples.size());
  return c.samples;
}

TEST(Recorder, WritesTheSessionAsItWasOnTheWire) {
  const auto path = testing::tempFile("server", "live.bodydata");
  const auto samples = recordLive(path);
  Status status;
  auto reader = RecordingReader::open(path, status);
  ASSERT_TRUE(status) << status.toString();
  EXPECT_EQ(reader->header().at("rig"), "test-rig");
  EXPECT_EQ(reader->header().at("subject"), "subject-1");
  EXPECT_EQ(reader->header().at("created-by"), "server_test");
  EXPECT_EQ(reader->header().at("midnight-at"),
            std::to_string(bms::testing::kMidnight.time_since_epoch().count()));
  EXPECT_EQ(reader->header().at("model-rate-mhz"), "100000");
  bms::RecordingEntry e;
  ASSERT_TRUE(reader->next(e));
  EXPECT_EQ(std::get<bms::Calibration>(e.message).config.mask, body::kMaskAll);
  for (const auto& s : samples) {
    ASSERT_TRUE(reader->next(e));
    EXPECT_EQ(std::get<bms::DataRecord>(e.message), s.record);
    EXPECT_EQ(e.receivedAt, s.receivedAt);
  }
  ASSERT_TRUE(reader->next(e));  // the server's closing words
  EXPECT_EQ(std::get<bms::ErrorMessage>(e.message).code, bms::ErrorCode::ShuttingDown);
  EXPECT_FALSE(reader->next(e));
  EXPECT_FALSE(reader->problem());
}

TEST(DataFileMode, BehavesLikeANetworkClientOfThePlayedRecording) {
  const auto path = testing::tempFile("server", "for-play.bodydata");
  const auto recorded = recordLive(path);
  const bms::SessionConfig config{body::kMaskLA | body::kMaskEYE, 50'000, bms::Mode::Stream};

  // Data-file mode, as fast as possible.
  io::RealtimeRunner runner;
  ClientOptions fileOptions;
  fileOptions.file = path.string();
  fileOptions.config = config;
  fileOptions.fileSpeed = 0;
  Recorded fromFile(runner, fileOptions);
  ASSERT_TRUE(runner.runUntil([&] { return fromFile.ended.has_value(); }, 10s));
  EXPECT_EQ(fromFile.client->mode(), ClientMode::DataFile);
  EXPECT_EQ(fromFile.ended->reason(), "end of recording " + path.string());
  ASSERT_EQ(fromFile.samples.size(), 30U);  // every other one of 60 updates at 100 Hz
  for (const auto& s : fromFile.samples) {
    EXPECT_EQ(s.record.values, expectedValues(s.record.frameSequence, config.mask));
  }
  // Time-stamps are the recording's: the same time of day.
  for (std::size_t i = 0; i < fromFile.samples.size(); ++i) {
    EXPECT_EQ(fromFile.samples[i].record.timestamp, recorded[2 * i].record.timestamp) << i;
    EXPECT_EQ(fromFile.samples[i].record.frameSequence, recorded[2 * i].record.frameSequence) << i;
  }
  ASSERT_TRUE(fromFile.welcome);
  EXPECT_EQ(fromFile.welcome->rig, "test-rig");

  // The same file played by a server to a network client: the same records.
  Status status;
  auto playback = PlaybackSource::open(runner, path, {0.0, false}, status);
  ASSERT_TRUE(status) << status.toString();
  ServerConfig serverConfig;
  serverConfig.port = 0;
  BodyModelServer server(runner, *playback, serverConfig);
  ASSERT_TRUE(server.start());
  playback->setReady([&] { return server.drained(); });
  server.setDrainedHandler([&] { playback->resume(); });
  bool over = false;
  playback->setEndHandler([&](const std::optional<std::string>&) {
    server.shutdown("end of recording", [&] { over = true; });
  });
  Recorded network(runner, Recorded::options("127.0.0.1:" + std::to_string(server.port()), config));
  ASSERT_TRUE(runner.runUntil([&] { return network.welcome.has_value(); }, 5s));
  playback->start();
  ASSERT_TRUE(runner.runUntil([&] { return over && network.ended; }, 10s));
  EXPECT_EQ(framesAndTimestamps(network.samples), framesAndTimestamps(fromFile.samples));
}

TEST(DataFileMode, PollingAFileAnswersWithTheCurrentUpdate) {
  const auto path = testing::tempFile("server", "poll.bodydata");
  recordLive(path);
  io::RealtimeRunner runner;
  ClientOptions options;
  options.file = path.string();
  options.config = {body::kMaskTOR, 0, bms::Mode::Polled};
  options.fileSpeed = 1.0;
  Recorded c(runner, options);
  ASSERT_TRUE(runner.runUntil([&] { return !c.calibrations.empty(); }, 5s));
  c.client->poll();
  ASSERT_TRUE(runner.runUntil([&] { return c.samples.size() == 1; }, 5s));
  EXPECT_EQ(c.samples[0].record.cause, bms::Cause::Poll);
  EXPECT_EQ(c.samples[0].record.mask, body::kMaskTOR);
}

TEST(DataFileMode, PartsTheRecordingLacksAreRefusedAsAServerWould) {
  const auto path = testing::tempFile("server", "arms.bodydata");
  recordLive(path, body::kMaskLA | body::kMaskRA);
  io::RealtimeRunner runner;
  ClientOptions options;
  options.file = path.string();
  options.config = {body::kMaskLA | body::kMaskEYE, 50'000, bms::Mode::Stream};
  Recorded c(runner, options);
  ASSERT_TRUE(runner.runUntil([&] { return c.ended.has_value(); }, 5s));
  EXPECT_NE(c.ended->reason().find("part-unavailable"), std::string::npos) << c.ended->reason();
  EXPECT_NE(c.ended->reason().find("EYE"), std::string::npos) << c.ended->reason();
}

}  // namespace
}  // namespace director::server
