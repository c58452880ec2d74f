// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3, end to end: a glove whose USB-serial adapter is pulled out for 2 s while
///        `director serve`'s engine (LiveRig) reads it. The "adapter" is a pty under a
///        /dev/serial/by-id style symlink; it goes away (the host's reads fail, the symlink is
///        removed) and comes back as another pty under the same name, the emulated glove still
///        powered behind it. The driver reports the hang-up, keeps its state, and resumes by itself
///        once the port is back: one reconnection, counted and reported.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "core/motion/scripted_subject.hpp"
#include "emulators/cyberglove/device.hpp"
#include "io/pty.hpp"
#include "rig/live/live_rig.hpp"

namespace director::rig {
namespace {
namespace fs = std::filesystem;

std::uint64_t records(LiveRig& live) {
  return live.layer().status("glove-right").counters.records;
}

TEST(LiveReconnect, AGloveWhoseAdapterGoesFor2sResumesByItself) {
  io::RealtimeRunner runner;
  const fs::path root =
      fs::temp_directory_path() / ("director-reconnect-" + std::to_string(::getpid()));
  const fs::path byId = root / "serial" / "by-id";
  fs::remove_all(root);
  fs::create_directories(byId);
  const std::string port = (byId / "usb-Immersion_CyberGlove_Right_G0042-if00-port0").string();

  Status status;
  auto adapter = io::PtyDeviceLink::open(runner, link::serial8N1(115200), port, {}, status);
  ASSERT_TRUE(adapter) << status.toString();
  glove::ConstantSource source = glove::ConstantSource::uniform(90);
  glove::DeviceConfig dc;
  dc.sensors = 18;
  dc.hand = glove::Hand::Right;
  glove::GloveDevice glove(runner, adapter->device(), source, dc);

  RigFile rig;
  ASSERT_TRUE(parseRigFile(
      "name: reconnect\ngloves:\n  - {side: right, link: \"serial:" + port + "\", rate_hz: 85}\n",
      "reconnect.yaml", &rig));
  const auto calibration = body::SubjectCalibration::nominal(rig.body);
  const motion::ScriptedSubject subject(rig.body, calibration, motion::idleMotion(), kTimeZero);
  LiveRigOptions options;
  options.serve = false;
  LiveRig live(runner, rig, subject, calibration, options);
  std::vector<device::Event> events;
  ASSERT_TRUE(live.start());
  live.layer().onDeviceEvent([&](const device::Event& e) { events.push_back(e); });
  ASSERT_TRUE(runner.runUntil([&] { return records(live) >= 40; }, 10s))
      << "the glove never streamed";

  // Pulled out for 2 s.
  const Instant unplugged = runner.now();
  adapter->unplugFor(2s);
  auto seen = [&](device::EventKind kind) {
    return std::find_if(events.begin(), events.end(),
                        [&](const device::Event& e) { return e.kind == kind; }) != events.end();
  };
  ASSERT_TRUE(runner.runUntil([&] { return seen(device::EventKind::Disconnected); }, 2s));
  const std::uint64_t before = records(live);
  // Nothing comes while it is out; then it resumes by itself.
  ASSERT_TRUE(runner.runUntil([&] { return seen(device::EventKind::Reconnected); }, 6s))
      << "the port did not come back";
  const Duration away = runner.now() - unplugged;
  EXPECT_GE(away, 2s);
  EXPECT_LT(away, 4s) << "inotify should see the symlink come back at once";
  ASSERT_TRUE(runner.runUntil([&] { return records(live) >= before + 40; }, 10s))
      << "no records after the reconnection";

  const DeviceStatus st = live.layer().status("glove-right");
  EXPECT_EQ(st.counters.reconnections, 1U);
  EXPECT_EQ(st.deviceState, device::State::Running);
  // The driver's counters went on across the unplug (it kept its state).
  EXPECT_GT(st.counters.records, before);
  const auto disconnected = std::find_if(events.begin(), events.end(), [](const device::Event& e) {
    return e.kind == device::EventKind::Disconnected;
  });
  EXPECT_EQ(disconnected->device, "glove-right");
  EXPECT_NE(disconnected->text.find(port), std::string::npos) << disconnected->text;
  live.stop();
  fs::remove_all(root);
}

}  // namespace
}  // namespace director::rig
