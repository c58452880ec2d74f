// SPDX-License-Identifier: MIT
/// @file
/// @brief `director ports` parsing against a fake sysfs tree laid out as Linux 6.x does: an FTDI
///        adapter (ttyUSB), a CDC-ACM board (ttyACM), a PNP 16550 behind the serial-base bus, an
///        empty 8250 slot, and a virtual console.
#include "io/ports.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>

namespace director::io {
namespace {
namespace fs = std::filesystem;

class FakeSysfs : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::temp_directory_path() / ("director-sysfs-" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "class" / "tty");
    for (const char* bus : {"usb", "usb-serial", "pnp", "serial-base", "platform"}) {
      fs::create_directories(root / "bus" / bus / "drivers");
    }
  }
  void TearDown() override { fs::remove_all(root); }

  void write(const fs::path& file, const std::string& text) {
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text << "\n";
  }
  /// A device node with its subsystem and (optionally) driver links.
  fs::path node(const fs::path& path, const std::string& subsystem,
                const std::string& driver = {}) {
    const fs::path dir = root / "devices" / path;
    fs::create_directories(dir);
    fs::create_directory_symlink(root / "bus" / subsystem, dir / "subsystem");
    if (!driver.empty()) {
      fs::create_directories(root / "bus" / subsystem / "drivers" / driver);
      fs::create_directory_symlink(root / "bus" / subsystem / "drivers" / driver, dir / "driver");
    }
    return dir;
  }
  /// The tty class entry for `name`, its device link pointing at `device`.
  void tty(const std::string& name, const fs::path& device, const std::string& type = {}) {
    const fs::path dir = device / "tty" / name;
    fs::create_directories(dir);
    fs::create_directory_symlink(device, dir / "device");
    if (!type.empty()) write(dir / "type", type);
    fs::create_directory_symlink(dir, root / "class" / "tty" / name);
  }

  fs::path root;
};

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

TEST_F(FakeSysfs, NoPortsIsAnEmptyList) {
  EXPECT_TRUE(listSerialPorts(root, "/dev").empty());
  EXPECT_TRUE(listSerialPorts(root / "missing", "/dev").empty());
}

}  // namespace
}  // namespace director::io
