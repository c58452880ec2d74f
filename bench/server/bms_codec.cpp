// SPDX-License-Identifier: MIT
/// @file
/// @brief Throughput of the BMS codec: quantising a frame, encoding a DATA record of all seven
///        parts, and decoding a stream of them.
#include <benchmark/benchmark.h>

#include "core/bms/values.hpp"
#include "core/bms/wire.hpp"
#include "tests/core/bms/synthetic.hpp"

namespace {

using namespace director;

bms::DataRecord allParts() {
  bms::DataRecord r;
  r.mask = body::kMaskAll;
  r.frameSequence = r.recordSequence = 1;
  bms::quantizeFrame(bms::testing::syntheticFrame(1, Instant{}), r.mask, r.values);
  return r;
}

void QuantizeFrame(benchmark::State& state) {
  const auto frame = bms::testing::syntheticFrame(7, Instant{});
  std::vector<std::int16_t> out;
  for (auto _ : state) {
    bms::quantizeFrame(frame, body::kMaskAll, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(QuantizeFrame);

void EncodeData(benchmark::State& state) {
  const auto record = allParts();
  bytes::Bytes out;
  for (auto _ : state) {
    out.clear();
    bms::encode(out, record);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * out.size()));
}
BENCHMARK(EncodeData);

void DecodeDataStream(benchmark::State& state) {
  bytes::Bytes stream;
  for (int i = 0; i < 100; ++i) bms::encode(stream, allParts());
  for (auto _ : state) {
    bms::ClientSideDecoder decoder;
    decoder.feed(stream);
    bms::ServerMessage m;
    int n = 0;
    while (decoder.next(m) == bms::ClientSideDecoder::Step::Message) ++n;
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(DecodeDataStream);

}  // namespace

BENCHMARK_MAIN();
