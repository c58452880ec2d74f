// SPDX-License-Identifier: MIT
/// @file
/// @brief A fake sysfs tree (and /dev) laid out as Linux 6.x does, for the port listing, USB
///        identity, latency-timer and hot-plug tests.
#pragma once

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace director::io::test {
namespace fs = std::filesystem;

class FakeSysfs : public ::testing::Test {
 protected:
  void SetUp() override {
    root = fs::temp_directory_path() / ("director-sysfs-" + std::to_string(::getpid()));
    dev = fs::temp_directory_path() / ("director-dev-" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::remove_all(dev);
    fs::create_directories(dev);
    fs::create_directories(root / "class" / "tty");
    for (const char* bus : {"usb", "usb-serial", "pnp", "serial-base", "platform"}) {
      fs::create_directories(root / "bus" / bus / "drivers");
    }
  }
  void TearDown() override {
    fs::remove_all(root);
    fs::remove_all(dev);
  }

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

  /// An FTDI adapter at USB path `usbPath` with serial `serial`, as ttyUSB<n>,
  /// with its latency timer, udev's by-id link and the /dev node.
  /// `nodeTarget`: make /dev/ttyUSB<n> a symlink to it (a pty slave a test
  /// opens) instead of a plain file.
  void ftdi(const std::string& usbPath, const std::string& serial, int n, int latencyMs = 16,
            const std::string& nodeTarget = {}) {
    const fs::path usb = node("pci0000:00/0000:00:14.0/usb1/" + usbPath, "usb", "usb");
    write(usb / "idVendor", "0403");
    write(usb / "idProduct", "6001");
    write(usb / "manufacturer", "FTDI");
    write(usb / "product", "FT232R USB UART");
    write(usb / "serial", serial);
    const std::string name = "ttyUSB" + std::to_string(n);
    node("pci0000:00/0000:00:14.0/usb1/" + usbPath + "/" + usbPath + ":1.0", "usb", "ftdi_sio");
    const fs::path port =
        node("pci0000:00/0000:00:14.0/usb1/" + usbPath + "/" + usbPath + ":1.0/" + name,
             "usb-serial", "ftdi_sio");
    write(port / "latency_timer", std::to_string(latencyMs));
    fs::create_directories(root / "bus" / "usb-serial" / "devices");
    fs::create_directory_symlink(port, root / "bus" / "usb-serial" / "devices" / name);
    tty(name, port);
    if (nodeTarget.empty()) {
      std::ofstream(dev / name).put('\0');
    } else {
      fs::create_symlink(nodeTarget, dev / name);
    }
    fs::create_directories(dev / "serial" / "by-id");
    fs::create_symlink("../../" + name, dev / "serial" / "by-id" /
                                            ("usb-FTDI_FT232R_USB_UART_" + serial + "-if00-port0"));
  }

  /// The adapter ftdi(usbPath, ..., n) made goes away, as the kernel and
  /// udev remove it: the node and its by-id link, then its sysfs entries.
  void unplug(const std::string& usbPath, int n) {
    const std::string name = "ttyUSB" + std::to_string(n);
    std::error_code ignored;
    for (const auto& link : fs::directory_iterator(dev / "serial" / "by-id", ignored)) {
      if (fs::read_symlink(link.path(), ignored).filename() == name) fs::remove(link.path());
    }
    fs::remove(dev / name);
    fs::remove(root / "class" / "tty" / name);
    fs::remove(root / "bus" / "usb-serial" / "devices" / name);
    fs::remove_all(root / "devices" / "pci0000:00" / "0000:00:14.0" / "usb1" / usbPath);
  }

  fs::path root;
  fs::path dev;
};

}  // namespace director::io::test
