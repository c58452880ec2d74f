// SPDX-License-Identifier: MIT
/// @file
/// @brief Ring 3: the emulated tracker on a real pty, the driver session on the pty slave through
///        the serial-port host end, on the wall clock. 60 Hz for 10 s with no record lost and the
///        rate within 1 %.
#include <gtest/gtest.h>

#include "drivers/eyetracker/session.hpp"
#include "emulators/eyetracker/device.hpp"
#include "emulators/eyetracker/raw_script.hpp"
#include "io/link_spec.hpp"
#include "io/runner.hpp"

namespace director::eye {
namespace {

struct PtyRig {
  explicit PtyRig(EyeProtocol protocol) {
    EyeDeviceConfig dc;
    dc.protocol = protocol;
    const link::LineSettings line = defaultLineSettings(protocol);
    Status status;
    pty = io::openDeviceLink(runner, *io::LinkSpec::parse("pty"), line, status);
    if (!pty) {
      ADD_FAILURE() << status.toString();
      return;
    }
    host = io::openHostLink(runner, *io::LinkSpec::parse(pty->path()), line, status);
    if (!host) {
      ADD_FAILURE() << status.toString();
      return;
    }
    EXPECT_TRUE(runner.runUntil([this] { return pty->hostAttached(); }, 2s));
    // Power on with the host attached: an ASL tracker streams at once, and
    // bytes written into an unattached pty are discarded.
    source = std::make_unique<ScriptedEyeSource>(
        *RawEyeScript::parse(defaultRawEyeScript(), nullptr), runner.now());
    device = std::make_unique<EyeDevice>(runner, pty->device(), *source, dc);
    device->onRecordSent([this](const SentRecord& r) { sent.push_back(r); });
    EXPECT_TRUE(device->powerOn());
    SessionConfig sc;
    sc.protocol = protocol;
    session = std::make_unique<Session>(runner, *host, sc);
    session->onSample([this](const EyeSample& s) { samples.push_back(s); });
    EXPECT_TRUE(session->start());
  }

  /// Runs until `n` samples arrived, then stops the stream and waits until
  /// every record the device sent has arrived (or the deadline passes).
  void collect(std::size_t n, Duration timeout) {
    ASSERT_TRUE(runner.runUntil([&] { return samples.size() >= n; }, timeout))
        << samples.size() << " samples";
    if (device->config().protocol == EyeProtocol::Iscan) {
      ASSERT_TRUE(session->stop());
      ASSERT_TRUE(runner.runUntil([&] { return !device->outputOn(); }, 2s));
    } else {
      device->powerOff();  // ASL takes no stop command
    }
    EXPECT_TRUE(runner.runUntil([&] { return samples.size() >= sent.size(); }, 2s))
        << samples.size() << " of " << sent.size();
  }

  io::RealtimeRunner runner;
  std::unique_ptr<io::DeviceLink> pty;
  std::unique_ptr<ScriptedEyeSource> source;
  std::unique_ptr<EyeDevice> device;
  std::unique_ptr<link::HostEnd> host;
  std::unique_ptr<Session> session;
  std::vector<SentRecord> sent;
  std::vector<EyeSample> samples;
};

void expectNoLossAndRate(const PtyRig& rig, double rateHz) {
  ASSERT_EQ(rig.samples.size(), rig.sent.size());
  for (std::size_t i = 0; i < rig.samples.size(); ++i) {
    ASSERT_EQ(rig.samples[i].raw, rig.sent[i].record) << i;
    // Never earlier than its record was measured (real instants, one clock).
    ASSERT_GE(rig.samples[i].timing.firstByte, rig.sent[i].measured) << i;
  }
  const auto c = rig.session->protocolCounters();
  EXPECT_EQ(c.decoder.resyncs, 0u);
  EXPECT_EQ(c.decoder.bytesDiscarded, 0u);
  EXPECT_EQ(c.watchdogExpiries, 0u);
  EXPECT_EQ(c.framesMissed, 0u);
  EXPECT_EQ(rig.device->counters().fieldsSkippedLineBusy, 0u);
  // Rate from the hosts's own arrival instants of the first header byte.
  const double span =
      toSeconds(rig.samples.back().timing.firstByte - rig.samples.front().timing.firstByte);
  const double measured = static_cast<double>(rig.samples.size() - 1) / span;
  EXPECT_NEAR(measured, rateHz, rateHz * 0.01) << measured << " Hz";
}

TEST(EyeRealtime, IscanAt60HzForTenSecondsOverAPtyLosesNothing) {
  PtyRig rig(EyeProtocol::Iscan);
  ASSERT_TRUE(rig.session);
  rig.collect(601, 15s);  // 10 s of records after the first
  expectNoLossAndRate(rig, 60.0);
  // Every blink of the script (4.40 s) came through as loss of track.
  EXPECT_GE(rig.session->protocolCounters().trackLosses, 1u);
}

TEST(EyeRealtime, AslAt60HzForFiveSecondsOverAPtyLosesNothing) {
  PtyRig rig(EyeProtocol::Asl);
  ASSERT_TRUE(rig.session);
  rig.collect(301, 10s);
  expectNoLossAndRate(rig, 60.0);
}

}  // namespace
}  // namespace director::eye
