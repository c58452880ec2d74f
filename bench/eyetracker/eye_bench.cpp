// SPDX-License-Identifier: MIT
/// @file
/// @brief Eye tracker benchmarks (figures in docs/performance.md): decode - bytes/s and records/s
///        of each decoder, by chunk size, on a clean stream and on random noise (the resync path);
///        session - the host session's cost per record (decode + sample + handler), fed directly
///        without a link; pair - wall time to run one virtual minute of driver <-> emulator over
///        SimWire (every byte a scheduled event).
#include <benchmark/benchmark.h>

#include "core/link/sim_wire.hpp"
#include "core/random.hpp"
#include "core/scheduler.hpp"
#include "drivers/eyetracker/session.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/eyetracker/raw_script.hpp"

namespace director::eye {
namespace {

constexpr int kRecords = 10'000;

bytes::Bytes iscanStream() {
  Rng rng(1);
  bytes::Bytes out;
  for (int k = 0; k < kRecords; ++k) {
    IscanPacket p;
    p.count = 4;
    for (int i = 0; i < 4; ++i) {
      auto w = static_cast<std::uint16_t>(rng.uniformInt(0, kIscanMaxWord));
      if (rng.chance(0.25)) w = static_cast<std::uint16_t>((w & 0xFF00) | 0x44);  // §2.8 edge case
      p.words[static_cast<std::size_t>(i)] = w;
    }
    encodeIscanPacket(p, out);
  }
  return out;
}

bytes::Bytes aslStream() {
  Rng rng(2);
  bytes::Bytes out;
  for (int k = 0; k < kRecords; ++k) {
    AslRecord r;
    for (const AslFieldInfo& f : kAslFields) {
      f.set(r, static_cast<std::int32_t>(rng.uniformInt(0, f.size == 2 ? 65535 : 255)));
    }
    encodeAslRecord(r, out);
  }
  return out;
}

bytes::Bytes noise(std::uint8_t sync) {
  Rng rng(3);
  bytes::Bytes out(kRecords * 10);
  for (auto& b : out) b = rng.chance(0.25) ? sync : rng.byte();
  return out;
}

template <class Decoder, class Frame>
void runDecode(benchmark::State& state, const bytes::Bytes& stream) {
  const auto chunk = static_cast<std::size_t>(state.range(0));
  std::vector<Frame> out;
  out.reserve(kRecords + 1);
  std::uint64_t records = 0;
  for (auto _ : state) {
    Decoder d;
    out.clear();
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      d.feed(bytes::ByteSpan(stream.data() + i, std::min(chunk, stream.size() - i)), out);
    }
    records += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["records/s"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}

void BM_IscanDecode(benchmark::State& state) {
  static const bytes::Bytes stream = iscanStream();
  runDecode<IscanDecoder, IscanFrame>(state, stream);
}
void BM_AslDecode(benchmark::State& state) {
  static const bytes::Bytes stream = aslStream();
  runDecode<AslDecoder, AslFrame>(state, stream);
}
void BM_IscanDecodeNoise(benchmark::State& state) {
  static const bytes::Bytes stream = noise(kIscanHeaderByte);
  runDecode<IscanDecoder, IscanFrame>(state, stream);
}
void BM_AslDecodeNoise(benchmark::State& state) {
  static const bytes::Bytes stream = noise(kAslSyncByte);
  runDecode<AslDecoder, AslFrame>(state, stream);
}
BENCHMARK(BM_IscanDecode)->Arg(1)->Arg(10)->Arg(4096);
BENCHMARK(BM_AslDecode)->Arg(1)->Arg(12)->Arg(4096);
BENCHMARK(BM_IscanDecodeNoise)->Arg(4096);
BENCHMARK(BM_AslDecodeNoise)->Arg(4096);

/// A host end whose receive handler the benchmark calls directly.
class DirectHostEnd final : public link::HostEnd {
 public:
  std::string name() const override { return "bench"; }
  link::Capabilities capabilities() const override { return {true, false, "bench"}; }
  void write(std::span<const std::uint8_t>) override {}
  Instant transmitIdleAt() const override { return kTimeZero; }
  void onReceive(link::ReceiveHandler handler) override { receive = std::move(handler); }
  void onHangup(link::HangupHandler) override {}
  void setReceiving(bool) override {}
  void close() override {}
  bool isOpen() const override { return true; }
  link::EndCounters counters() const override { return {}; }
  Status setLineSettings(const link::LineSettings& s) override {
    line = s;
    return Status::ok();
  }
  link::LineSettings lineSettings() const override { return line; }
  Status setRts(bool) override { return {Errc::Unsupported, "bench"}; }
  Status setDtr(bool) override { return {Errc::Unsupported, "bench"}; }
  link::ModemControl modemControl() const override { return {}; }
  std::optional<link::ModemStatus> modemStatus() const override { return std::nullopt; }
  Status flushInput() override { return Status::ok(); }

  link::ReceiveHandler receive;
  link::LineSettings line;
};

void BM_SessionPerRecord(benchmark::State& state) {
  const auto protocol = static_cast<EyeProtocol>(state.range(0));
  static const bytes::Bytes iscan = iscanStream();
  static const bytes::Bytes asl = aslStream();
  const bytes::Bytes& stream = protocol == EyeProtocol::Iscan ? iscan : asl;
  const std::size_t length = protocol == EyeProtocol::Iscan ? 10 : kAslRecordLength;
  VirtualScheduler sched;
  DirectHostEnd host;
  SessionConfig config;
  config.protocol = protocol;
  Session session(sched, host, config);
  double sum = 0;
  session.onSample([&sum](const EyeSample& s) {
    if (const auto g = s.gazeSignal()) sum += g->h;
  });
  (void)session.start();
  std::size_t at = 0;
  for (auto _ : state) {
    // One record as one read, as a serial port delivers it at 60 Hz.
    host.receive(bytes::ByteSpan(stream.data() + at, length), kTimeZero);
    at += length;
    if (at + length > stream.size()) at = 0;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SessionPerRecord)
    ->Arg(static_cast<int>(EyeProtocol::Iscan))
    ->Arg(static_cast<int>(EyeProtocol::Asl));

void BM_PairVirtualMinute(benchmark::State& state) {
  const auto protocol = static_cast<EyeProtocol>(state.range(0));
  static const RawEyeScript script = *RawEyeScript::parse(defaultRawEyeScript(), nullptr);
  std::uint64_t samples = 0;
  for (auto _ : state) {
    VirtualScheduler sched;
    link::SimWireConfig wc;
    wc.device = defaultLineSettings(protocol);
    link::SimWire wire(sched, wc);
    ScriptedEyeSource source(script);
    EyeDeviceConfig dc;
    dc.protocol = protocol;
    EyeDevice device(sched, wire.device(), source, dc);
    SessionConfig sc;
    sc.protocol = protocol;
    Session session(sched, wire.host(), sc);
    (void)device.powerOn();
    (void)session.start();
    sched.runUntil(kTimeZero + 60s);
    samples += session.counters().records;
  }
  state.counters["virtual s/s"] = benchmark::Counter(60.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["samples"] =
      static_cast<double>(samples) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PairVirtualMinute)
    ->Arg(static_cast<int>(EyeProtocol::Iscan))
    ->Arg(static_cast<int>(EyeProtocol::Asl))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace director::eye

BENCHMARK_MAIN();
