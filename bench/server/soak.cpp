// SPDX-License-Identifier: MIT
/// @file
/// @brief The soak (issue 21): `director serve --emulate` on a rig, for minutes, while clients join
///        and leave, flood POLLs, connect and say nothing, and stall, and one steady 100 Hz stream
///        client measures what a user gets. Every second it samples the server's resident set, the
///        steady client's rate, misses and latency, and every device's rate, resets and losses from
///        the server's status lines; at the end, a summary.
///
///   bench_soak [--seconds S] [--rig FILE] [--csv FILE] [--quiet]
///
/// Not in CI. The 10-minute figure of docs/performance.md ("Soak") is
///   build/bin/bench_soak --seconds 600 --csv build/soak.csv
/// on a quiet machine (load below 1).
///
/// The abuse, every 60 s (a 30 s cycle when --seconds is below 120):
///   always   10 clients a second that connect and drop (most say HELLO,
///            a quarter say nothing, a tenth stop mid-HELLO), and two stream
///            clients at 100 Hz that read for 2 s and stall for 3 s
///   0-10 s   8 POLL floods (4 read the answers, 4 never read)
///   20-30 s  40 sockets that connect and never send a byte
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/runner.hpp"
#include "server/bms_client.hpp"
#include "tests/support/bms_abuse.hpp"
#include "tests/support/director_process.hpp"

using namespace director;
using namespace std::chrono_literals;

namespace {

struct Options {
  double seconds = 60;
  std::string rig = std::string(DIRECTOR_SOURCE_DIR) + "/scenarios/rig-thesis.yaml";
  std::string csv;
  bool quiet = false;
};

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--seconds" && more) {
      o.seconds = std::stod(argv[++i]);
    } else if (a == "--rig" && more) {
      o.rig = argv[++i];
    } else if (a == "--csv" && more) {
      o.csv = argv[++i];
    } else if (a == "--quiet") {
      o.quiet = true;
    } else {
      std::fprintf(stderr, "usage: bench_soak [--seconds S] [--rig FILE] [--csv FILE] [--quiet]\n");
      return std::nullopt;
    }
  }
  return o;
}

double percentile(std::vector<Duration> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return toSeconds(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) * 1e3;
}

/// One second of the soak.
struct Sample {
  double t = 0;
  double rssMiB = 0;
  std::uint64_t records = 0;  ///< steady client, this second
  std::uint64_t missed = 0;   ///< steady client, so far
  double p99Ms = 0;
  std::map<std::string, testing::ServeStatus> devices;
  std::string phase;
};

}  // namespace

int main(int argc, char** argv) {
  const auto options = parse(argc, argv);
  if (!options) return 2;
  testing::DirectorProcess serve({"--log-level", "error", "serve", "--rig", options->rig,
                                  "--emulate", "--listen", "127.0.0.1:0", "--status", "1"});
  const auto first = serve.readLine(10s);
  if (!first || first->rfind("listening 127.0.0.1:", 0) != 0) {
    std::fprintf(stderr, "bench_soak: director serve did not start (%s)\n",
                 first ? first->c_str() : "no output");
    return 1;
  }
  const auto port = static_cast<std::uint16_t>(std::stoi(first->substr(first->rfind(':') + 1)));
  // Every device streaming before the abuse starts (the Flock takes about 2.5 s).
  std::map<std::string, testing::ServeStatus> devices;
  const auto allUp = [&] {
    if (devices.size() < 4) return false;
    for (const auto& [name, d] : devices) {
      if (d.rateHz == 0) return false;
    }
    return true;
  };
  for (int i = 0; i < 400 && !allUp(); ++i) {
    const auto line = serve.readLine(10s);
    if (!line) break;
    if (const auto s = testing::parseServeStatus(*line)) devices[s->device] = *s;
  }

  io::RealtimeRunner runner;
  server::ClientOptions clientOptions;
  clientOptions.connect = "127.0.0.1:" + std::to_string(port);
  clientOptions.config = {body::kMaskAll, 100'000, bms::Mode::Stream};
  std::vector<Duration> latency;
  std::uint64_t records = 0;
  std::optional<Status> ended;
  Status status;
  auto steady =
      server::BodyModelClient::open(runner, clientOptions,
                                    {{},
                                     {},
                                     [&](const bms::BodySample& s) {
                                       ++records;
                                       latency.push_back(s.receivedAt - s.record.modelUpdatedAt);
                                     },
                                     [&](const Status& s) { ended = s; }},
                                    status);
  if (!steady) {
    std::fprintf(stderr, "bench_soak: %s\n", status.reason().c_str());
    return 1;
  }

  const std::size_t rssStart = testing::residentBytes(serve.pid());
  testing::Abuse background(port);
  background.churn(10);
  background.staller(100, 2000ms, 3000ms);
  background.staller(100, 2000ms, 3000ms);
  std::unique_ptr<testing::Abuse> burst;
  std::uint64_t burstConnections = 0;
  std::uint64_t burstPolls = 0;
  const auto endBurst = [&] {
    if (!burst) return;
    burst->stop();
    burstConnections += burst->counts.connections.load();
    burstPolls += burst->counts.pollsSent.load();
    burst.reset();
  };
  std::string lastPhase;
  const double cycle = options->seconds < 120 ? 30 : 60;
  std::vector<Sample> samples;
  std::ofstream csv;
  if (!options->csv.empty()) {
    csv.open(options->csv);
    csv << "t,phase,rss_mib,steady_records,steady_missed,steady_p99_ms";
    for (const char* d : {"flock", "glove-left", "glove-right", "eye"})
      csv << "," << d << "_hz," << d << "_resets," << d << "_lost";
    csv << "\n";
  }
  const Instant start = runner.now();
  std::uint64_t lastRecords = 0;
  std::size_t lastLatency = 0;
  for (int second = 1; second <= static_cast<int>(options->seconds) && !ended; ++second) {
    const double inCycle = std::fmod(second - 1, cycle);
    const std::string phase = inCycle < 10                    ? "flood"
                              : inCycle >= 20 && inCycle < 30 ? "silent"
                                                              : "churn+stall";
    if (phase != lastPhase) {
      endBurst();
      if (phase != "churn+stall") burst = std::make_unique<testing::Abuse>(port);
      if (phase == "flood") {
        for (int i = 0; i < 8; ++i) burst->flood(i % 2 == 0);
      } else if (phase == "silent") {
        burst->silent(40);
      }
      lastPhase = phase;
    }
    runner.runUntil([] { return false; }, start + std::chrono::seconds(second) - runner.now());
    while (const auto line = serve.readLine(0ms)) {
      if (const auto s = testing::parseServeStatus(*line)) devices[s->device] = *s;
    }
    Sample s;
    s.t = second;
    s.phase = phase;
    s.rssMiB = static_cast<double>(testing::residentBytes(serve.pid())) / (1 << 20);
    s.records = records - lastRecords;
    s.missed = steady->session().stats().recordsMissed;
    s.p99Ms = percentile(
        {latency.begin() + static_cast<std::ptrdiff_t>(lastLatency), latency.end()}, 0.99);
    s.devices = devices;
    lastRecords = records;
    lastLatency = latency.size();
    samples.push_back(s);
    if (!options->quiet) {
      std::printf("%4.0f s  %-11s rss %6.1f MiB  steady %3llu rec/s, missed %llu, p99 %6.2f ms ",
                  s.t, phase.c_str(), s.rssMiB, static_cast<unsigned long long>(s.records),
                  static_cast<unsigned long long>(s.missed), s.p99Ms);
      for (const auto& [name, d] : devices)
        std::printf(" %s %.0f Hz r%llu l%llu", name.c_str(), d.rateHz,
                    static_cast<unsigned long long>(d.resets),
                    static_cast<unsigned long long>(d.lost));
      std::printf("\n");
      std::fflush(stdout);
    }
    if (csv) {
      csv << s.t << "," << phase << "," << s.rssMiB << "," << s.records << "," << s.missed << ","
          << s.p99Ms;
      for (const char* d : {"flock", "glove-left", "glove-right", "eye"}) {
        const auto it = devices.find(d);
        if (it == devices.end()) {
          csv << ",,,";
        } else {
          csv << "," << it->second.rateHz << "," << it->second.resets << "," << it->second.lost;
        }
      }
      csv << "\n";
    }
  }
  endBurst();
  background.stop();
  const int exit = serve.stop(SIGINT);

  // The summary: the figures of docs/performance.md, "Soak".
  double rssMax = 0;
  std::uint64_t minRecords = ~0ULL;
  std::map<std::string, double> minRate;
  for (const auto& s : samples) {
    rssMax = std::max(rssMax, s.rssMiB);
    if (s.t > 2) minRecords = std::min(minRecords, s.records);
    for (const auto& [name, d] : s.devices) {
      if (s.t > 2)
        minRate[name] = minRate.count(name) ? std::min(minRate[name], d.rateHz) : d.rateHz;
    }
  }
  std::printf("\nsoak: %.0f s of director serve --emulate (%s)\n", options->seconds,
              options->rig.c_str());
  std::printf("  server RSS: %.1f MiB at start, %.1f MiB at most, %.1f MiB at the end\n",
              static_cast<double>(rssStart) / (1 << 20), rssMax,
              samples.empty() ? 0.0 : samples.back().rssMiB);
  std::printf(
      "  steady 100 Hz client: %llu records (lowest second %llu), %llu missed, latency "
      "median %.2f ms, p99 %.2f ms, max %.2f ms%s\n",
      static_cast<unsigned long long>(records),
      static_cast<unsigned long long>(minRecords == ~0ULL ? 0 : minRecords),
      static_cast<unsigned long long>(steady->session().stats().recordsMissed),
      percentile(latency, 0.5), percentile(latency, 0.99), percentile(latency, 1.0),
      ended ? (", ENDED: " + ended->reason()).c_str() : "");
  for (const auto& [name, d] : devices) {
    std::printf(
        "  %-11s lowest %.1f Hz in a second; %llu records, %llu resyncs, %llu resets, "
        "%llu lost\n",
        name.c_str(), minRate[name], static_cast<unsigned long long>(d.records),
        static_cast<unsigned long long>(d.resyncs), static_cast<unsigned long long>(d.resets),
        static_cast<unsigned long long>(d.lost));
  }
  std::printf(
      "  abusive clients: %llu connections, %llu POLLs flooded\n",
      static_cast<unsigned long long>(background.counts.connections.load() + burstConnections),
      static_cast<unsigned long long>(burstPolls));
  std::printf("  director serve exited %d\n", exit);
  return ended || exit != 0 ? 1 : 0;
}
