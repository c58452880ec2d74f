// SPDX-License-Identifier: MIT
/// @file
/// @brief The RFC 2217 codec's CPU cost (core/link/rfc2217.hpp): a Flock stream (every byte value,
///        so 0xFF is doubled once in 256) encoded by the server and decoded by the client, in 1 KiB
///        reads; and one SET-CONTROL request with its answer. Instruction counts are
///        load-independent: valgrind --tool=callgrind build/bin/bench_links
///        --benchmark_filter=Rfc2217 ...
#include <benchmark/benchmark.h>

#include <vector>

#include "core/link/rfc2217.hpp"

namespace director {
namespace {

std::vector<std::uint8_t> everyValue(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7);
  return v;
}

void BM_Rfc2217EncodeData(benchmark::State& state) {
  link::rfc2217::ServerProtocol server;
  const auto data = everyValue(1024);
  std::vector<std::uint8_t> wire;
  for (auto _ : state) {
    wire.clear();
    server.encodeData(data, wire);
    benchmark::DoNotOptimize(wire.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Rfc2217EncodeData);

void BM_Rfc2217DecodeData(benchmark::State& state) {
  link::rfc2217::ClientProtocol client;
  link::rfc2217::ServerProtocol server;
  std::vector<std::uint8_t> wire;
  server.encodeData(everyValue(1024), wire);
  std::vector<link::rfc2217::ClientProtocol::Event> events;
  std::vector<std::uint8_t> answers;
  for (auto _ : state) {
    events.clear();
    client.receive(wire, events, answers);
    benchmark::DoNotOptimize(events.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 1024));
}
BENCHMARK(BM_Rfc2217DecodeData);

void BM_Rfc2217ControlRoundTrip(benchmark::State& state) {
  link::rfc2217::ClientProtocol client;
  link::rfc2217::ServerProtocol server;
  std::vector<std::uint8_t> toServer, toClient;
  std::vector<link::rfc2217::ServerProtocol::Event> atServer;
  std::vector<link::rfc2217::ClientProtocol::Event> atClient;
  for (auto _ : state) {
    toServer.clear();
    toClient.clear();
    atServer.clear();
    atClient.clear();
    client.send(link::rfc2217::setControl(link::rfc2217::control::kRtsOn), toServer);
    server.receive(toServer, atServer, toClient);
    server.reply(link::rfc2217::Command::SetControl, {link::rfc2217::control::kRtsOn}, toClient);
    client.receive(toClient, atClient, toServer);
    benchmark::DoNotOptimize(atClient.data());
  }
}
BENCHMARK(BM_Rfc2217ControlRoundTrip);

}  // namespace
}  // namespace director
