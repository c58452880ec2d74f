// SPDX-License-Identifier: MIT
/// @file
/// @brief The serial ports a user can plug a device into, from sysfs.
///
/// Linux lists every tty in /sys/class/tty; those with a `device` link are
/// backed by hardware. For each we report the /dev node, the kernel driver
/// (8250/16550 "serial", "ftdi_sio", "pl2303", "cp210x", "ch341",
/// "cdc_acm", ...) and, for USB-serial adapters, the USB vendor:product id,
/// manufacturer, product and serial number of the USB device above it.
/// sysfs is used rather than libusb because sysfs maps a USB device to its
/// /dev/tty* node directly; libusb sees USB devices but not which tty the
/// kernel made of them. Legacy 8250 ports the kernel reserves without
/// hardware behind them (sysfs `type` 0, "unknown") are left out unless
/// asked for.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace director::io {

struct SerialPortInfo {
  std::string device;  ///< "/dev/ttyUSB0"
  std::string name;    ///< "ttyUSB0"
  std::string driver;  ///< kernel driver, "" if none bound
  std::string
      subsystem;  ///< bus of the hardware: "usb", "usb-serial", "pnp", "pci", "platform", ...
  bool placeholder = false;  ///< an 8250 slot with no UART found (sysfs type 0)
  /// USB-serial adapters only.
  std::optional<std::string> usbVendorId;   ///< "0403"
  std::optional<std::string> usbProductId;  ///< "6001"
  std::optional<std::string> manufacturer;
  std::optional<std::string> product;
  std::optional<std::string> serialNumber;
  std::optional<std::string> usbPath;  ///< bus-port path, "1-1.2"

  /// One line for `director ports`.
  [[nodiscard]] std::string describe() const;
};

/// Lists serial ports from `sysfsRoot` (normally /sys), naming device nodes
/// under `devRoot` (normally /dev). Sorted by name. Placeholders are
/// included only with `includePlaceholders`.
[[nodiscard]] std::vector<SerialPortInfo> listSerialPorts(
    const std::filesystem::path& sysfsRoot = "/sys", const std::filesystem::path& devRoot = "/dev",
    bool includePlaceholders = false);

}  // namespace director::io
