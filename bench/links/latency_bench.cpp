// SPDX-License-Identifier: MIT
/// @file
/// @brief Real-time figures: pty round-trip latency (host writes one byte, the device end echoes
///        it, the host receives it), the same over RFC 2217 on loopback (our client, our server on
///        a thread of its own) with the time a SET-CONTROL RTS takes to be answered, and
///        RealtimeRunner timer lateness at 100 Hz and 1 kHz. Prints median, p90, p99 and max.
///
///   build/bin/bench_link_latency [ROUND_TRIPS] [SECONDS_PER_RATE]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <future>
#include <thread>

#include "io/pty.hpp"
#include "io/rfc2217.hpp"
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

/// The client waits for its server's answers inside its calls, so the
/// server has a runner and a thread of its own.
int rfc2217RoundTrips(int count, std::uint32_t baud) {
  const auto settings = link::serial8N1(baud);
  io::RealtimeRunner serverRunner;
  std::unique_ptr<io::Rfc2217DeviceLink> server;
  std::promise<std::uint16_t> port;
  std::thread serverThread([&] {
    Status status;
    server = io::Rfc2217DeviceLink::listen(serverRunner, "127.0.0.1", 0, settings, {}, status);
    if (!server) {
      port.set_value(0);
      return;
    }
    server->device().onReceive(
        [&](std::span<const std::uint8_t> b, Instant) { server->device().write(b); });
    port.set_value(server->port());
    serverRunner.run();
    server.reset();
  });
  const std::uint16_t p = port.get_future().get();
  int rc = 1;
  if (p != 0) {
    io::RealtimeRunner runner;
    Status status;
    auto client = io::Rfc2217HostEnd::connect(runner, "127.0.0.1", p, settings, status);
    if (client) {
      std::vector<Duration> samples;
      Instant sentAt{};
      const std::uint8_t probe = 0xFF;  // doubled both ways
      client->onReceive([&](std::span<const std::uint8_t>, Instant at) {
        samples.push_back(at - sentAt);
        if (static_cast<int>(samples.size()) < count) {
          sentAt = runner.now();
          client->write(std::span<const std::uint8_t>(&probe, 1));
        }
      });
      sentAt = runner.now();
      client->write(std::span<const std::uint8_t>(&probe, 1));
      if (runner.runUntil([&] { return static_cast<int>(samples.size()) >= count; }, 120s)) {
        report(("rfc2217 round trip, 1 byte @" + std::to_string(baud)).c_str(), samples);
        std::vector<Duration> rts;
        for (int i = 0; i < count / 10; ++i) {
          const Instant t0 = runner.now();
          if (!client->setRts(i % 2 == 0)) break;
          rts.push_back(runner.now() - t0);
        }
        if (!rts.empty()) report("rfc2217 SET-CONTROL RTS answered", rts);
        rc = rts.size() == static_cast<std::size_t>(count / 10) ? 0 : 1;
      }
    } else {
      std::fprintf(stderr, "%s\n", status.toString().c_str());
    }
  }
  serverRunner.postFromAnyThread([&] { serverRunner.stop(); });
  serverThread.join();
  return rc;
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
  failed |= director::rfc2217RoundTrips(roundTrips / 10, 4000000);
  failed |= director::timerLateness(100.0, seconds);
  failed |= director::timerLateness(1000.0, seconds);
  return failed;
}
