// SPDX-License-Identifier: MIT
/// @file
/// @brief CyberGlove benchmarks: what decoding, one session step and one emulated record cost in
///        CPU, and how long the session takes to recover from each fault (virtual time, so the
///        recovery figures are exact, not measured noise). Run: build/bench/bench_glove
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>

#include "bench/support/handler_keeping_host_end.hpp"
#include "core/link/sim_wire.hpp"
#include "core/random.hpp"
#include "core/scheduler.hpp"
#include "drivers/cyberglove/session.hpp"
#include "emulators/cyberglove/device.hpp"

namespace director::glove {
namespace {

Bytes recordStream(const RecordFormat& f, std::size_t records, double damagedFraction,
                   std::uint64_t seed) {
  Rng rng(seed);
  Bytes out;
  for (std::size_t k = 0; k < records; ++k) {
    Record r;
    r.kind = RecordKind::Stream;
    r.count = f.sensors;
    for (std::size_t i = 0; i < f.sensors; ++i)
      r.values[i] = static_cast<std::uint8_t>(rng.uniformInt(1, 254));
    if (f.timestamp) r.timestamp = static_cast<std::uint32_t>(k * 1355);
    if (f.status) r.statusByte = 0x81;
    Bytes b = encodeRecord(r);
    if (rng.chance(damagedFraction))
      b.erase(b.begin() + rng.uniformInt(0, static_cast<std::int64_t>(b.size()) - 1));
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

/// Decoder throughput: arg0 = sensors, arg1 = D and U on, arg2 = chunk size
/// (1: SimWire delivers byte by byte; 64: a pty read).
void BM_DecodeStream(benchmark::State& state) {
  const RecordFormat f{static_cast<std::uint8_t>(state.range(0)), state.range(1) != 0,
                       state.range(1) != 0};
  const auto chunk = static_cast<std::size_t>(state.range(2));
  const Bytes stream = recordStream(f, 4096, 0.0, 1);
  HostDecoder d;
  d.setRecordFormat(f);
  std::vector<DecoderEvent> events;
  std::uint64_t records = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      d.feed(ByteSpan(stream).subspan(i, std::min(chunk, stream.size() - i)), kTimeZero, events);
    }
    records += events.size();
    events.clear();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["records/s"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeStream)->Args({18, 0, 1})->Args({18, 1, 1})->Args({22, 1, 1})->Args({22, 1, 64});

/// Decoder throughput on a stream where 5 % of records lost a byte (resync path).
void BM_DecodeDamaged(benchmark::State& state) {
  const RecordFormat f{22, true, true};
  const Bytes stream = recordStream(f, 4096, 0.05, 2);
  HostDecoder d;
  d.setRecordFormat(f);
  std::vector<DecoderEvent> events;
  for (auto _ : state) {
    d.feed(stream, kTimeZero, events);
    events.clear();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["resyncs/iter"] =
      static_cast<double>(d.counters().resyncs) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DecodeDamaged);

void BM_EncodeRecord(benchmark::State& state) {
  Record r;
  r.count = 22;
  for (std::uint8_t i = 0; i < 22; ++i) r.values[i] = static_cast<std::uint8_t>(10 + i);
  r.timestamp = 0x00012345;
  r.statusByte = 0x81;
  Bytes out;
  for (auto _ : state) {
    out.clear();
    encodeRecord(r, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_EncodeRecord);

/// One session step: a whole 30-byte record (22 sensors, D, U) handed to
/// the session in one read, through decode, sample building, the device
/// clock map and the watchdog re-arm, to the sample handler.
void BM_SessionStep(benchmark::State& state) {
  VirtualScheduler sched;
  link::SimWireConfig w;
  w.device = w.host = link::serial8N1(115200);
  link::SimWire wire(sched, w);
  ConstantSource source = ConstantSource::uniform(100);
  DeviceConfig dc;
  dc.sensors = 22;
  GloveDevice device(sched, wire.device(), source, dc);
  bench::HandlerKeepingHostEnd host(wire.host());
  Session session(sched, host, {});
  std::uint64_t samples = 0;
  session.onSample([&](const Sample&) { ++samples; });
  (void)session.start();
  sched.runFor(1s);
  if (session.protocolState() != SessionState::Streaming) {
    state.SkipWithError("session did not reach streaming");
    return;
  }
  // From here on the scheduler does not run: only the records below arrive.
  const RecordFormat f{22, true, true};
  const Bytes stream = recordStream(f, 1024, 0.0, 3);
  const std::size_t len = recordLength(f);
  std::size_t at = 0;
  for (auto _ : state) {
    host.handler(ByteSpan(stream).subspan(at, len), sched.now());
    at = (at + len) % stream.size();
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SessionStep);

/// The whole pair in virtual time: device digitising and encoding, SimWire
/// byte by byte, session decoding: CPU per streamed record, and how much
/// faster than real time two gloves at 85 Hz run.
void BM_PairVirtualTime(benchmark::State& state) {
  std::uint64_t records = 0;
  double virtualSeconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    VirtualScheduler sched;
    link::SimWireConfig w;
    w.device = w.host = link::serial8N1(115200);
    link::SimWire wire(sched, w);
    ConstantSource source = ConstantSource::uniform(100);
    GloveDevice device(sched, wire.device(), source, {});
    Session session(sched, wire.host(), {});
    (void)session.start();
    state.ResumeTiming();
    sched.runFor(60s);
    records += session.counters().records;
    virtualSeconds += 60;
  }
  state.counters["records"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
  state.counters["x_realtime"] = benchmark::Counter(virtualSeconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PairVirtualTime)->Unit(benchmark::kMillisecond);

/// Recovery after each device fault, in virtual time: from the fault (or,
/// for silence and restart, from the glove being back) to the first clean
/// sample. arg0 selects the fault.
void BM_Recovery(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  static const char* const kNames[] = {
      "replug",    "garbage64", "lose-byte",         "truncate",
      "silence2s", "restart",   "restart-no-banner", "session-reset"};
  double worstMs = 0;
  double lostRecords = 0;
  for (auto _ : state) {
    for (int phase = 0; phase < 16; ++phase) {  // fault at 16 phases of the record period
      VirtualScheduler sched;
      link::SimWireConfig w;
      w.device = w.host = link::serial8N1(115200);
      link::SimWire wire(sched, w);
      ConstantSource source = ConstantSource::uniform(100);
      DeviceConfig dc;
      dc.bannerOnRestart = which != 6;
      GloveDevice device(sched, wire.device(), source, dc);
      Session session(sched, wire.host(), {});
      std::optional<Instant> firstClean;
      std::uint64_t clean = 0;
      Instant from = kTimeZero + 1000s;  // nothing counts until the fault
      session.onSample([&](const Sample& s) {
        if (s.errors.empty() && s.timing.lastByte > from) {
          if (!firstClean) firstClean = s.timing.lastByte;
          ++clean;
        }
      });
      (void)session.start();
      sched.runFor(1s + phase * SamplePeriod{1355, 1}.period() / 16);
      const Instant faultAt = sched.now();
      Instant back = faultAt;  // when the glove itself is fine again
      switch (which) {
        case 0:
          device.unplug();
          sched.runFor(300ms);
          back = sched.now();
          device.replug();
          break;
        case 1:
          device.emitGarbage(64);
          break;
        case 2:
          device.loseByteOfNextRecord(7);
          break;
        case 3:
          device.truncateNextRecord(9);
          break;
        case 4:
          device.silence(2s);
          back = faultAt + 2s;
          break;
        case 5:
        case 6:
          device.powerCycle();
          back = faultAt + kResetDuration;
          break;
        case 7:
          session.reset();
          break;
      }
      from = back;
      sched.runUntil(back + 6s);
      if (!firstClean) {
        state.SkipWithError("no clean sample after the fault");
        return;
      }
      worstMs = std::max(worstMs, toSeconds(*firstClean - back) * 1e3);
      const double expected = 6.0 * SamplePeriod{1355, 1}.rateHz();
      lostRecords = std::max(lostRecords, expected - static_cast<double>(clean));
    }
  }
  state.SetLabel(kNames[which]);
  state.counters["worst_recovery_ms"] = worstMs;
  state.counters["worst_records_missed"] = lostRecords;
}
BENCHMARK(BM_Recovery)->DenseRange(0, 7)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace director::glove

BENCHMARK_MAIN();
