// SPDX-License-Identifier: MIT
/// @file
/// @brief Flock of Birds benchmarks: record decoder throughput (MB/s, records/s), the cost of one
///        driver-session step (a record set into samples), the device model's record encoding, and
///        how fast a four-bird flock runs in virtual time. Figures: docs/performance.md, "Flock of
///        Birds (issue 3)".
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench/support/handler_keeping_host_end.hpp"
#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "drivers/flock_of_birds/session.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"
#include "rig/devices/flock.hpp"

namespace director::fob {
namespace {

RecordValues samplePose(int i) {
  RecordValues v;
  v.positionIn = {10.0 + 0.01 * i, -5.0 + 0.02 * i, 3.5};
  v.angles = {90.0 - i % 50, 5.0, -45.0 + i % 30};
  v.matrix = birdMatrixFromAngles(v.angles);
  v.quaternion =
      birdQuaternion(rotationFromAngles(v.angles), QuaternionConvention::MatrixQuaternion);
  return v;
}

/// `sets` group-mode record sets of `birds` birds in `format`.
bytes::Bytes groupStream(Format format, int birds, int sets,
                         std::vector<ExpectedRecord>& expected) {
  const RecordShape shape{format, false, false, true};
  expected.clear();
  for (int b = 1; b <= birds; ++b) expected.push_back({shape, static_cast<std::uint8_t>(b)});
  bytes::Bytes out;
  for (int s = 0; s < sets; ++s) {
    for (int b = 1; b <= birds; ++b) {
      encodeRecord(shape, quantise(shape.layout(), samplePose(s + b), 36),
                   {0, 0, static_cast<std::uint8_t>(b)}, out);
    }
  }
  return out;
}

// Decoder throughput: a 4-bird group stream fed in 64-byte reads (what a
// serial port read returns at 115200 in about 5.5 ms).
void BM_DecoderThroughput(benchmark::State& state) {
  const auto format = static_cast<Format>(state.range(0));
  std::vector<ExpectedRecord> expected;
  const bytes::Bytes data = groupStream(format, 4, 4096, expected);
  RecordDecoder decoder;
  decoder.setExpected(expected);
  std::uint64_t records = 0;
  for (auto _ : state) {
    for (std::size_t pos = 0; pos < data.size(); pos += 64) {
      const std::size_t n = std::min<std::size_t>(64, data.size() - pos);
      records += decoder.feed(std::span(data).subspan(pos, n), kTimeZero).size();
    }
  }
  benchmark::DoNotOptimize(records);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
  state.counters["records/s"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(layoutOf(format).name));
}
BENCHMARK(BM_DecoderThroughput)
    ->Arg(static_cast<int>(Format::Position))
    ->Arg(static_cast<int>(Format::PositionAngles))
    ->Arg(static_cast<int>(Format::PositionMatrix))
    ->Arg(static_cast<int>(Format::PositionQuaternion));

// The same with one byte per feed (SimWire delivers bytes one at a time).
void BM_DecoderByteAtATime(benchmark::State& state) {
  std::vector<ExpectedRecord> expected;
  const bytes::Bytes data = groupStream(Format::PositionAngles, 4, 1024, expected);
  RecordDecoder decoder;
  decoder.setExpected(expected);
  std::uint64_t records = 0;
  for (auto _ : state) {
    for (std::size_t pos = 0; pos < data.size(); ++pos) {
      records += decoder.feed(std::span(data).subspan(pos, 1), kTimeZero).size();
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
  state.counters["records/s"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecoderByteAtATime);

/// A 4-bird flock on one port, initialised for real over SimWire.
struct RunningFlock {
  RunningFlock()
      : wire(sched,
             [] {
               link::SimWireConfig c;
               c.device = link::serial8N1(115200);
               c.host = link::serial8N1(115200);
               return c;
             }()),
        device(sched, emu::FlockConfig::flock(4), source),
        forward(wire.host()) {
    (void)device.attach(wire.device());
    SessionConfig config;
    config.configuration = Configuration::FlockOnePort;
    config.birds = 4;
    session = std::make_unique<Session>(sched, forward, config);
    session->onSample([this](const Sample& s) {
      lastFirstByte = s.timing.firstByte;
      benchmark::DoNotOptimize(lastX = (*s.positionIn)[0]);
    });
    (void)session->start();
    while (session->protocolState() != SessionState::Running) sched.runFor(10ms);
    sched.runFor(20ms);
  }
  VirtualScheduler sched;
  link::SimWire wire;
  // The forward model of the idle motion on the thesis rig's four birds.
  motion::ScriptedSubject subject =
      motion::ScriptedSubject::nominal(body::defaultRig(), motion::idleMotion());
  rig::SubjectBirdSource source{subject};
  emu::FlockDevice device;
  bench::HandlerKeepingHostEnd forward;
  std::unique_ptr<Session> session;
  double lastX = 0;
  Instant lastFirstByte{};
};

// One driver-session step: one 4-bird record set (52 bytes, one read) from
// bytes to four timestamped samples, with loss accounting and handlers.
void BM_SessionStep(benchmark::State& state) {
  RunningFlock flock;
  std::vector<ExpectedRecord> expected;
  const bytes::Bytes sets = groupStream(Format::PositionAngles, 4, 256, expected);
  const std::size_t setBytes = sets.size() / 256;
  Instant at = flock.lastFirstByte;
  std::size_t k = 0;
  for (auto _ : state) {
    at += 10ms;  // on the measurement grid: no loss to account
    flock.forward.handler(std::span(sets).subspan(k * setBytes, setBytes), at);
    k = (k + 1) % 256;
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * 4), benchmark::Counter::kIsRate);
  if (flock.session->counters().recordsLost != 0) state.SkipWithError("the session counted losses");
}
BENCHMARK(BM_SessionStep);

// The device side: one POSITION/ANGLES record from a reading (orientation
// conversions, quantisation, packing).
void BM_DeviceRecordEncode(benchmark::State& state) {
  const RecordShape shape{Format::PositionQuaternion, false, false, true};
  bytes::Bytes out;
  out.reserve(64);
  int i = 0;
  for (auto _ : state) {
    out.clear();
    const RecordValues v = samplePose(i++);
    encodeRecord(shape, quantise(shape.layout(), v, 36), {0, 0, 2}, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DeviceRecordEncode);

// Virtual time: a 4-bird flock streaming to the session over SimWire, byte
// by byte; how many virtual seconds one wall second covers.
void BM_VirtualFlockSecond(benchmark::State& state) {
  RunningFlock flock;
  for (auto _ : state) flock.sched.runFor(1s);
  state.counters["virtual_s/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VirtualFlockSecond)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace director::fob

BENCHMARK_MAIN();
