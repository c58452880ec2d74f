// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer's frame stream under load: the emulated subject flapping its arms, its
///        body-model update at 60 Hz feeding the controller (body mapped, colour motion map on) and
///        the bee (flying), one viewer frame per update (the animation engine cycled synchronously
///        on it, thesis 3.3.3), sent to N browser-like WebSocket connections that read and parse
///        every frame (JSON, as a page does) on another thread.
///
///   bench_viewer [--seconds S] [--clients N] [--rate HZ]
///
/// Figures (docs/performance.md, § "Viewer stream (issue 17)"):
/// - update → written: the body-model update's instant to the completion of
///   each connection's WebSocket write (the frame handed to the kernel),
///   per frame per connection;
/// - update → parsed: to the client's JSON parse, same clock (CLOCK_MONOTONIC);
/// - publish: building and encoding one frame (figure, energy, creatures);
/// - frames/s each connection received, frames replaced (dropped) for it,
///   bytes per frame, the server thread's CPU per frame.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/body/kinematics.hpp"
#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/director/controller.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/scripted_subject.hpp"
#include "io/asio.hpp"

#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "server/viewer/live_feed.hpp"

using namespace director;
using namespace std::chrono_literals;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

namespace {

Duration threadCpu() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return std::chrono::seconds(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         std::chrono::microseconds(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

/// The sequence of a frame message, from its opening bytes.
std::uint64_t sequenceOf(const std::string& json) {
  const auto at = json.find("\"seq\":");
  std::uint64_t seq = 0;
  if (at != std::string::npos)
    std::from_chars(json.data() + at + 6, json.data() + std::min(json.size(), at + 30), seq);
  return seq;
}

/// A browser-like client: reads every message and parses it.
class Reader {
 public:
  Reader(boost::asio::io_context& context, std::uint16_t port) : ws_(context) {
    beast::get_lowest_layer(ws_).connect(
        tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/stream");
    read();
  }
  std::uint64_t frames = 0;
  std::uint64_t firstSeq = 0, lastSeq = 0;
  std::vector<double> parsedMs;  ///< update → parsed
  Instant firstAt{}, lastAt{};

 private:
  void read() {
    ws_.async_read(buffer_, [this](beast::error_code e, std::size_t) {
      if (e) return;
      const std::string text = beast::buffers_to_string(buffer_.data());
      buffer_.consume(buffer_.size());
      const auto j = nlohmann::json::parse(text, nullptr, false);
      const Instant now = io::monotonicNow();
      if (!j.is_discarded() && j.value("type", "") == "frame" && j["subject"].is_object()) {
        const double updated = j["subject"]["t"].get<double>();
        parsedMs.push_back((toSeconds(now) - updated) * 1e3);
        const auto seq = j["seq"].get<std::uint64_t>();
        if (frames == 0) {
          firstSeq = seq;
          firstAt = now;
        }
        lastSeq = seq;
        lastAt = now;
        ++frames;
      }
      read();
    });
  }
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
};

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  std::size_t clients = 10;
  double rateHz = 60.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds")
      seconds = std::stod(argv[i + 1]);
    else if (a == "--clients")
      clients = std::stoul(argv[i + 1]);
    else if (a == "--rate")
      rateHz = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_viewer [--seconds S] [--clients N] [--rate HZ]\n");
      return 2;
    }
  }

  io::RealtimeRunner runner;
  viewer::ViewerConfig config;
  config.web.root = DIRECTOR_WEB_ROOT;
  config.web.maxConnections = clients + 2;
  config.hello.title = "bench";
  viewer::ViewerServer view(runner, config);
  if (Status s = view.start(); !s) {
    std::fprintf(stderr, "%s\n", s.reason().c_str());
    return 1;
  }

  // The live system's pieces, as `director live` wires them.
  motion::MotionScript script;
  if (!motion::MotionScript::parse(*motion::builtinScriptText("flap-arms"), &script)) return 1;
  const motion::ScriptedSubject subject =
      motion::ScriptedSubject::nominal(body::defaultRig(), script, runner.now());
  creatures::Bee bee;
  control::InProcessBee link(bee);
  creatures::Animator animator;
  animator.add(bee);
  control::MasterController mc(runner, link);
  mc.attach(animator);
  viewer::LiveFeed feed(view, mc.segmenter());
  animator.setFrameSink([&](const creatures::AnimationFrame& f) { feed.onAnimationFrame(f); });
  const auto say = [&](const char* words) {
    control::Utterance u;
    u.words.push_back({words, runner.now(), runner.now()});
    u.start = u.end = runner.now();
    mc.onUtterance(u);
  };
  say("map the body");
  say("color motion map");
  (void)bee.execute("fly 100000 0.5 0.5 0.5 0.5");

  // Write completions, per frame sequence: when its body update was made.
  std::map<std::uint64_t, Instant> updatedAt;
  std::vector<double> writtenMs;
  std::vector<double> publishMs;
  std::uint64_t bytes = 0, writes = 0;
  view.web().setWriteObserver([&](viewer::ConnectionId, const viewer::Message& m, Instant written) {
    if (m->compare(0, 16, R"({"type":"frame",)") != 0) return;
    const auto it = updatedAt.find(sequenceOf(*m));
    if (it == updatedAt.end()) return;
    writtenMs.push_back(toSeconds(written - it->second) * 1e3);
    bytes += m->size();
    ++writes;
  });

  // The browser-like readers, on their own thread.
  boost::asio::io_context clientContext;
  std::vector<std::unique_ptr<Reader>> readers;
  std::thread clientThread;
  {
    // Connect first (the handshakes need the server running).
    std::atomic<bool> connected{false};
    clientThread = std::thread([&] {
      for (std::size_t i = 0; i < clients; ++i)
        readers.push_back(std::make_unique<Reader>(clientContext, view.port()));
      connected = true;
      auto work = boost::asio::make_work_guard(clientContext);
      clientContext.run();
    });
    runner.runUntil([&] { return connected.load(); }, 10s);
  }

  std::uint64_t sequence = 0;
  PeriodicTimer timer(runner);
  const Instant start = runner.now();
  timer.startHz(start, rateHz, [&](std::int64_t, Instant scheduled) {
    const Instant t = runner.now();
    const body::Posture p = subject.postureAt(t);
    body::BodyFrame f;
    body::fillFrame(body::canonicalPosture(p), subject.model().pose(p), f);
    f.sequence = ++sequence;
    f.updatedAt = t;  // the body-model update
    mc.onBodyFrame(f);
    feed.onBodyFrame(f);
    updatedAt[view.stats().framesPublished + 1] = t;
    animator.cycle(scheduled);  // → the frame sink → one viewer frame
    publishMs.push_back(toSeconds(runner.now() - t) * 1e3);
    if (updatedAt.size() > 4 * static_cast<std::size_t>(rateHz)) updatedAt.erase(updatedAt.begin());
  });
  const Duration cpu0 = threadCpu();
  runner.runUntil([] { return false; }, fromSeconds(seconds));
  const Duration cpu = threadCpu() - cpu0;
  timer.stop();
  runner.runUntil([] { return false; }, 200ms);  // last writes
  clientContext.stop();
  clientThread.join();

  const viewer::ViewerStats stats = view.stats();
  std::vector<double> rates, parsed;
  for (const auto& r : readers) {
    if (r->frames > 1)
      rates.push_back(static_cast<double>(r->frames - 1) / toSeconds(r->lastAt - r->firstAt));
    parsed.insert(parsed.end(), r->parsedMs.begin(), r->parsedMs.end());
  }
  double load[3] = {0, 0, 0};
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  std::printf(
      "viewer stream: %zu connections, %.0f frames/s for %.0f s (load average %.2f %.2f %.2f)\n",
      clients, rateHz, seconds, load[0], load[1], load[2]);
  std::printf("  frames published %llu, written %llu, replaced for slow readers %llu\n",
              static_cast<unsigned long long>(stats.framesPublished),
              static_cast<unsigned long long>(writes),
              static_cast<unsigned long long>(stats.web.latestReplaced));
  std::printf("  received per connection: min %.2f  median %.2f frames/s\n",
              rates.empty() ? 0 : *std::min_element(rates.begin(), rates.end()),
              quantile(rates, 0.5));
  std::printf("  bytes per frame %.0f\n",
              writes ? static_cast<double>(bytes) / static_cast<double>(writes) : 0.0);
  std::printf("  update -> written  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f ms  (n=%zu)\n",
              quantile(writtenMs, 0.5), quantile(writtenMs, 0.9), quantile(writtenMs, 0.99),
              quantile(writtenMs, 1.0), writtenMs.size());
  std::printf("  update -> parsed   p50 %.3f  p90 %.3f  p99 %.3f  max %.3f ms  (n=%zu)\n",
              quantile(parsed, 0.5), quantile(parsed, 0.9), quantile(parsed, 0.99),
              quantile(parsed, 1.0), parsed.size());
  std::printf(
      "  publish (figure, segmenter, creatures, encode, hand to %zu connections) p50 %.3f  p99 "
      "%.3f ms\n",
      clients, quantile(publishMs, 0.5), quantile(publishMs, 0.99));
  std::printf("  server thread CPU %.1f %% of a core, %.3f ms per frame\n",
              100.0 * toSeconds(cpu) / seconds,
              sequence ? toSeconds(cpu) * 1e3 / static_cast<double>(sequence) : 0.0);
  return 0;
}
