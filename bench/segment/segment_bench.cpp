// SPDX-License-Identifier: MIT
/// @file
/// @brief Segmenter cost per sample (each attention model), animation engine frames per second
///        (bee flying + two graphical bodies, with and without the JSON line), and the master
///        controller's cost per body frame.
#include <benchmark/benchmark.h>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/creatures/gbody.hpp"
#include "core/director/controller.hpp"
#include "core/scheduler.hpp"
#include "core/segment/segmenter.hpp"
#include "core/segment/synthetic.hpp"

namespace {

using namespace director;

const std::vector<body::BodyFrame>& stream() {
  static const auto frames = [] {
    segment::SyntheticStream s;
    s.length = std::chrono::seconds(60);
    for (int i = 0; i < 6; ++i) {
      s.gestures.push_back({static_cast<segment::JointPair>(i % 4), kTimeZero + std::chrono::seconds(2 + 10 * i),
                            std::chrono::seconds(4), 1.5, 25.0});
    }
    return segment::synthesise(s);
  }();
  return frames;
}

void BM_SegmenterPerSample(benchmark::State& state) {
  const auto& frames = stream();
  const auto model = static_cast<segment::AttentionModel>(state.range(0));
  std::size_t kept = 0;
  for (auto _ : state) {
    segment::Segmenter seg({.model = model});
    seg.setListener({.opened = {}, .kept = [&](const segment::Segment&) { ++kept; }, .discarded = {}});
    for (const auto& f : frames) benchmark::DoNotOptimize(seg.push(f));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frames.size()));
  state.SetLabel(std::string(segment::attentionModelName(model)));
  benchmark::DoNotOptimize(kept);
}
BENCHMARK(BM_SegmenterPerSample)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_AnimationFrame(benchmark::State& state) {
  creatures::Bee bee;
  creatures::GBody body("gbody"), partner("partner");
  creatures::Animator animator;
  animator.add(bee);
  animator.add(body);
  animator.add(partner);
  (void)bee.execute("fly 1000000 0.5 0.5 0.5 0.5");
  const bool json = state.range(0) != 0;
  std::size_t bytes = 0;
  Instant t = kTimeZero;
  for (auto _ : state) {
    const auto& f = animator.cycle(t += std::chrono::milliseconds(16));
    if (json) bytes += creatures::frameToJson(f).size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(json ? "cycle + JSON line" : "cycle");
  if (json) state.counters["bytes_per_frame"] = static_cast<double>(bytes) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_AnimationFrame)->Arg(0)->Arg(1);

void BM_ControllerPerBodyFrame(benchmark::State& state) {
  const auto& frames = stream();
  for (auto _ : state) {
    VirtualScheduler scheduler;
    creatures::Bee bee;
    control::InProcessBee link(bee);
    control::MasterController mc(scheduler, link);
    Status status;
    mc.onUtterance(control::parseTranscript("0 0.5 map the body", status)[0]);
    mc.onUtterance(control::parseTranscript("0 0.5 color motion map", status)[0]);
    for (const auto& f : frames) mc.onBodyFrame(f);
    benchmark::DoNotOptimize(mc.decisions().size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frames.size()));
}
BENCHMARK(BM_ControllerPerBodyFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
