// SPDX-License-Identifier: MIT
/// @file
/// @brief Body Model Server latency and CPU: a 100 Hz synthetic body model publishes frames into a
///        BodyModelServer on one thread; N stream clients at 100 Hz receive them over loopback TCP
///        on another. For every record: latency = client receipt - frame publication (both
///        CLOCK_MONOTONIC). Server CPU is the server thread's own CPU time (RUSAGE_THREAD) over
///        the measured interval, as a share of one core. bench_server_latency [--seconds S]
///        [--clients 1,10,100] [--parts LA,RA,TOR] [--rate HZ] Figures go to docs/performance.md,
///        § "Body Model Server (issue 7)".
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <future>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/bms/values.hpp"
#include "server/bms_client.hpp"
#include "server/bms_server.hpp"
#include "tests/core/bms/synthetic.hpp"

using namespace director;
using namespace std::chrono_literals;

namespace {

Duration threadCpu() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return std::chrono::seconds(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         std::chrono::microseconds(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Result {
  std::size_t clients = 0;
  std::vector<Duration> latencies;
  std::uint64_t missed = 0;
  double serverCpu = 0;  ///< share of one core
  double clientCpu = 0;
};

double ms(Duration d) { return toSeconds(d) * 1e3; }

Result measure(std::size_t clientCount, body::PartMask mask, double rateHz, double seconds) {
  Result result;
  result.clients = clientCount;

  // The server side, on its own thread and runner.
  io::RealtimeRunner serverRunner;
  bms::FrameHub hub(bms::testing::testInfo());
  server::ServerConfig config;
  config.port = 0;
  config.maxClients = clientCount + 4;
  server::BodyModelServer server(serverRunner, hub, config);
  if (const Status s = server.start(); !s) {
    std::fprintf(stderr, "%s\n", s.reason().c_str());
    std::exit(1);
  }
  PeriodicTimer model(serverRunner);
  std::uint64_t sequence = 0;
  std::promise<Duration> cpuAtStart, cpuAtEnd;
  std::thread serverThread([&] { serverRunner.run(); });

  // The clients, on this thread.
  io::RealtimeRunner clientRunner;
  std::vector<std::unique_ptr<server::BodyModelClient>> clients;
  std::size_t welcomed = 0;
  std::atomic<bool> measuring{false};
  Instant measureFrom{};
  for (std::size_t i = 0; i < clientCount; ++i) {
    server::ClientOptions o;
    o.connect = "127.0.0.1:" + std::to_string(server.port());
    o.config = {mask, bms::toMilliHz(rateHz), bms::Mode::Stream};
    Status status;
    clients.push_back(server::BodyModelClient::open(
        clientRunner, o,
        {[&](const bms::Welcome&) { ++welcomed; }, {},
         [&](const bms::BodySample& s) {
           if (measuring && s.record.modelUpdatedAt >= measureFrom) {
             result.latencies.push_back(s.receivedAt - s.record.modelUpdatedAt);
           }
         },
         [](const Status& s) { std::fprintf(stderr, "client ended: %s\n", s.reason().c_str()); }},
        status));
  }
  if (!clientRunner.runUntil([&] { return welcomed == clientCount; }, 30s)) {
    std::fprintf(stderr, "only %zu of %zu clients connected\n", welcomed, clientCount);
    std::exit(1);
  }

  // Start the model: frames stamped with the instant they are published.
  serverRunner.postFromAnyThread([&] {
    model.startHz(serverRunner.now(), 100.0, [&](std::int64_t, Instant) {
      hub.publish(bms::testing::syntheticFrame(++sequence, serverRunner.now()));
    });
  });
  clientRunner.runUntil([] { return false; }, 1s);  // warm-up
  measureFrom = clientRunner.now();
  measuring = true;
  serverRunner.postFromAnyThread([&] { cpuAtStart.set_value(threadCpu()); });
  const Duration clientCpu0 = threadCpu();
  const Instant wall0 = clientRunner.now();
  clientRunner.runUntil([] { return false; }, fromSeconds(seconds));
  const Instant wall1 = clientRunner.now();
  const Duration clientCpu1 = threadCpu();
  serverRunner.postFromAnyThread([&] { cpuAtEnd.set_value(threadCpu()); });
  const Duration server0 = cpuAtStart.get_future().get();
  const Duration server1 = cpuAtEnd.get_future().get();
  measuring = false;
  result.serverCpu = toSeconds(server1 - server0) / toSeconds(wall1 - wall0);
  result.clientCpu = toSeconds(clientCpu1 - clientCpu0) / toSeconds(wall1 - wall0);
  for (const auto& c : clients) result.missed += c->session().stats().recordsMissed;

  for (auto& c : clients) c->close();
  clients.clear();
  serverRunner.postFromAnyThread([&] {
    model.stop();
    server.shutdown("bench over", [&] { serverRunner.stop(); });
  });
  serverThread.join();
  return result;
}

std::vector<std::size_t> parseList(const std::string& text) {
  std::vector<std::size_t> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoul(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  double rateHz = 100;
  std::vector<std::size_t> counts = {1, 10, 100};
  std::string parts = "LA,LH,RA,RH,EYE,HED,TOR";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--seconds") seconds = std::stod(argv[i + 1]);
    else if (flag == "--clients") counts = parseList(argv[i + 1]);
    else if (flag == "--parts") parts = argv[i + 1];
    else if (flag == "--rate") rateHz = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--seconds S] [--clients 1,10,100] [--parts LA,RA,TOR] [--rate HZ]\n", argv[0]);
      return 2;
    }
  }
  const auto mask = body::parsePartList(parts);
  if (!mask) return 2;
  std::printf("model 100 Hz, clients stream %s at %.0f Hz (%zu-byte records), %.0f s per row\n\n",
              bms::partList(*mask).c_str(), rateHz, 4 + 32 + 2 * body::fieldCount(*mask), seconds);
  std::printf("| clients | records | median | p99 | max | missed | server CPU | client CPU |\n");
  std::printf("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (std::size_t n : counts) {
    Result r = measure(n, *mask, rateHz, seconds);
    std::sort(r.latencies.begin(), r.latencies.end());
    const auto q = [&](double p) { return r.latencies[static_cast<std::size_t>(p * static_cast<double>(r.latencies.size() - 1))]; };
    if (r.latencies.empty()) {
      std::printf("| %zu | 0 | - | - | - | %llu | - | - |\n", n, static_cast<unsigned long long>(r.missed));
      continue;
    }
    std::printf("| %zu | %zu | %.3f ms | %.3f ms | %.3f ms | %llu | %.1f %% | %.1f %% |\n", n, r.latencies.size(),
                ms(q(0.5)), ms(q(0.99)), ms(r.latencies.back()), static_cast<unsigned long long>(r.missed),
                100 * r.serverCpu, 100 * r.clientCpu);
    std::fflush(stdout);
  }
  return 0;
}
