// SPDX-License-Identifier: MIT
/// @file
/// @brief `director ports` parsing against a fake sysfs tree laid out as Linux 6.x does: an FTDI
///        adapter (ttyUSB), a CDC-ACM board (ttyACM), a PNP 16550 behind the serial-base bus, an
///        empty 8250 slot, and a virtual console; udev's /dev/serial/by-id links; FTDI latency
///        timers; finding an adapter by its USB identity (usb: link specs).
#include "io/ports.hpp"

#include <gtest/gtest.h>

#include <cerrno>

#include "tests/io/fake_sysfs.hpp"

namespace director::io {
namespace {
namespace fs = std::filesystem;
using test::FakeSysfs;

TEST_F(FakeSysfs, ListsUsbSerialAcmAndPnpPortsWithTheirIdentity) {
  const fs::path ftdi = node("pci0000:00/0000:00:14.0/usb1/1-1", "usb", "usb");
  write(ftdi / "idVendor", "0403");
  write(ftdi / "idProduct", "6001");
  write(ftdi / "manufacturer", "FTDI");
  write(ftdi / "product", "FT232R USB UART");
  write(ftdi / "serial", "A50285BI");
  node("pci0000:00/0000:00:14.0/usb1/1-1/1-1:1.0", "usb", "ftdi_sio");
  const fs::path usbSerial =
      node("pci0000:00/0000:00:14.0/usb1/1-1/1-1:1.0/ttyUSB0", "usb-serial", "ftdi_sio");
  tty("ttyUSB0", usbSerial);

  const fs::path arduino = node("pci0000:00/0000:00:14.0/usb1/1-2", "usb", "usb");
  write(arduino / "idVendor", "2341");
  write(arduino / "idProduct", "0043");
  write(arduino / "product", "Arduino Uno");
  const fs::path acm = node("pci0000:00/0000:00:14.0/usb1/1-2/1-2:1.0", "usb", "cdc_acm");
  tty("ttyACM0", acm);

  node("pnp0/00:00", "pnp", "serial");
  node("pnp0/00:00/00:00:0", "serial-base", "ctrl");
  const fs::path port = node("pnp0/00:00/00:00:0/00:00:0.0", "serial-base", "port");
  tty("ttyS0", port, "4");

  node("platform/serial8250", "platform", "serial8250");
  node("platform/serial8250/serial8250:0", "serial-base", "ctrl");
  const fs::path empty =
      node("platform/serial8250/serial8250:0/serial8250:0.1", "serial-base", "port");
  tty("ttyS1", empty, "0");

  fs::create_directories(root / "devices" / "virtual" / "tty" / "tty0");
  fs::create_directory_symlink(root / "devices" / "virtual" / "tty" / "tty0",
                               root / "class" / "tty" / "tty0");

  const auto ports = listSerialPorts(root, "/dev");
  ASSERT_EQ(ports.size(), 3u);
  EXPECT_EQ(ports[0].device, "/dev/ttyACM0");
  EXPECT_EQ(ports[0].driver, "cdc_acm");
  EXPECT_EQ(ports[0].usbVendorId, "2341");
  EXPECT_EQ(ports[0].usbProductId, "0043");
  EXPECT_EQ(ports[0].product, "Arduino Uno");
  EXPECT_EQ(ports[0].manufacturer, std::nullopt);
  EXPECT_EQ(ports[0].serialNumber, std::nullopt);

  EXPECT_EQ(ports[1].device, "/dev/ttyS0");
  EXPECT_EQ(ports[1].driver, "serial");
  EXPECT_EQ(ports[1].subsystem, "pnp");
  EXPECT_EQ(ports[1].usbVendorId, std::nullopt);

  EXPECT_EQ(ports[2].device, "/dev/ttyUSB0");
  EXPECT_EQ(ports[2].driver, "ftdi_sio");
  EXPECT_EQ(ports[2].subsystem, "usb-serial");
  EXPECT_EQ(ports[2].usbVendorId, "0403");
  EXPECT_EQ(ports[2].usbProductId, "6001");
  EXPECT_EQ(ports[2].manufacturer, "FTDI");
  EXPECT_EQ(ports[2].product, "FT232R USB UART");
  EXPECT_EQ(ports[2].serialNumber, "A50285BI");
  EXPECT_EQ(ports[2].usbPath, "1-1");
  EXPECT_EQ(ports[2].describe(),
            "/dev/ttyUSB0  driver ftdi_sio  usb 0403:6001  \"FTDI\"  \"FT232R USB UART\"  serial "
            "A50285BI  at 1-1");

  const auto all = listSerialPorts(root, "/dev", true);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[2].device, "/dev/ttyS1");
  EXPECT_TRUE(all[2].placeholder);
  EXPECT_EQ(all[2].driver, "serial8250");
}

TEST_F(FakeSysfs, ShowsByIdNamesLatencyTimersAndLowLatencyFlags) {
  ftdi("1-1", "A50285BI", 0, 16);
  ftdi("1-2", "A7004XYZ", 1, 1);
  node("pnp0/00:00", "pnp", "serial");
  const fs::path uart = node("pnp0/00:00/00:00:0.0", "serial-base", "port");
  tty("ttyS0", uart, "4");
  write(root / "class" / "tty" / "ttyS0" / "flags", "0x10002040");  // UPF_LOW_LATENCY: 0x2000

  const auto ports = listSerialPorts(root, dev);
  ASSERT_EQ(ports.size(), 3U);
  EXPECT_EQ(ports[0].name, "ttyS0");
  EXPECT_EQ(ports[0].lowLatency, true);
  EXPECT_EQ(ports[0].latencyTimerMs, std::nullopt);
  EXPECT_EQ(ports[1].latencyTimerMs, 16);
  EXPECT_EQ(ports[1].lowLatency, std::nullopt);  // USB-serial: only by opening it
  ASSERT_EQ(ports[1].byId.size(), 1U);
  EXPECT_EQ(ports[1].byId[0],
            (dev / "serial" / "by-id" / "usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0").string());
  EXPECT_EQ(ports[2].latencyTimerMs, 1);
  EXPECT_EQ(ports[1].describe(),
            dev.string() +
                "/ttyUSB0  driver ftdi_sio  usb 0403:6001  \"FTDI\"  \"FT232R USB UART\"  serial "
                "A50285BI  at 1-1  latency_timer 16 ms (up to 16 ms per record)\n    " +
                ports[1].byId[0]);
  EXPECT_NE(ports[0].describe().find("low_latency on"), std::string::npos);
}

TEST_F(FakeSysfs, FindsAnAdapterByItsUsbIdentity) {
  ftdi("1-1", "A50285BI", 0);
  ftdi("1-2", "A7004XYZ", 1);
  Status status;
  EXPECT_EQ(findUsbSerialPort({"0403", "6001", "A7004XYZ"}, root, dev, status),
            (dev / "ttyUSB1").string());
  EXPECT_TRUE(status);
  // Two FT232Rs: the serial number must say which.
  EXPECT_EQ(findUsbSerialPort({"0403", "6001", ""}, root, dev, status), std::nullopt);
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("matches 2 ports"), std::string::npos) << status.reason();
  EXPECT_NE(status.reason().find("usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0"),
            std::string::npos);
  EXPECT_NE(status.reason().find("add the serial number"), std::string::npos);
  // Not plugged in: say what is.
  EXPECT_EQ(findUsbSerialPort({"067b", "2303", ""}, root, dev, status), std::nullopt);
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_NE(status.reason().find("no USB-serial adapter usb 067b:2303 is plugged in"),
            std::string::npos)
      << status.reason();
  EXPECT_NE(status.reason().find("serial A50285BI"), std::string::npos);
}

TEST_F(FakeSysfs, LatencyTimerIsSetTo1msOrTheFixIsShown) {
  ftdi("1-1", "A50285BI", 0, 16);
  // Writable (root, or a udev rule that made it so): set, and read back.
  LatencyTuning t = tuneLatencyTimer(root, "ttyUSB0", "/dev/ttyUSB0");
  EXPECT_EQ(t.beforeMs, 16);
  EXPECT_EQ(t.afterMs, 1);
  EXPECT_TRUE(t.warning.empty()) << t.warning;
  // Refused (no root, no rule): a warning with the one-off command and the rule.
  write(root / "bus" / "usb-serial" / "devices" / "ttyUSB0" / "latency_timer", "16");
  const SysfsWriter refuse = [](const fs::path&, const std::string&) { return EACCES; };
  t = tuneLatencyTimer(root, "ttyUSB0", "/dev/ttyUSB0", refuse);
  EXPECT_EQ(t.afterMs, 16);
  EXPECT_NE(t.warning.find("/dev/ttyUSB0: the FTDI adapter's latency timer is 16 ms"),
            std::string::npos)
      << t.warning;
  EXPECT_NE(t.warning.find("Permission denied"), std::string::npos);
  EXPECT_NE(t.warning.find("echo 1 > " +
                           (root / "bus/usb-serial/devices/ttyUSB0/latency_timer").string()),
            std::string::npos);
  EXPECT_NE(t.warning.find(std::string(kLatencyUdevRule)), std::string::npos);
  // Already 1 ms, or no latency timer at all: nothing to do.
  write(root / "bus" / "usb-serial" / "devices" / "ttyUSB0" / "latency_timer", "1");
  t = tuneLatencyTimer(root, "ttyUSB0", "/dev/ttyUSB0", refuse);
  EXPECT_EQ(t.afterMs, 1);
  EXPECT_TRUE(t.warning.empty());
  t = tuneLatencyTimer(root, "ttyACM0", "/dev/ttyACM0", refuse);
  EXPECT_EQ(t.beforeMs, std::nullopt);
  EXPECT_TRUE(t.warning.empty());
}

TEST_F(FakeSysfs, NoPortsIsAnEmptyList) {
  EXPECT_TRUE(listSerialPorts(root, "/dev").empty());
  EXPECT_TRUE(listSerialPorts(root / "missing", "/dev").empty());
}

}  // namespace
}  // namespace director::io
