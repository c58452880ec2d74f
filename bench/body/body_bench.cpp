// SPDX-License-Identifier: MIT
/// @file
/// @brief The cost of one body-model update cycle (all devices, 49 DOF) and of one forward-model
///        evaluation (every device's reading for a posture). build/bin/bench_body
///        --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "core/body/body_model.hpp"
#include "core/motion/forward_model.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"

namespace director {
namespace {

using namespace director::body;
using motion::DeviceReadings;
using motion::ForwardModel;

// Readings of a gesture sampled over a few seconds, so the model sees
// changing input (and the branch predictor no single pose).
std::vector<DeviceReadings> readings(const Rig& rig, const SubjectCalibration& subject, int count) {
  motion::MotionScript script;
  (void)motion::MotionScript::parse(*motion::builtinScriptText("flap-arms"), &script);
  const motion::ScriptedSubject s(rig, subject, script);
  const ForwardModel fm(rig, subject);
  std::vector<DeviceReadings> out;
  for (int i = 0; i < count; ++i) {
    const Instant t = kTimeZero + std::chrono::milliseconds(33 * i);
    out.push_back(fm.evaluate(s.postureAt(t), t));
  }
  return out;
}

void feed(BodyModel& model, const DeviceReadings& r) {
  for (const auto& [unit, bird] : r.birds) model.addBird(unit, bird);
  for (Side side : {Side::Left, Side::Right})
    model.addGlove(side, *r.gloves[static_cast<std::size_t>(side)]);
  model.addEye(*r.eye);
}

// One sample from every device (4 birds, 2 gloves, the eye), then one
// update: filters, Appendix C angles, transforms, staleness.
void BM_UpdateCycle(benchmark::State& state) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const auto data = readings(rig, subject, 256);
  const auto mode = static_cast<FilterMode>(state.range(0));
  BodyModel model(rig, subject, {mode, mode, mode});
  std::size_t i = 0;
  Instant t = kTimeZero;
  for (auto _ : state) {
    feed(model, data[i++ % data.size()]);
    t += std::chrono::milliseconds(10);
    benchmark::DoNotOptimize(model.update(t).angleDeg.data());
  }
  state.SetLabel(std::string(filterModeName(mode)));
}
BENCHMARK(BM_UpdateCycle)
    ->Arg(static_cast<int>(FilterMode::Average))
    ->Arg(static_cast<int>(FilterMode::Median3ThenAverage));

// The update alone, with three samples per device accumulated (a 30 Hz
// client against 100/85/60 Hz devices), averaging.
void BM_UpdateCycleThreeSamplesEach(benchmark::State& state) {
  const Rig rig = defaultRig();
  const SubjectCalibration subject = SubjectCalibration::nominal(rig);
  const auto data = readings(rig, subject, 256);
  BodyModel model(rig, subject);
  std::size_t i = 0;
  Instant t = kTimeZero;
  for (auto _ : state) {
    for (int k = 0; k < 3; ++k) feed(model, data[i++ % data.size()]);
    t += std::chrono::milliseconds(33);
    benchmark::DoNotOptimize(model.update(t).angleDeg.data());
  }
}
BENCHMARK(BM_UpdateCycleThreeSamplesEach);

// Every device's reading for one posture: kinematics, four bird poses in
// the transmitter frame, two gloves' bytes, the eye's offsets.
void BM_ForwardModelEvaluate(benchmark::State& state) {
  const Rig rig = defaultRig();
  const ForwardModel fm(rig, SubjectCalibration::nominal(rig));
  const motion::MotionScript idle = motion::idleMotion();
  std::vector<Posture> postures;
  for (int i = 0; i < 256; ++i) {
    Posture p = idle.at(0.05 * i);
    p.torsoPositionCm += rig.standingCm;
    postures.push_back(p);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fm.evaluate(postures[i++ % postures.size()], kTimeZero));
  }
}
BENCHMARK(BM_ForwardModelEvaluate);

// What an emulator pays per sample instant for all its devices: the idle
// script evaluated, the forward model, and the seeded noise.
void BM_ScriptedSubjectAllDevices(benchmark::State& state) {
  const Rig rig = defaultRig();
  const motion::ScriptedSubject s = motion::ScriptedSubject::nominal(rig, motion::idleMotion());
  std::int64_t n = 0;
  for (auto _ : state) {
    const Instant t = kTimeZero + std::chrono::milliseconds(10 * n++);
    for (const BirdBinding& b : rig.birds) benchmark::DoNotOptimize(s.bird(b.unit, t));
    benchmark::DoNotOptimize(s.glove(Side::Left, t));
    benchmark::DoNotOptimize(s.glove(Side::Right, t));
    benchmark::DoNotOptimize(s.eye(t));
  }
}
BENCHMARK(BM_ScriptedSubjectAllDevices);

}  // namespace
}  // namespace director

BENCHMARK_MAIN();
