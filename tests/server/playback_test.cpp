// SPDX-License-Identifier: MIT
/// @file
/// @brief A recording played as a frame source, in virtual time: the original rhythm at 1×, n× and
///        as fast as possible, model time independent of the speed, time of day kept, loops, torn
///        files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/bms/session.hpp"
#include "core/bms/values.hpp"
#include "core/scheduler.hpp"
#include "server/playback.hpp"
#include "tests/core/bms/synthetic.hpp"
#include "tests/support/temp_file.hpp"

namespace director::server {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using bms::testing::expectedValues;

constexpr body::PartMask kPlaybackMask = body::kMaskLA | body::kMaskEYE;
constexpr Instant kRecordedMidnight{Duration{-50'000'000'000'000}};
constexpr Instant kFirst{std::chrono::seconds(1000)};  // recorded instant of the first update

struct Spec {
  std::uint32_t records = 50;
  Duration spacing = 10ms;
  bool repeatEach = false;      ///< a polled recording: every update twice
  bool dropEyeFromOdd = false;  ///< odd records carry only LA
  body::PartMask staleEvery3rd = 0;
};

fs::path writeRecording(const std::string& name, const Spec& spec) {
  const fs::path path = testing::tempFile("playback", name);
  Status status;
  auto writer = RecordingWriter::create(
      path,
      {{"rig", "thesis"},
       {"subject", "ab"},
       {"midnight-at", std::to_string(kRecordedMidnight.time_since_epoch().count())},
       {"model-rate-mhz", "100000"}},
      status);
  EXPECT_TRUE(status) << status.toString();
  bms::Calibration c;
  c.config = {kPlaybackMask, 100'000, bms::Mode::Stream};
  c.limits = bms::calibrationLimits(bms::testing::testInfo().ranges, kPlaybackMask);
  EXPECT_TRUE(writer->append(kFirst, bms::encode(c)));
  for (std::uint32_t n = 1; n <= spec.records; ++n) {
    bms::DataRecord d;
    d.frameSequence = n;
    d.recordSequence = n;
    d.mask = spec.dropEyeFromOdd && n % 2 == 1 ? body::kMaskLA : kPlaybackMask;
    d.stale = n % 3 == 0 ? (spec.staleEvery3rd & d.mask) : 0;
    d.modelUpdatedAt = kFirst + (n - 1) * spec.spacing;
    d.timestamp = bms::timestampOf(d.modelUpdatedAt, kRecordedMidnight);
    d.values = expectedValues(n, d.mask);
    for (int copy = 0; copy < (spec.repeatEach ? 2 : 1); ++copy) {
      EXPECT_TRUE(writer->append(d.modelUpdatedAt + 1ms, bms::encode(d)));
    }
  }
  EXPECT_TRUE(writer->close());
  return path;
}

struct Played {
  Instant at;  ///< when it was published (virtual clock)
  body::BodyFrame frame;
};

struct Player {
  Player(const fs::path& path, PlaybackOptions options) {
    Status status;
    source = PlaybackSource::open(sched, path, options, status);
    EXPECT_TRUE(status) << status.toString();
    subscription = source->subscribe([this](const body::BodyFrame& f) {
      played.push_back({sched.now(), f});
    });
    source->setEndHandler([this](const std::optional<std::string>& problem) {
      ended = true;
      endProblem = problem;
    });
  }
  VirtualScheduler sched{Instant{std::chrono::seconds(5)}};
  std::unique_ptr<PlaybackSource> source;
  bms::Subscription subscription;
  std::vector<Played> played;
  bool ended = false;
  std::optional<std::string> endProblem;
};

TEST(Playback, InfoComesFromTheHeaderAndCalibration) {
  Player p(writeRecording("info.bodydata", {}), {});
  const bms::SourceInfo& info = p.source->info();
  EXPECT_EQ(info.available, kPlaybackMask);
  EXPECT_EQ(info.rig, "thesis");
  EXPECT_EQ(info.subject, "ab");
  EXPECT_DOUBLE_EQ(info.nominalRateHz, 100.0);
  EXPECT_EQ(bms::calibrationLimits(info.ranges, kPlaybackMask),
            bms::calibrationLimits(bms::testing::testInfo().ranges, kPlaybackMask));
  EXPECT_EQ(p.source->latest(), nullptr);
  EXPECT_FALSE(info.replayTimeline);  // at 1x model time is the steady clock
  Player fast(writeRecording("info4x.bodydata", {}), {4.0, false});
  EXPECT_TRUE(fast.source->info().replayTimeline);
}

TEST(Playback, AtOneTimesTheOriginalRhythmOnTheSteadyClock) {
  Player p(writeRecording("1x.bodydata", {}), {1.0, false});
  const Instant start = p.sched.now();
  p.source->start();
  p.sched.runFor(2s);
  ASSERT_EQ(p.played.size(), 50U);
  EXPECT_TRUE(p.ended);
  EXPECT_FALSE(p.endProblem);
  for (std::size_t i = 0; i < p.played.size(); ++i) {
    const auto& [at, f] = p.played[i];
    EXPECT_EQ(at, start + static_cast<std::int64_t>(i) * 10ms);
    EXPECT_EQ(f.updatedAt, at);  // model time is the steady clock at 1x
    EXPECT_EQ(f.sequence, i + 1);
    std::vector<std::int16_t> q;
    bms::quantizeFrame(f, kPlaybackMask, q);
    EXPECT_EQ(q, expectedValues(i + 1, kPlaybackMask));
    // The time of day of the original.
    EXPECT_EQ(bms::timestampOf(f.updatedAt, p.source->info().midnightAt),
              bms::timestampOf(kFirst + static_cast<std::int64_t>(i) * 10ms, kRecordedMidnight));
  }
}

TEST(Playback, FasterPlaysTheSameModelTimeSooner) {
  Player p(writeRecording("4x.bodydata", {}), {4.0, false});
  const Instant start = p.sched.now();
  p.source->start();
  p.sched.runFor(2s);
  ASSERT_EQ(p.played.size(), 50U);
  for (std::size_t i = 0; i < p.played.size(); ++i) {
    EXPECT_EQ(p.played[i].at, start + static_cast<std::int64_t>(i) * 2500us);
    EXPECT_EQ(p.played[i].frame.updatedAt,
              start + static_cast<std::int64_t>(i) * 10ms);  // independent of the speed
  }
}

TEST(Playback, AsFastAsPossibleWaitsForItsConsumer) {
  Player p(writeRecording("max.bodydata", {}), {0.0, false});
  bool consumerReady = true;
  p.source->setReady([&] { return consumerReady; });
  const Instant start = p.sched.now();
  p.source->start();
  p.sched.runUntilIdle();
  EXPECT_EQ(p.played.size(), 50U);
  EXPECT_EQ(p.played.back().at, start);  // no virtual time passed
  EXPECT_EQ(p.played.back().frame.updatedAt, start + 49 * 10ms);

  Player q(writeRecording("gated.bodydata", {}), {0.0, false});
  consumerReady = false;
  q.source->setReady([&] { return consumerReady; });
  q.source->start();
  q.sched.runUntilIdle();
  EXPECT_EQ(q.played.size(), 0U);  // nothing until the consumer is ready
  consumerReady = true;
  q.source->resume();
  q.sched.runUntilIdle();
  EXPECT_EQ(q.played.size(), 50U);
}

TEST(Playback, RepeatedUpdatesArePlayedOnce) {
  Player p(writeRecording("polled.bodydata", {.repeatEach = true}), {0.0, false});
  p.source->start();
  p.sched.runUntilIdle();
  ASSERT_EQ(p.played.size(), 50U);
  for (std::size_t i = 1; i < p.played.size(); ++i) {
    EXPECT_EQ(p.played[i].frame.sequence, p.played[i - 1].frame.sequence + 1);
  }
}

TEST(Playback, PartsARecordLacksAreStaleAndNotANumber) {
  Player p(
      writeRecording("partial.bodydata", {.dropEyeFromOdd = true, .staleEvery3rd = body::kMaskLA}),
      {0.0, false});
  p.source->start();
  p.sched.runUntilIdle();
  ASSERT_EQ(p.played.size(), 50U);
  const auto& first = p.played[0].frame;  // record 1: LA only
  EXPECT_EQ(first.stale, body::kMaskEYE);
  EXPECT_TRUE(std::isnan(first.angle(body::Dof::EyeAzimuth)));
  EXPECT_EQ(p.played[1].frame.stale, 0U);             // record 2: both
  EXPECT_EQ(p.played[5].frame.stale, body::kMaskLA);  // record 6: LA stale as recorded
}

TEST(Playback, LoopingKeepsSequencesAndModelTimeRising) {
  Player p(writeRecording("loop.bodydata", {.records = 10}), {1.0, true});
  p.source->start();
  p.sched.runFor(345ms);  // three passes and a half
  ASSERT_GE(p.played.size(), 34U);
  EXPECT_FALSE(p.ended);
  for (std::size_t i = 1; i < p.played.size(); ++i) {
    EXPECT_EQ(p.played[i].frame.sequence, p.played[i - 1].frame.sequence + 1) << i;
    EXPECT_EQ(p.played[i].frame.updatedAt - p.played[i - 1].frame.updatedAt, 10ms) << i;
    EXPECT_EQ(p.played[i].at - p.played[i - 1].at, 10ms) << i;
  }
}

TEST(Playback, ATornRecordingPlaysToItsLastCompleteRecordAndSaysSo) {
  const fs::path path = writeRecording("torn.bodydata", {.records = 20});
  fs::resize_file(path, fs::file_size(path) - 3);
  Player p(path, {0.0, false});
  p.source->start();
  p.sched.runUntilIdle();
  EXPECT_EQ(p.played.size(), 19U);
  ASSERT_TRUE(p.ended);
  ASSERT_TRUE(p.endProblem);
  EXPECT_NE(p.endProblem->find("torn tail"), std::string::npos) << *p.endProblem;
}

TEST(Playback, ASessionOnAPlaybackPicksTheSameRecordsAtEverySpeed) {
  // The stream rule runs on model time, so a 30 Hz client of the recording
  // gets the same updates at 1x and as fast as possible.
  auto framesAt = [](double speed) {
    Player p(writeRecording("speed.bodydata", {.records = 100}), {speed, false});
    std::vector<std::uint32_t> frames;
    bms::ServerSession session(p.sched, *p.source, {}, 1, [] {});
    session.onBytes(bms::encode(bms::Hello{1, {body::kMaskLA, 30'000, bms::Mode::Stream}}));
    p.source->start();
    p.sched.runFor(5s);
    for (const auto& m : session.takeOutput(p.sched.now(), 1000)) {
      const auto decoded = std::get<bms::ServerMessage>(bms::decodeServerMessage(m));
      if (const auto* d = std::get_if<bms::DataRecord>(&decoded))
        frames.push_back(d->frameSequence);
    }
    return frames;
  };
  const auto live = framesAt(1.0);
  EXPECT_EQ(live.size(), 30U);
  EXPECT_EQ(framesAt(0.0), live);
  EXPECT_EQ(framesAt(3.0), live);
}

TEST(Playback, ARecordingWithoutCalibrationIsRefused) {
  const fs::path path = testing::tempFile("playback", "nocal.bodydata");
  Status status;
  {
    auto writer = RecordingWriter::create(path, {}, status);
    ASSERT_TRUE(writer);
  }
  VirtualScheduler sched;
  EXPECT_FALSE(PlaybackSource::open(sched, path, {}, status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("CALIBRATION"), std::string::npos) << status.reason();
}

}  // namespace
}  // namespace director::server
