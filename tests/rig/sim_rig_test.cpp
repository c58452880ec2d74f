// SPDX-License-Identifier: MIT
/// @file
/// @brief The whole thesis rig in virtual time: emulators → SimWires → drivers → device layer →
///        body model → frames. Rates, loss, the scripted posture reaching the frame, and what a
///        silent or garbling device does.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "core/body/layout.hpp"
#include "core/motion/script.hpp"
#include "core/scheduler.hpp"
#include "rig/sim_rig.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using body::Dof;
using body::Part;

motion::MotionScript script(const std::string& text) {
  motion::MotionScript m;
  const Status s = motion::MotionScript::parse(text, &m);
  EXPECT_TRUE(s.isOk()) << s.toString();
  return m;
}

// A pose away from the arm singularities (docs/body-model.md § Singularities).
const char* kHeldPose = R"(name: held
rest:
  left.shoulder.elevation: 40
  left.shoulder.abduction: 30
  left.shoulder.twist: 10
  left.elbow.flex: 60
  right.shoulder.elevation: 55
  right.shoulder.abduction: 80
  right.elbow.flex: 45
  right.elbow.twist: 20
  left.fore.mcp: 30
  right.thumb.mcp: 20
  neck.elevation: 10
  neck.twist: -15
  eye.azimuth: 8
  eye.elevation: -4
  torso.yaw: 12
)";

// Slow motion of both arms and the head (the frame's filters average over
// one update period, so the reference model is fed at the same instants).
const char* kMoving = R"(name: moving
rest:
  left.shoulder.elevation: 45
  right.shoulder.elevation: 50
  left.elbow.flex: 50
  right.elbow.flex: 40
periodic:
  - {channel: left.shoulder.elevation, frequency_hz: 0.3, amplitude: 15}
  - {channel: right.shoulder.abduction, frequency_hz: 0.25, amplitude: 20}
  - {channel: neck.twist, frequency_hz: 0.2, amplitude: 10}
  - {channel: eye.azimuth, frequency_hz: 0.2, amplitude: 6}
)";

double wrapDeg(double d) { return std::remainder(d, 360.0); }

struct Harness {
  explicit Harness(const std::string& scriptText, RigFile r = thesisRig(), bool noise = false)
      : rigFile(std::move(r)),
        subject(motion::ScriptedSubject::nominal(rigFile.body, script(scriptText))),
        sim(sched, rigFile, subject, subject.model().subject(), 7) {
    subject.setNoise(noise);
    sim.layer().onDeviceEvent([this](const DeviceEvent& e) {
      events.push_back(e);
      log += formatInstant(e.at) + " " + e.device + " " +
             std::string(device::eventKindName(e.kind)) + ": " + e.describe() + "\n";
    });
    EXPECT_TRUE(sim.start().isOk());
  }
  std::size_t count(std::string_view d, device::EventKind k, Instant after = kTimeZero) const {
    std::size_t n = 0;
    for (const auto& e : events) n += e.device == d && e.kind == k && e.at >= after ? 1 : 0;
    return n;
  }

  VirtualScheduler sched;
  RigFile rigFile;
  motion::ScriptedSubject subject;
  SimRig sim;
  std::vector<DeviceEvent> events;
  std::string log;
};

TEST(SimRig, ThesisRigRatesAndNoLoss) {
  Harness h(kHeldPose);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  h.sched.runFor(500ms);  // past the start-up transient
  DeviceLayer& layer = h.sim.layer();
  EmulatedRig& emu = h.sim.emulators();

  std::map<std::string, std::uint64_t> before, sentBefore;
  for (const DeviceStatus& s : layer.status()) {
    before[s.name] = s.counters.records;
    sentBefore[s.name] = emu.recordsSent(s.name);
  }
  std::uint64_t frames = 0;
  body::PartMask staleSeen = 0;
  layer.onFrame([&](const body::BodyFrame& f) {
    ++frames;
    staleSeen |= f.stale;
  });
  h.sched.runFor(10s);

  auto delivered = [&](const std::string& name) {
    return layer.status(name).counters.records - before[name];
  };
  auto sent = [&](const std::string& name) { return emu.recordsSent(name) - sentBefore[name]; };
  // Per-device delivered rate within 1 % of the rig's rates.
  EXPECT_NEAR(static_cast<double>(delivered("flock")) / 4.0 / 10.0, 100.0, 1.0);
  EXPECT_NEAR(static_cast<double>(delivered("glove-left")) / 10.0, 85.0, 0.85);
  EXPECT_NEAR(static_cast<double>(delivered("glove-right")) / 10.0, 85.0, 0.85);
  EXPECT_NEAR(static_cast<double>(delivered("eye")) / 10.0, 60.0, 0.6);
  // Zero loss: what the emulators sent in the window was delivered (give or
  // take the record on the line at either end of the window).
  EXPECT_NEAR(static_cast<double>(delivered("flock")),
              static_cast<double>(sent("flock")), 4.0);
  EXPECT_NEAR(static_cast<double>(delivered("glove-left")),
              static_cast<double>(sent("glove-left")), 1.0);
  EXPECT_NEAR(static_cast<double>(delivered("glove-right")),
              static_cast<double>(sent("glove-right")), 1.0);
  EXPECT_NEAR(static_cast<double>(delivered("eye")),
              static_cast<double>(sent("eye")), 1.0);
  for (const DeviceStatus& s : layer.status()) {
    EXPECT_EQ(s.counters.recordsLost, 0u) << s.name;
    EXPECT_EQ(s.counters.resyncs, 0u) << s.name;
    EXPECT_EQ(s.counters.reinitialisations, 0u) << s.name;
    EXPECT_FALSE(s.stale) << s.name;
  }
  // On sample: one frame per sample set (a flock cycle's four birds, each
  // glove record, each eye field), never stale.
  EXPECT_NEAR(static_cast<double>(frames), (100.0 + 85.0 + 85.0 + 60.0) * 10.0, 6.0);
  EXPECT_EQ(staleSeen, 0u);
  EXPECT_EQ(layer.status("flock").state, "running");
}

TEST(SimRig, OnSampleAFrameIsPublishedInTheTaskOfItsNewestSample) {
  Harness h(kMoving);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  DeviceLayer& layer = h.sim.layer();
  std::optional<SampleEvent> last;
  std::map<int, Instant> flockDecoded;
  layer.onSample([&](const SampleEvent& e) {
    last = e;
    if (e.device == "flock") flockDecoded[e.unit] = e.timing.decoded;
  });
  std::size_t frames = 0, flockSets = 0;
  layer.onFrame([&](const body::BodyFrame& f) {
    ++frames;
    ASSERT_TRUE(last);
    // No wait: the frame is made at the instant its newest sample was
    // decoded, and carries it.
    EXPECT_EQ(f.updatedAt, last->timing.decoded) << last->device;
    if (last->device != "flock") return;
    ++flockSets;
    // A flock frame comes with its cycle's last bird, the other three of
    // the set already in (four records of 14 bytes at 115200 baud: 3.7 ms).
    EXPECT_EQ(flockDecoded.size(), 4u);
    for (const auto& [unit, at] : flockDecoded) EXPECT_LT(f.updatedAt - at, 5ms) << unit;
    const body::BirdBinding* bird = h.rigFile.body.birdUnit(last->unit);
    ASSERT_NE(bird, nullptr);
    const auto k = static_cast<std::size_t>(bird->site);  // Source lists the sites first
    ASSERT_TRUE(f.newestArrivedAt[k]);
    EXPECT_EQ(*f.newestArrivedAt[k], last->timing.lastByte);
  });
  h.sched.runFor(2s);
  EXPECT_NEAR(static_cast<double>(flockSets), 200.0, 2.0);
  EXPECT_GT(frames, 600u);
}

TEST(SimRig, FixedCycleOneFramePerTick) {
  RigFile fixed = thesisRig();
  fixed.modelUpdate = {UpdateMode::Fixed, 100.0};
  fixed.filters = defaultFilters(UpdateMode::Fixed);
  Harness h(kHeldPose, fixed);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  h.sched.runFor(500ms);
  std::uint64_t frames = 0;
  body::PartMask staleSeen = 0;
  h.sim.layer().onFrame([&](const body::BodyFrame& f) {
    ++frames;
    staleSeen |= f.stale;
  });
  h.sched.runFor(2s);
  EXPECT_NEAR(static_cast<double>(frames), 200.0, 1.0);
  EXPECT_EQ(staleSeen, 0u);
}

// The frame the body model makes from exact (unquantised) device readings
// at the instants the drivers measured them, filtered the same way.
struct Reference {
  Reference(Harness& h)
      : harness(h), model(h.rigFile.body, h.subject.model().subject(), h.rigFile.filters) {
    h.sim.layer().onSample([this](const SampleEvent& e) {
      const Instant t = e.timing.measured.value_or(e.timing.firstByte);
      const motion::ScriptedSubject& s = harness.subject;
      delivered.insert({std::string(e.device), e.unit});
      if (e.device == "flock") {
        if (auto b = s.bird(e.unit, t)) model.addBird(e.unit, *b);
      } else if (e.device == "glove-left") {
        if (auto g = s.glove(body::Side::Left, t)) model.addGlove(body::Side::Left, *g);
      } else if (e.device == "glove-right") {
        if (auto g = s.glove(body::Side::Right, t)) model.addGlove(body::Side::Right, *g);
      } else if (e.device == "eye") {
        if (auto ey = s.eye(t)) model.addEye(*ey);
      }
    });
  }
  Harness& harness;
  body::BodyModel model;
  std::set<std::pair<std::string, int>> delivered;  ///< (device, unit) fed at least once
};

struct Worst {
  double arm = 0, neck = 0, eye = 0, torso = 0, hand = 0, position = 0;
};

Worst compareFrames(Harness& h, Duration span) {
  Reference ref(h);
  Worst w;
  int compared = 0;
  h.sim.layer().onFrame([&](const body::BodyFrame& got) {
    // (The reference updates at every frame, so its own stale marks, by
    // cycle, say little on sample: compare once it has had every bird,
    // glove and the eye.)
    const body::BodyFrame& want = ref.model.update(got.updatedAt);
    if (got.stale != 0 || ref.delivered.size() < 7) return;
    ++compared;
    for (std::size_t d = 0; d < body::kDofCount; ++d) {
      const double e = std::abs(wrapDeg(got.angleDeg[d] - want.angleDeg[d]));
      const Part part = body::partOf(static_cast<Dof>(d));
      double* slot = &w.arm;
      if (part == Part::LeftHand || part == Part::RightHand) slot = &w.hand;
      if (part == Part::Head) slot = &w.neck;
      if (part == Part::Eye) slot = &w.eye;
      *slot = std::max(*slot, e);
    }
    for (int k = 0; k < 3; ++k)
      w.torso = std::max(w.torso, std::abs(wrapDeg(got.torsoEulerDeg[k] - want.torsoEulerDeg[k])));
    for (std::size_t k = 0; k < body::kPointCount; ++k)
      w.position = std::max(w.position, (got.positionCm[k] - want.positionCm[k]).norm());
  });
  h.sched.runFor(span);
  EXPECT_GT(compared, 100);
  return w;
}

TEST(SimRig, HeldPostureReachesTheFrame) {
  Harness h(kHeldPose);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  h.sched.runFor(200ms);
  const Worst w = compareFrames(h, 2s);
  // docs/body-model.md § Accuracy, POSITION/ANGLES maxima: the Flock's 14-bit
  // words and the ISCAN's 0.1 px are all that separates the two.
  EXPECT_LT(w.arm, 0.33);
  EXPECT_LT(w.neck, 0.053);
  EXPECT_LT(w.eye, 0.048);
  EXPECT_LT(w.torso, 0.022);
  EXPECT_LT(w.position, 0.074);
  EXPECT_LT(w.hand, 1e-9);  // glove bytes are exact
  // And the frame shows the scripted pose itself (within the model's round trip).
  const body::BodyFrame* f = h.sim.layer().frames().latest();
  ASSERT_NE(f, nullptr);
  EXPECT_NEAR(f->angle(Dof::LeftShoulderElevation), 40.0, 0.4);
  EXPECT_NEAR(f->angle(Dof::RightElbowFlex), 45.0, 0.4);
  EXPECT_NEAR(f->angle(Dof::NeckTwist), -15.0, 0.1);
  EXPECT_NEAR(f->angle(Dof::EyeAzimuth), 8.0, 0.1);
}

TEST(SimRig, MovingPostureReachesTheFrame) {
  Harness h(kMoving);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  const Worst w = compareFrames(h, 3s);
  // The round trip's maxima plus the driver's estimate of each sample's
  // measurement instant (a ms or so at these speeds: < 0.05°).
  EXPECT_LT(w.arm, 0.33 + 0.1);
  EXPECT_LT(w.neck, 0.053 + 0.05);
  EXPECT_LT(w.eye, 0.048 + 0.05);
  EXPECT_LT(w.torso, 0.022 + 0.02);
  EXPECT_LT(w.position, 0.074 + 0.05);
}

TEST(SimRig, SilentGloveGoesStaleIsResetAndResumes) {
  Harness h(kHeldPose);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  DeviceLayer& layer = h.sim.layer();
  std::map<std::pair<int, int>, std::uint64_t> lastSeq;  // (device, unit) → sequence
  std::uint64_t otherGaps = 0;
  layer.onSample([&](const SampleEvent& e) {
    if (e.device == "glove-left") return;
    const auto key = std::make_pair(static_cast<int>(e.index), e.unit);
    auto it = lastSeq.find(key);
    if (it != lastSeq.end() && e.sequence != it->second + 1) ++otherGaps;
    lastSeq[key] = e.sequence;
  });
  body::PartMask staleDuring = 0;
  body::PartMask staleOther = 0;
  layer.onFrame([&](const body::BodyFrame& f) {
    staleDuring |= f.stale;
    staleOther |= f.stale & ~(body::kMaskLA | body::kMaskLH);
  });
  const Instant faultAt = h.sched.now() + 100ms;
  link::Fault stall;
  stall.kind = link::FaultKind::Stall;
  stall.direction = link::Direction::DeviceToHost;
  stall.atInstant = faultAt;
  stall.stall = 2s;
  stall.label = "left glove silent for 2 s";
  h.sim.wire("glove-left")->addFault(stall);
  const std::uint64_t recordsBefore = layer.status("glove-left").counters.records;
  h.sched.runFor(1s);
  EXPECT_TRUE(layer.status("glove-left").stale);
  const body::BodyFrame* mid = layer.frames().latest();
  ASSERT_NE(mid, nullptr);
  EXPECT_EQ(mid->stale & (body::kMaskLA | body::kMaskLH), body::kMaskLA | body::kMaskLH);
  EXPECT_EQ(mid->stale & ~(body::kMaskLA | body::kMaskLH), 0u);
  h.sched.runFor(6s);
  EXPECT_GE(h.count("glove-left", device::EventKind::Stale), 1u) << h.log;
  EXPECT_GE(h.count("glove-left", device::EventKind::Watchdog), 1u) << h.log;
  EXPECT_GE(h.count("glove-left", device::EventKind::Fresh, faultAt), 1u) << h.log;
  EXPECT_GE(layer.status("glove-left").counters.reinitialisations, 1u);
  EXPECT_FALSE(layer.status("glove-left").stale);
  EXPECT_GT(layer.status("glove-left").counters.records, recordsBefore + 100);
  EXPECT_EQ(layer.frames().latest()->stale, 0u);
  EXPECT_EQ(staleDuring & (body::kMaskLA | body::kMaskLH), body::kMaskLA | body::kMaskLH);
  // The other devices never missed a record.
  EXPECT_EQ(otherGaps, 0u);
  EXPECT_EQ(staleOther, 0u);
  for (const DeviceStatus& s : layer.status()) {
    if (s.name == "glove-left") continue;
    EXPECT_EQ(s.counters.recordsLost, 0u) << s.name;
    EXPECT_EQ(s.counters.reinitialisations, 0u) << s.name;
  }
}

TEST(SimRig, SilentFlockIsResetByItsWatchdog) {
  Harness h(kHeldPose);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  DeviceLayer& layer = h.sim.layer();
  link::Fault stall;
  stall.kind = link::FaultKind::Stall;
  stall.atInstant = h.sched.now() + 50ms;
  stall.stall = 1s;
  h.sim.wire("flock")->addFault(stall);
  h.sched.runFor(600ms);
  EXPECT_EQ(layer.frames().latest()->stale, body::kMaskAll & ~0u) << h.log;
  h.sched.runFor(15s);
  EXPECT_GE(layer.status("flock").counters.reinitialisations, 1u) << h.log;
  EXPECT_FALSE(layer.status("flock").stale) << h.log;
  EXPECT_EQ(layer.frames().latest()->stale, 0u) << h.log;
  EXPECT_EQ(layer.status("eye").counters.recordsLost, 0u);
}

TEST(SimRig, GarbageBurstIsResynchronised) {
  Harness h(kHeldPose);
  ASSERT_TRUE(h.sim.runUntilStreaming(20s)) << h.log;
  DeviceLayer& layer = h.sim.layer();
  for (std::string id : {"flock", "glove-right", "eye"}) {
    link::Fault garbage;
    garbage.kind = link::FaultKind::InsertGarbage;
    garbage.atInstant = h.sched.now() + 100ms;
    garbage.count = 23;
    h.sim.wire(id)->addFault(garbage);
  }
  h.sched.runFor(3s);
  EXPECT_GE(layer.status("eye").counters.resyncs + layer.status("eye").counters.bytesDiscarded, 1u);
  EXPECT_GE(layer.status("flock").counters.resyncs + layer.status("flock").counters.bytesDiscarded,
            1u);
  EXPECT_GE(layer.status("glove-right").counters.bytesDiscarded, 1u);
  for (const DeviceStatus& s : layer.status()) {
    EXPECT_FALSE(s.stale) << s.name;
    EXPECT_GT(s.rateHz, 50.0) << s.name;
  }
  EXPECT_EQ(layer.frames().latest()->stale, 0u);
}

}  // namespace
}  // namespace director::rig

namespace director::rig {
namespace {

TEST(SimRig, APartialRigStreamsToo) {
  // The eye tracker alone: the flock's and gloves' parts stay stale in
  // every frame, and the rig still counts as streaming once the eye is.
  RigFile eyeOnly = thesisRig();
  eyeOnly.flock.reset();
  eyeOnly.gloves.clear();
  eyeOnly.body.birds.clear();
  eyeOnly.body.gloves.clear();
  VirtualScheduler sched;
  const motion::ScriptedSubject subject =
      motion::ScriptedSubject::nominal(eyeOnly.body, script(kHeldPose));
  SimRig sim(sched, eyeOnly, subject, subject.model().subject(), 3);
  ASSERT_TRUE(sim.start().isOk());
  ASSERT_TRUE(sim.runUntilStreaming(5s));
  ASSERT_EQ(sim.layer().devices(), std::vector<std::string>{"eye"});
  EXPECT_FALSE(sim.layer().status("eye").stale);
  EXPECT_NE(sim.layer().frames().latest()->stale, 0u);
}

}  // namespace
}  // namespace director::rig
