// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the host session against the emulated glove over real ptys and the wall clock
///        (label realtime): the thesis rig's two gloves at 85 Hz for 10 s with no record lost and
///        the rate within 1 %, and `director emulate glove` driven as a user drives it.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/director_process.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "drivers/cyberglove/session.hpp"
#include "emulators/cyberglove/device.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"

namespace director::glove {
namespace {

struct RealGlove {
  RealGlove(io::RealtimeRunner& runner, Hand hand, std::uint8_t sensors) {
    Status status;
    const auto line = link::serial8N1(115200);
    device = io::openDeviceLink(runner, io::LinkSpec{io::LinkSpec::Kind::Pty}, line, status);
    EXPECT_TRUE(device) << status.toString();
    source = ConstantSource::uniform(static_cast<std::uint8_t>(hand == Hand::Left ? 60 : 90));
    DeviceConfig dc;
    dc.sensors = sensors;
    dc.hand = hand;
    model = std::make_unique<GloveDevice>(runner, device->device(), source, dc);
    host = io::openHostLink(runner, *io::LinkSpec::parse("serial:" + device->path()), line, status);
    EXPECT_TRUE(host) << status.toString();
    SessionConfig sc;
    sc.name = std::string("glove-") + std::string(handName(hand));
    sc.expectedHand = hand;
    session = std::make_unique<Session>(runner, *host, sc);
    session->onSample([this](const Sample& s) { samples.push_back(s); });
  }
  ~RealGlove() {
    session.reset();
    host.reset();
    model.reset();
  }
  ConstantSource source;
  std::unique_ptr<io::DeviceLink> device;
  std::unique_ptr<GloveDevice> model;
  std::unique_ptr<link::HostEnd> host;
  std::unique_ptr<Session> session;
  std::vector<Sample> samples;
};

TEST(GloveRealtime, TwoGlovesAt85HzOverPtysFor10Seconds) {
  io::RealtimeRunner runner;
  RealGlove left(runner, Hand::Left, 18);
  RealGlove right(runner, Hand::Right, 22);
  ASSERT_TRUE(left.device && left.host && right.device && right.host);
  EXPECT_TRUE(left.session->start());
  EXPECT_TRUE(right.session->start());
  ASSERT_TRUE(runner.runUntil(
      [&] {
        return left.session->protocolState() == SessionState::Streaming &&
               right.session->protocolState() == SessionState::Streaming && !left.samples.empty() &&
               !right.samples.empty();
      },
      5s));
  const Instant begin = runner.now();
  runner.runUntil([&] { return runner.now() >= begin + 10s; }, 11s);
  EXPECT_TRUE(left.session->stop());
  EXPECT_TRUE(right.session->stop());
  ASSERT_TRUE(runner.runUntil(
      [&] {
        return left.session->protocolState() == SessionState::Ready &&
               right.session->protocolState() == SessionState::Ready;
      },
      3s));
  for (RealGlove* g : {&left, &right}) {
    SCOPED_TRACE(g->session->config().name);
    // No record lost: every record the glove sent became a sample.
    EXPECT_EQ(g->session->counters().records, g->model->counters().records);
    EXPECT_EQ(g->session->counters().bytesDiscarded, 0u);
    EXPECT_EQ(g->session->counters().reinitialisations, 0u);
    EXPECT_EQ(g->samples.back().hand, g == &left ? Hand::Left : Hand::Right);
    EXPECT_EQ(g->samples.back().raw[0], g == &left ? 60 : 90);
    // Rate at the host, from arrival instants: within 1 % of T's 85.018 Hz.
    ASSERT_GT(g->samples.size(), 800u)
        << g->model->counters().records << " records, " << g->session->counters().reinitialisations
        << " reinits, "
        << toSeconds(g->samples.back().timing.lastByte - g->samples.front().timing.lastByte)
        << " s";
    const double seconds =
        toSeconds(g->samples.back().timing.lastByte - g->samples.front().timing.lastByte);
    const double rate = static_cast<double>(g->samples.size() - 1) / seconds;
    const double expected = SamplePeriod{1355, 1}.rateHz();
    EXPECT_NEAR(rate, expected, expected * 0.01) << rate << " Hz over " << seconds << " s";
    for (std::size_t i = 0; i < g->samples.size(); ++i) ASSERT_EQ(g->samples[i].sequence, i);
  }
}

#ifdef DIRECTOR_BINARY
using Director = testing::DirectorProcess;

TEST(GloveRealtime, DirectorEmulateGloveServesAScriptedGloveUntilSigterm) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("glove-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto script = dir / "fist.txt";
  {
    std::ofstream f(script);
    f << "# thumb rotation ramps 10 -> 200 and back every second\n"
         "columns thumb_rotation\nrepeat\n0 10\n0.5 200\n1 10\n";
  }
  const auto linkPath = dir / "glove-left";
  Director emu({"--log-level", "warn", "emulate", "glove", "--hand", "left", "--sensors", "22",
                "--link", "pty:" + linkPath.string(), "--raw-motion", script.string(), "--fault",
                "unplug@1.2", "--fault", "replug@1.6"});
  const std::string line = emu.readLine(10s).value_or("");
  ASSERT_EQ(line, "link glove-left " + linkPath.string());

  io::RealtimeRunner runner;
  Status status;
  auto host = io::openHostLink(runner, *io::LinkSpec::parse("serial:" + linkPath.string()),
                               link::serial8N1(115200), status);
  ASSERT_TRUE(host) << status.toString();
  SessionConfig sc;
  sc.expectedHand = Hand::Left;
  Session session(runner, *host, sc);
  std::vector<Sample> samples;
  std::vector<device::Event> events;
  session.onSample([&](const Sample& s) { samples.push_back(s); });
  session.onEvent([&](const device::Event& e) { events.push_back(e); });
  EXPECT_TRUE(session.start());
  ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= 200; }, 8s));
  EXPECT_EQ(session.info().sensors, 22);
  EXPECT_EQ(session.info().hand, Hand::Left);
  int lo = 255, hi = 0;
  for (const Sample& s : samples) {
    if (!s.plugged()) continue;
    lo = std::min<int>(lo, s.raw[0]);
    hi = std::max<int>(hi, s.raw[0]);
    EXPECT_EQ(s.raw[1], 128);  // not a column: the default
  }
  EXPECT_LE(lo, 30);
  EXPECT_GE(hi, 180);
  // The scheduled unplug happened while we watched (the emulator started
  // its clock before the session's 0.3 s of initialisation).
  ASSERT_TRUE(runner.runUntil(
      [&] {
        return std::any_of(events.begin(), events.end(), [](const device::Event& e) {
          return is(e, EventCode::GlovePlugged);
        });
      },
      5s));
  EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const device::Event& e) {
    return is(e, EventCode::GloveUnplugged);
  }));
  EXPECT_EQ(emu.stop(SIGTERM), 0);
  std::filesystem::remove_all(dir);
}

TEST(GloveRealtime, DirectorEmulateGloveRefusesBadInput) {
  for (std::vector<std::string> args :
       {std::vector<std::string>{"emulate", "glove", "--sensors", "20"},
        std::vector<std::string>{"emulate", "glove", "--fault", "explode@1"},
        std::vector<std::string>{"emulate", "glove", "--link", "carrier-pigeon"}}) {
    EXPECT_EQ(Director(args).wait(), 2) << args.back();
  }
}
#endif

}  // namespace
}  // namespace director::glove
