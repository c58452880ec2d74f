// SPDX-License-Identifier: MIT
/// @file
/// @brief DataView's player in virtual time: a recording read whole; play at the chosen speed,
///        pause, seek, loop and the end of the recording; the energy of the selected attention
///        model behind every frame, the same as the segmenter run over the recording; bad requests
///        refused with a reason.
#include <gtest/gtest.h>

#include <fstream>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "core/body/kinematics.hpp"
#include "core/scheduler.hpp"
#include "server/recording_file.hpp"
#include "server/viewer/dataview.hpp"
#include "tests/support/temp_file.hpp"

namespace director::viewer {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using segment::AttentionModel;

constexpr Instant kRecorded{std::chrono::seconds(5000)};  // the recording's own clock

/// 8 s at 100 Hz: still, the left arm flapping from 2 s to 5 s (±30° about
/// 60° at 2 Hz), still again.
std::vector<body::BodyFrame> flapFrames() {
  std::vector<body::BodyFrame> frames;
  const auto dims = body::BodyDimensions::fromStature(175);
  for (int n = 0; n < 800; ++n) {
    const double t = n / 100.0;
    body::Posture p;
    p.torsoPositionCm = body::Vec3(60, 0, 0);
    p.angle(body::Dof::LeftShoulderElevation) =
        60.0 + (t >= 2.0 && t < 5.0 ? 30.0 * std::sin(2 * body::kPi * 2.0 * (t - 2.0)) : 0.0);
    body::BodyFrame f;
    body::fillFrame(body::canonicalPosture(p), body::forwardKinematics(p, dims), f);
    f.sequence = static_cast<std::uint64_t>(n + 1);
    f.updatedAt = kRecorded + std::chrono::milliseconds(10 * n);
    frames.push_back(f);
  }
  return frames;
}

fs::path writeRecording(const std::string& name, const std::vector<body::BodyFrame>& frames) {
  const fs::path path = testing::tempFile("viewer", name);
  Status status;
  auto writer = server::RecordingWriter::create(
      path, {{"rig", "thesis"}, {"subject", "test"}, {"model-rate-mhz", "100000"}}, status);
  EXPECT_TRUE(status) << status.toString();
  bms::Calibration c;
  c.config = {body::kMaskAll, 100'000, bms::Mode::Stream};
  c.limits = bms::calibrationLimits(bms::Ranges{}, body::kMaskAll);
  EXPECT_TRUE(writer->append(kRecorded, bms::encode(c)));
  for (const body::BodyFrame& f : frames) {
    bms::DataRecord d;
    d.frameSequence = static_cast<std::uint32_t>(f.sequence);
    d.recordSequence = static_cast<std::uint32_t>(f.sequence);
    d.mask = body::kMaskAll;
    d.modelUpdatedAt = f.updatedAt;
    d.timestamp = bms::timestampOf(f.updatedAt, kTimeZero);
    bms::quantizeFrame(f, d.mask, d.values);
    EXPECT_TRUE(writer->append(f.updatedAt + 1ms, bms::encode(d)));
  }
  EXPECT_TRUE(writer->close());
  return path;
}

struct Played {
  std::vector<FrameInputs> frames;  // pointers valid while the player lives
  std::vector<double> positions;
  std::vector<std::uint64_t> sequences;
  std::vector<double> shoulderColour;
  std::vector<DataViewState> states;
  std::vector<std::pair<AttentionModel, std::size_t>> segmentLists;
  std::size_t trackPoints = 0;
  double trackPeak = 0.0;
};

struct Fixture {
  explicit Fixture(DataViewOptions options = {}) {
    static const fs::path path = writeRecording("dataview.bodydata", flapFrames());
    LoadedRecording rec;
    const Status s = loadRecording(path, rec);
    EXPECT_TRUE(s) << s.toString();
    DataViewSinks sinks;
    sinks.frame = [this](const FrameInputs& f) {
      played.positions.push_back(*f.position);
      played.sequences.push_back(f.body->sequence);
      played.shoulderColour.push_back(f.energy->sample.channelFiltered[0][0] / f.energy->threshold);
    };
    sinks.state = [this](const DataViewState& st) { played.states.push_back(st); };
    sinks.track = [this](const TrackView& t) {
      played.segmentLists.emplace_back(t.model, t.segments.size());
      played.trackPoints = t.t.size();
      for (const auto& stream : t.streams) EXPECT_EQ(stream.size(), t.t.size());
      if (!t.streams[0].empty())
        played.trackPeak = *std::max_element(t.streams[0].begin(), t.streams[0].end());
    };
    player = std::make_unique<DataViewPlayer>(clock, std::move(rec), options, std::move(sinks));
  }
  Request req(Request::Type type, double number = 0, bool on = false,
              AttentionModel model = AttentionModel::KineticEnergy) {
    Request r;
    r.type = type;
    r.number = number;
    r.on = on;
    r.model = model;
    return r;
  }
  VirtualScheduler clock{Instant{std::chrono::seconds(100)}};
  Played played;
  std::unique_ptr<DataViewPlayer> player;
};

TEST(DataView, LoadsTheWholeRecordingOnItsOwnTimeline) {
  LoadedRecording rec;
  ASSERT_TRUE(loadRecording(writeRecording("load.bodydata", flapFrames()), rec));
  ASSERT_EQ(rec.frames.size(), 800U);
  EXPECT_EQ(rec.file, "load.bodydata");
  EXPECT_EQ(rec.info.rig, "thesis");
  EXPECT_EQ(rec.frames.front().updatedAt, kTimeZero);
  EXPECT_NEAR(rec.durationS(), 7.99, 1e-9);
  EXPECT_NEAR(rec.periodS(), 0.01, 1e-9);
  EXPECT_FALSE(rec.problem);
  // Values as the BMS carries them (0.1° resolution).
  EXPECT_NEAR(rec.frames[250].angle(body::Dof::LeftShoulderElevation),
              flapFrames()[250].angle(body::Dof::LeftShoulderElevation), 0.051);
}

TEST(DataView, RefusesWhatIsNotARecordingAndTooLongARecording) {
  const fs::path text = testing::tempFile("viewer", "not-a-recording.bodydata");
  std::ofstream(text) << "hello\n";
  LoadedRecording rec;
  const Status s = loadRecording(text, rec);
  EXPECT_EQ(s.code(), Errc::InvalidArgument) << s.toString();
  const Status tooLong = loadRecording(writeRecording("long.bodydata", flapFrames()), rec, 100);
  EXPECT_EQ(tooLong.code(), Errc::InvalidArgument);
  EXPECT_NE(tooLong.reason().find("more than 100 updates"), std::string::npos) << tooLong.reason();
  EXPECT_EQ(loadRecording("/nonexistent/x.bodydata", rec).code(), Errc::IoError);
}

TEST(DataView, StartsWithTheSegmentsTheStateAndTheFirstFrame) {
  Fixture f({AttentionModel::KineticEnergy, 1.0, false, false, 60.0});
  f.player->start();
  ASSERT_EQ(f.played.segmentLists.size(), 1U);
  EXPECT_EQ(f.played.segmentLists[0].first, AttentionModel::KineticEnergy);
  EXPECT_EQ(f.played.segmentLists[0].second, 1U);  // the one flap
  EXPECT_EQ(f.played.trackPoints, 800U);           // every update (fewer than kTrackPoints)
  double peak = 0.0;
  for (const auto& e : f.player->track().at) peak = std::max(peak, e.sample.filtered[0]);
  EXPECT_DOUBLE_EQ(f.played.trackPeak, peak);
  ASSERT_EQ(f.played.states.size(), 1U);
  EXPECT_FALSE(f.played.states[0].playing);
  EXPECT_EQ(f.played.states[0].frames, 800U);
  ASSERT_EQ(f.played.positions.size(), 1U);
  EXPECT_EQ(f.played.sequences[0], 1U);
  // Paused: nothing more is published.
  f.clock.runFor(1s);
  EXPECT_EQ(f.played.positions.size(), 1U);
}

TEST(DataView, PlaysAtTheSpeedAndShowsTheLastUpdateAtThePosition) {
  Fixture f;
  f.player->start();
  f.clock.runFor(1s);
  EXPECT_NEAR(f.player->position(), 1.0, 1e-9);
  EXPECT_EQ(f.player->frameIndex(), 100U);
  EXPECT_NEAR(static_cast<double>(f.played.positions.size()), 61.0, 1.0);  // 60 Hz
  EXPECT_NEAR(static_cast<double>(f.played.sequences.back()), 101.0, 1.0);
  ASSERT_TRUE(f.player->control(f.req(Request::Type::Speed, 2.0)));
  f.clock.runFor(500ms);
  EXPECT_NEAR(f.player->position(), 2.0, 1e-9);
  ASSERT_TRUE(f.player->control(f.req(Request::Type::Speed, 0.25)));
  f.clock.runFor(2s);
  EXPECT_NEAR(f.player->position(), 2.5, 1e-9);
  ASSERT_TRUE(f.player->control(f.req(Request::Type::Pause)));
  const std::size_t published = f.played.positions.size();
  f.clock.runFor(1s);
  EXPECT_NEAR(f.player->position(), 2.5, 1e-9);
  EXPECT_EQ(f.played.positions.size(), published);
  EXPECT_FALSE(f.played.states.back().playing);
  EXPECT_DOUBLE_EQ(f.played.states.back().speed, 0.25);
}

TEST(DataView, SeekShowsThatInstantAtOnceWhetherPlayingOrNot) {
  Fixture f({AttentionModel::KineticEnergy, 1.0, false, false, 60.0});
  f.player->start();
  ASSERT_TRUE(f.player->control(f.req(Request::Type::Seek, 3.456)));
  EXPECT_NEAR(f.played.positions.back(), 3.456, 1e-12);
  EXPECT_EQ(f.played.sequences.back(), 346U);  // the update at 3.45 s
  EXPECT_NEAR(f.played.states.back().positionS, 3.456, 1e-12);
  const Status past = f.player->control(f.req(Request::Type::Seek, 9.0));
  EXPECT_EQ(past.code(), Errc::InvalidArgument);
  EXPECT_NE(past.reason().find("past the end"), std::string::npos);
  EXPECT_EQ(f.player->control(f.req(Request::Type::Utterance)).code(), Errc::Unsupported);
}

TEST(DataView, TheEndPausesOrLoops) {
  Fixture once;
  once.player->start();
  ASSERT_TRUE(once.player->control(once.req(Request::Type::Seek, 7.5)));
  once.clock.runFor(1s);
  EXPECT_FALSE(once.player->state().playing);
  EXPECT_NEAR(once.player->position(), 7.99, 1e-9);
  EXPECT_EQ(once.played.sequences.back(), 800U);
  // Play at the end starts from the beginning.
  ASSERT_TRUE(once.player->control(once.req(Request::Type::Play)));
  once.clock.runFor(100ms);
  EXPECT_NEAR(once.player->position(), 0.1, 1e-6);

  Fixture looping({AttentionModel::KineticEnergy, 1.0, true, true, 60.0});
  looping.player->start();
  ASSERT_TRUE(looping.player->control(looping.req(Request::Type::Seek, 7.9)));
  looping.clock.runFor(500ms);
  EXPECT_TRUE(looping.player->state().playing);
  // 7.9 + 0.5 past a lap of 8.0 s (7.99 + one period).
  EXPECT_NEAR(looping.player->position(), 0.4, 1.0 / 60.0 + 1e-9);
  ASSERT_TRUE(looping.player->control(looping.req(Request::Type::Loop, 0, false)));
  EXPECT_FALSE(looping.player->state().loop);
}

TEST(DataView, TheColouringIsTheSelectedModelsEnergyOfThatFrame) {
  Fixture f({AttentionModel::KineticEnergy, 1.0, false, false, 60.0});
  f.player->start();
  const auto colourAt = [&](double s) {
    EXPECT_TRUE(f.player->control(f.req(Request::Type::Seek, s)));
    return f.played.shoulderColour.back();
  };
  // Still before the flap, loud during it, back to quiet after.
  EXPECT_LT(colourAt(1.5), 0.05);
  EXPECT_GT(colourAt(4.0), 1.0);
  EXPECT_LT(colourAt(7.9), 0.05);
  // The same numbers as the segmenter run over the recording.
  const EnergyTrack& track = f.player->track();
  ASSERT_EQ(track.at.size(), 800U);
  ASSERT_EQ(track.segments.size(), 1U);
  EXPECT_EQ(track.segments[0].pair, segment::JointPair::Shoulder);
  EXPECT_GT(track.segments[0].startS, 2.0);
  EXPECT_LT(track.segments[0].startS, 2.6);
  segment::Segmenter reference;
  for (std::size_t i = 0; i <= 400; ++i) reference.push(f.player->recording().frames[i]);
  EXPECT_DOUBLE_EQ(colourAt(4.0), reference.last().channelFiltered[0][0] / 20.0);
  // Another model: its own threshold and segments, a new segment list.
  ASSERT_TRUE(f.player->control(f.req(Request::Type::Model, 0, false, AttentionModel::Momentum)));
  EXPECT_EQ(f.played.segmentLists.back().first, AttentionModel::Momentum);
  EXPECT_EQ(f.played.states.back().model, AttentionModel::Momentum);
  EXPECT_DOUBLE_EQ(f.played.states.back().threshold, 6.0);
  segment::SegmenterConfig momentum;
  momentum.model = AttentionModel::Momentum;
  segment::Segmenter m(momentum);
  for (std::size_t i = 0; i <= 400; ++i) m.push(f.player->recording().frames[i]);
  EXPECT_DOUBLE_EQ(colourAt(4.0), m.last().channelFiltered[0][0] / 6.0);
}

}  // namespace
}  // namespace director::viewer
