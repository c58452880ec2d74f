// SPDX-License-Identifier: MIT
/// @file
/// @brief USB-serial hot-plug: `director ports --watch`'s logic on a fake sysfs tree and /dev, with
///        inotify seeing the fake /dev change; and usb: link specs resolving to the tty an adapter
///        has now.
#include "io/port_watch.hpp"

#include <gtest/gtest.h>

#include "io/link_spec.hpp"
#include "io/pty.hpp"
#include "tests/io/fake_sysfs.hpp"
#include "tests/io/io_test_support.hpp"

namespace director::io {
namespace {

using test::FakeSysfs;

SerialPortInfo port(const std::string& device, const std::string& serial) {
  SerialPortInfo p;
  p.device = device;
  p.name = device.substr(device.rfind('/') + 1);
  p.driver = "ftdi_sio";
  p.usbVendorId = "0403";
  p.usbProductId = "6001";
  p.serialNumber = serial;
  return p;
}

TEST(PortDiff, ArrivalsDeparturesAndANodeReusedByAnotherAdapter) {
  const std::vector<SerialPortInfo> before = {port("/dev/ttyUSB0", "A"), port("/dev/ttyUSB1", "B")};
  const std::vector<SerialPortInfo> after = {port("/dev/ttyUSB0", "C"), port("/dev/ttyUSB2", "B")};
  const auto events = diffPorts(before, after);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, PortEvent::Kind::Departed);
  EXPECT_EQ(events[0].port.serialNumber, "A");
  EXPECT_EQ(events[1].kind, PortEvent::Kind::Departed);
  EXPECT_EQ(events[1].port.device, "/dev/ttyUSB1");
  EXPECT_EQ(events[2].kind, PortEvent::Kind::Arrived);
  EXPECT_EQ(events[2].port.serialNumber, "C");
  EXPECT_EQ(events[3].kind, PortEvent::Kind::Arrived);
  EXPECT_EQ(events[3].port.device, "/dev/ttyUSB2");
  EXPECT_TRUE(diffPorts(after, after).empty());
  EXPECT_EQ(events[3].describe().rfind("arrived /dev/ttyUSB2  driver ftdi_sio", 0), 0U);
}

class PortWatchTest : public FakeSysfs {
 protected:
  RealtimeRunner runner;
  std::vector<PortEvent> events;
  std::unique_ptr<PortWatcher> watch() {
    PortWatchOptions o;
    o.sysfsRoot = root;
    o.devRoot = dev;
    o.settle = std::chrono::milliseconds(20);
    auto w = std::make_unique<PortWatcher>(runner, o,
                                           [this](const PortEvent& e) { events.push_back(e); });
    const Status s = w->start();
    EXPECT_TRUE(s) << s.toString();
    return w;
  }
};

TEST_F(PortWatchTest, SeesAdaptersArriveAndDepartThroughDev) {
  ftdi("1-1", "A50285BI", 0);
  auto watcher = watch();
  ASSERT_EQ(watcher->ports().size(), 1U);
  // The first adapter of a boot made /dev/serial/by-id; a second arrives.
  ftdi("1-2", "A7004XYZ", 1, 16);
  ASSERT_TRUE(runner.runUntil([&] { return !events.empty(); }, 2s));
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, PortEvent::Kind::Arrived);
  EXPECT_EQ(events[0].port.device, (dev / "ttyUSB1").string());
  EXPECT_EQ(events[0].port.serialNumber, "A7004XYZ");
  EXPECT_EQ(events[0].port.latencyTimerMs, 16);
  ASSERT_EQ(events[0].port.byId.size(), 1U);  // the link was there once the directory settled
  unplug("1-1", 0);
  ASSERT_TRUE(runner.runUntil([&] { return events.size() >= 2; }, 2s));
  EXPECT_EQ(events[1].kind, PortEvent::Kind::Departed);
  EXPECT_EQ(events[1].port.serialNumber, "A50285BI");
  EXPECT_EQ(watcher->ports().size(), 1U);
}

TEST_F(PortWatchTest, WatchesByIdWhenItAppearsLater) {
  auto watcher = watch();  // no adapter yet: no /dev/serial at all
  EXPECT_TRUE(watcher->ports().empty());
  ftdi("1-1", "A50285BI", 0);
  ASSERT_TRUE(runner.runUntil([&] { return !events.empty(); }, 2s));
  EXPECT_EQ(events[0].kind, PortEvent::Kind::Arrived);
  unplug("1-1", 0);
  ASSERT_TRUE(runner.runUntil([&] { return events.size() >= 2; }, 2s));
  EXPECT_EQ(events[1].kind, PortEvent::Kind::Departed);
}

TEST_F(PortWatchTest, UsbLinkSpecOpensTheTtyTheAdapterHasNow) {
  // The "adapter" is a pty whose slave the fake /dev/ttyUSB3 points at.
  Status status;
  auto pty = PtyDeviceLink::open(runner, link::serial8N1(115200), {}, {}, status);
  ASSERT_TRUE(pty) << status.toString();
  ftdi("1-4", "FT9ZZ", 3, 16, pty->slavePath());
  HostLinkOptions options;
  options.sysfsRoot = root;
  options.devRoot = dev;
  std::string error;
  const auto spec = LinkSpec::parse("usb:0403:6001:FT9ZZ", &error);
  ASSERT_TRUE(spec) << error;
  auto host = openHostLink(runner, *spec, link::serial8N1(115200), status, options);
  ASSERT_TRUE(host) << status.toString();
  EXPECT_EQ(host->name(), (dev / "ttyUSB3").string());
  ASSERT_TRUE(runner.runUntil([&] { return pty->hostAttached(); }, 2s));
  // Unplugged: the spec names nothing any more.
  host.reset();
  unplug("1-4", 3);
  EXPECT_FALSE(openHostLink(runner, *spec, link::serial8N1(115200), status, options));
  EXPECT_NE(status.reason().find("is plugged in"), std::string::npos) << status.reason();
}

}  // namespace
}  // namespace director::io
