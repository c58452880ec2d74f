// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements ports.hpp: The serial ports a user can plug a device into, from sysfs.
#include "io/ports.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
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

std::optional<int> readInt(const fs::path& file, int base = 10) {
  const auto text = readAttribute(file);
  if (!text) return std::nullopt;
  std::string_view digits = *text;
  if (base == 16 && (digits.starts_with("0x") || digits.starts_with("0X"))) digits.remove_prefix(2);
  long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, base);
  if (ec != std::errc{} || digits.empty()) return std::nullopt;
  return static_cast<int>(value);
}

/// tty name -> the /dev/serial/by-id links that point at it.
std::map<std::string, std::vector<std::string>> byIdLinks(const fs::path& devRoot) {
  std::map<std::string, std::vector<std::string>> links;
  std::error_code error;
  const fs::path dir = devRoot / "serial" / "by-id";
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string target = linkName(entry.path());
    if (!target.empty()) links[target].push_back(entry.path().string());
  }
  for (auto& [tty, names] : links) std::sort(names.begin(), names.end());
  return links;
}

}  // namespace

std::string UsbId::describe() const {
  return "usb " + vendor + ":" + product + (serial.empty() ? "" : " serial " + serial);
}

bool SerialPortInfo::matches(const UsbId& id) const {
  if (!usbVendorId || !usbProductId) return false;
  if (*usbVendorId != id.vendor || *usbProductId != id.product) return false;
  return id.serial.empty() || serialNumber == id.serial;
}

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
  if (latencyTimerMs) {
    line += "  latency_timer " + std::to_string(*latencyTimerMs) + " ms";
    if (*latencyTimerMs > 1)
      line += " (up to " + std::to_string(*latencyTimerMs) + " ms per record)";
  }
  if (lowLatency) line += std::string("  low_latency ") + (*lowLatency ? "on" : "off");
  if (placeholder) line += "  [no UART detected]";
  for (const std::string& link : byId) line += "\n    " + link;
  return line;
}

std::vector<SerialPortInfo> listSerialPorts(const fs::path& sysfsRoot, const fs::path& devRoot,
                                            bool includePlaceholders) {
  std::vector<SerialPortInfo> ports;
  std::error_code error;
  auto byId = byIdLinks(devRoot);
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
    if (const auto timer = readLatencyTimer(sysfsRoot, info.name)) info.latencyTimerMs = timer->ms;
    // Serial-core ports show their flags (UPF_*, where UPF_LOW_LATENCY is
    // ASYNC_LOW_LATENCY) in sysfs.
    if (const auto flags = readInt(ttyDir / "flags", 16)) {
      info.lowLatency = (*flags & ASYNC_LOW_LATENCY) != 0;
    }
    if (auto it = byId.find(info.name); it != byId.end()) info.byId = it->second;
    ports.push_back(std::move(info));
  }
  std::sort(ports.begin(), ports.end(),
            [](const SerialPortInfo& a, const SerialPortInfo& b) { return a.name < b.name; });
  return ports;
}

std::optional<std::string> findUsbSerialPort(const UsbId& id, const fs::path& sysfsRoot,
                                             const fs::path& devRoot, Status& status) {
  const auto ports = listSerialPorts(sysfsRoot, devRoot);
  std::vector<const SerialPortInfo*> found;
  for (const SerialPortInfo& p : ports) {
    if (p.matches(id)) found.push_back(&p);
  }
  if (found.size() == 1) {
    status = Status::ok();
    return found.front()->device;
  }
  if (found.empty()) {
    std::string present;
    for (const SerialPortInfo& p : ports) {
      if (!p.usbVendorId) continue;
      present += (present.empty() ? "" : ", ") + p.device + " (usb " + *p.usbVendorId + ":" +
                 p.usbProductId.value_or("?") +
                 (p.serialNumber ? " serial " + *p.serialNumber : std::string()) + ")";
    }
    status = {Errc::IoError,
              "no USB-serial adapter " + id.describe() + " is plugged in (" +
                  (present.empty() ? std::string("none is") : "present: " + present) +
                  "; `director ports` lists them)"};
    return std::nullopt;
  }
  std::string names;
  for (const SerialPortInfo* p : found) {
    names += (names.empty() ? "" : ", ") + (p->byId.empty() ? p->device : p->byId.front());
  }
  status = {Errc::InvalidArgument,
            id.describe() + " matches " + std::to_string(found.size()) + " ports (" + names +
                "): " +
                (id.serial.empty() ? "add the serial number (usb:VID:PID:SERIAL) or "
                                   : std::string("a multi-port adapter: ")) +
                "name one by its /dev/serial/by-id path"};
  return std::nullopt;
}

std::string ttyNameOf(const fs::path& device) {
  std::error_code error;
  const fs::path real = fs::canonical(device, error);
  return error ? std::string{} : real.filename().string();
}

std::optional<LatencyTimer> readLatencyTimer(const fs::path& sysfsRoot,
                                             const std::string& ttyName) {
  if (ttyName.empty()) return std::nullopt;
  const fs::path file = sysfsRoot / "bus" / "usb-serial" / "devices" / ttyName / "latency_timer";
  const auto ms = readInt(file);
  if (!ms) return std::nullopt;
  return LatencyTimer{file, *ms};
}

int writeSysfs(const fs::path& file, const std::string& text) {
  // O_TRUNC as `echo 1 >` does: sysfs ignores it; a fixture file needs it.
  const int fd = ::open(file.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return errno;
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int error = n < 0 ? errno : 0;
  ::close(fd);
  return error;
}

LatencyTuning tuneLatencyTimer(const fs::path& sysfsRoot, const std::string& ttyName,
                               const std::string& device, const SysfsWriter& write) {
  LatencyTuning t;
  const auto timer = readLatencyTimer(sysfsRoot, ttyName);
  if (!timer) return t;
  t.beforeMs = t.afterMs = timer->ms;
  if (timer->ms <= 1) return t;
  std::string refused;
  if (const int error = write(timer->file, "1"); error == 0) {
    t.afterMs = readLatencyTimer(sysfsRoot, ttyName).value_or(*timer).ms;
    if (*t.afterMs <= 1) return t;
  } else {
    refused = " (writing 1 to it: " + std::string(std::strerror(error)) + ")";
  }
  const std::string ms = std::to_string(*t.afterMs);
  t.warning = device + ": the FTDI adapter's latency timer is " + ms +
              " ms, so it holds received bytes up to " + ms + " ms before the host sees them" +
              refused + ". Set 1 ms now, as root: echo 1 > " + timer->file.string() +
              "; for good, a udev rule in /etc/udev/rules.d/99-ftdi-latency.rules: " +
              std::string(kLatencyUdevRule) + " (then replug the adapter)";
  return t;
}

std::optional<bool> readLowLatencyFlag(const std::string& device) {
  const int fd = ::open(device.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  serial_struct info{};
  const bool ok = ::ioctl(fd, TIOCGSERIAL, &info) == 0;
  ::close(fd);
  if (!ok) return std::nullopt;
  return (info.flags & ASYNC_LOW_LATENCY) != 0;
}

}  // namespace director::io
