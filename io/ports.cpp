// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements ports.hpp: The serial ports a user can plug a device into, from sysfs.
#include "io/ports.hpp"

#include <algorithm>
#include <fstream>
#include <system_error>

namespace director::io {
namespace fs = std::filesystem;
namespace {

std::optional<std::string> readAttribute(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\n' || line.back() == ' ' || line.back() == '\r'))
    line.pop_back();
  return line;
}

/// The last component of what a sysfs symlink points at ("" if none).
std::string linkName(const fs::path& link) {
  std::error_code error;
  const fs::path target = fs::read_symlink(link, error);
  return error ? std::string{} : target.filename().string();
}

}  // namespace

std::string SerialPortInfo::describe() const {
  std::string line = device + "  driver " + (driver.empty() ? "(none)" : driver);
  if (usbVendorId && usbProductId) {
    line += "  usb " + *usbVendorId + ":" + *usbProductId;
    if (manufacturer) line += "  \"" + *manufacturer + "\"";
    if (product) line += "  \"" + *product + "\"";
    if (serialNumber) line += "  serial " + *serialNumber;
    if (usbPath) line += "  at " + *usbPath;
  } else if (!subsystem.empty()) {
    line += "  (" + subsystem + ")";
  }
  if (placeholder) line += "  [no UART detected]";
  return line;
}

std::vector<SerialPortInfo> listSerialPorts(const fs::path& sysfsRoot, const fs::path& devRoot,
                                            bool includePlaceholders) {
  std::vector<SerialPortInfo> ports;
  std::error_code error;
  const fs::path classDir = sysfsRoot / "class" / "tty";
  for (const fs::directory_entry& entry : fs::directory_iterator(classDir, error)) {
    const fs::path ttyDir = entry.path();
    const fs::path deviceLink = ttyDir / "device";
    if (!fs::exists(deviceLink, error)) continue;  // virtual terminals, ptys, consoles
    SerialPortInfo info;
    info.name = ttyDir.filename().string();
    info.device = (devRoot / info.name).string();
    if (const auto type = readAttribute(ttyDir / "type")) info.placeholder = *type == "0";
    if (info.placeholder && !includePlaceholders) continue;

    // Walk up from the tty's device to the first node with a driver that is
    // not the kernel's serial core ("serial-base" ports and controllers
    // since Linux 6.5); that is the hardware and its driver.
    fs::path node = fs::canonical(deviceLink, error);
    if (error) continue;
    const fs::path devicesRoot = fs::canonical(sysfsRoot / "devices", error);
    for (fs::path at = node; !at.empty() && at != devicesRoot && at != at.root_path();
         at = at.parent_path()) {
      const std::string subsystem = linkName(at / "subsystem");
      if (subsystem == "serial-base" || subsystem.empty()) continue;
      info.subsystem = subsystem;
      info.driver = linkName(at / "driver");
      node = at;
      break;
    }
    // USB: the tty hangs off a usb-serial port (ttyUSB) or a USB interface
    // (ttyACM); the USB device with idVendor is the nearest ancestor that has
    // one.
    if (info.subsystem == "usb" || info.subsystem == "usb-serial") {
      for (fs::path at = node; !at.empty() && at != devicesRoot && at != at.root_path();
           at = at.parent_path()) {
        if (auto vendor = readAttribute(at / "idVendor")) {
          info.usbVendorId = vendor;
          info.usbProductId = readAttribute(at / "idProduct");
          info.manufacturer = readAttribute(at / "manufacturer");
          info.product = readAttribute(at / "product");
          info.serialNumber = readAttribute(at / "serial");
          info.usbPath = at.filename().string();
          break;
        }
      }
    }
    ports.push_back(std::move(info));
  }
  std::sort(ports.begin(), ports.end(),
            [](const SerialPortInfo& a, const SerialPortInfo& b) { return a.name < b.name; });
  return ports;
}

}  // namespace director::io
