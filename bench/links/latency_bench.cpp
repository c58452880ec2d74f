// SPDX-License-Identifier: MIT
/// @file
/// @brief Real-time figures: pty round-trip latency (host writes one byte, the device end echoes
///        it, the host receives it) and RealtimeRunner timer lateness at 100 Hz and 1 kHz. Prints
///        median, p90, p99 and max. build/bin/bench_link_latency [ROUND_TRIPS] [SECONDS_PER_RATE]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/pty.hpp"
#include "io/serial_port.hpp"

namespace director {
namespace {

void report(const char* what, std::vector<Duration> samples) {
  std::sort(samples.begin(), samples.end());
  auto at = [&](double p) {
    return samples[static_cast<std::size_t>(p * static_cast<double>(samples.size() - 1))];
  };
  std::printf("%-34s n=%-6zu median %-10s p90 %-10s p99 %-10s max %s\n", what, samples.size(),
              formatDuration(at(0.5)).c_str(), formatDuration(at(0.9)).c_str(),
              formatDuration(at(0.99)).c_str(), formatDuration(samples.back()).c_str());
}

int ptyRoundTrips(int count, std::uint32_t baud) {
  io::RealtimeRunner runner;
  const auto settings = link::serial8N1(baud);
  Status status;
  io::DeviceLinkOptions options;
  options.waitForReconnect = false;
  auto pty = io::PtyDeviceLink::open(runner, settings, {}, options, status);
  if (!pty) return std::fprintf(stderr, "%s\n", status.toString().c_str()), 1;
  auto host = io::SerialPortHostEnd::open(runner, pty->path(), settings, status);
  if (!host) return std::fprintf(stderr, "%s\n", status.toString().c_str()), 1;
  if (!runner.runUntil([&] { return pty->hostAttached(); }, 2s)) return 1;

  pty->device().onReceive(
      [&](std::span<const std::uint8_t> b, Instant) { pty->device().write(b); });
  std::vector<Duration> samples;
  samples.reserve(static_cast<std::size_t>(count));
  Instant sentAt{};
  const std::uint8_t probe = 0x5A;
  host->onReceive([&](std::span<const std::uint8_t>, Instant at) {
    samples.push_back(at - sentAt);
    if (static_cast<int>(samples.size()) < count) {
      sentAt = runner.now();
      host->write(std::span<const std::uint8_t>(&probe, 1));
    }
  });
  sentAt = runner.now();
  host->write(std::span<const std::uint8_t>(&probe, 1));
  if (!runner.runUntil([&] { return static_cast<int>(samples.size()) >= count; }, 120s)) {
    std::fprintf(stderr, "round trips stalled after %zu\n", samples.size());
    return 1;
  }
  const std::string what = "pty round trip, 1 byte @" + std::to_string(baud);
  report(what.c_str(), samples);
  // Two characters on the line (one each way) are part of every round trip.
  std::printf("%-34s (of which line time: 2 x %s)\n", "",
              formatDuration(settings.characterTime()).c_str());
  return 0;
}

int timerLateness(double hz, double seconds) {
  io::RealtimeRunner runner;
  PeriodicTimer timer(runner);
  const auto ticks = static_cast<std::int64_t>(hz * seconds);
  std::vector<Duration> lateness;
  lateness.reserve(static_cast<std::size_t>(ticks));
  timer.startHz(runner.now() + 10ms, hz, [&](std::int64_t k, Instant scheduled) {
    lateness.push_back(runner.now() - scheduled);
    if (k + 1 == ticks) timer.stop();
  });
  runner.runUntil([&] { return !timer.running(); }, fromSeconds(seconds * 2 + 5));
  char what[64];
  std::snprintf(what, sizeof what, "timer lateness @ %g Hz", hz);
  report(what, lateness);
  std::printf("%-34s ticks %lld of %lld, late (> 1 period) %lld\n", "",
              static_cast<long long>(timer.ticks()), static_cast<long long>(ticks),
              static_cast<long long>(timer.lateTicks()));
  return timer.ticks() == ticks ? 0 : 1;
}

}  // namespace
}  // namespace director

int main(int argc, char** argv) {
  const int roundTrips = argc > 1 ? std::atoi(argv[1]) : 10000;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  int failed = 0;
  failed |= director::ptyRoundTrips(roundTrips, 4000000);
  failed |= director::ptyRoundTrips(roundTrips / 10, 115200);
  failed |= director::timerLateness(100.0, seconds);
  failed |= director::timerLateness(1000.0, seconds);
  return failed;
}
