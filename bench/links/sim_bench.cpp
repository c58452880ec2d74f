// SPDX-License-Identifier: MIT
/// @file
/// @brief Virtual-time costs: how many bytes per CPU second SimWire moves (clean and garbled by a
///        baud mismatch), and how many events per second the VirtualScheduler runs.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"

namespace director {
namespace {

void simWireThroughput(benchmark::State& state, std::uint32_t hostBaud) {
  const std::size_t burst = 1000;
  std::vector<std::uint8_t> data(burst);
  for (std::size_t i = 0; i < burst; ++i) data[i] = static_cast<std::uint8_t>(i);
  std::uint64_t received = 0;
  for (auto _ : state) {
    VirtualScheduler sched;
    link::SimWireConfig config;
    config.device = link::serial8N1(115200);
    config.host = link::serial8N1(hostBaud);
    link::SimWire wire(sched, config);
    wire.host().onReceive([&](std::span<const std::uint8_t> b, Instant) { received += b.size(); });
    wire.device().write(data);
    sched.runUntilIdle();
  }
  benchmark::DoNotOptimize(received);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * burst));
}

void BM_SimWireClean(benchmark::State& state) {
  simWireThroughput(state, 115200);
}
void BM_SimWireGarbled(benchmark::State& state) {
  simWireThroughput(state, 57600);
}
BENCHMARK(BM_SimWireClean);
BENCHMARK(BM_SimWireGarbled);

// Tasks at spread deadlines, each scheduling its successor: the pattern of
// periodic timers and paced bytes.
void BM_VirtualSchedulerEvents(benchmark::State& state) {
  const auto tasks = static_cast<std::int64_t>(state.range(0));
  for (auto _ : state) {
    VirtualScheduler sched;
    std::int64_t left = tasks;
    std::function<void()> step = [&] {
      if (--left > 0) sched.scheduleAfter(std::chrono::microseconds(left % 97 + 1), step);
    };
    for (int i = 0; i < 16; ++i) sched.scheduleAfter(std::chrono::microseconds(i), step);
    sched.runUntilIdle();
  }
  state.SetItemsProcessed(state.iterations() * (tasks + 15));
}
BENCHMARK(BM_VirtualSchedulerEvents)->Arg(100000);

}  // namespace
}  // namespace director
