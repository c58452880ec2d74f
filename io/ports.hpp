// SPDX-License-Identifier: MIT
/// @file
/// @brief The serial ports a user can plug a device into, from sysfs: what
///        each is, which USB adapter it belongs to, its stable names, and
///        how long the adapter holds received bytes back.
///
/// Linux lists every tty in /sys/class/tty; those with a `device` link are
/// backed by hardware. For each we report the /dev node, the kernel driver
/// (8250/16550 "serial", "ftdi_sio", "pl2303", "cp210x", "ch341",
/// "cdc_acm", ...), for USB-serial adapters the USB vendor:product id,
/// manufacturer, product and serial number of the USB device above it, the
/// names udev made for it under /dev/serial/by-id, and, for FTDI adapters,
/// the latency timer. sysfs is used rather than libusb because sysfs maps a
/// USB device to its /dev/tty* node directly; libusb sees USB devices but
/// not which tty the kernel made of them. Legacy 8250 ports the kernel
/// reserves without hardware behind them (sysfs `type` 0, "unknown") are
/// left out unless asked for.
///
/// **Latency (docs/links.md § Adapter latency).** An FTDI chip sends what
/// it has received to the host when 62 bytes wait or when its latency
/// timer expires, 16 ms by default: a 13-byte Flock record can wait up to
/// 16 ms in the adapter. ftdi_sio exposes the timer as
/// /sys/bus/usb-serial/devices/<tty>/latency_timer (milliseconds, 1..255;
/// writable by root, or by a udev rule) and sets it to 1 ms itself while
/// the port's ASYNC_LOW_LATENCY flag is set (TIOCSSERIAL, which any user
/// who may open the port may do). Serial-core ports (8250/16550) show that
/// flag in sysfs (`flags`); for USB-serial ports it is read by opening the
/// port (`readLowLatencyFlag`), which raises DTR and RTS.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace director::io {

/// A USB-serial adapter by its identity: lower-case hex ids as sysfs
/// writes them, and the serial number ("" matches any).
struct UsbId {
  std::string vendor;   ///< "0403"
  std::string product;  ///< "6001"
  std::string serial;   ///< "A50285BI", or ""
  friend bool operator==(const UsbId&, const UsbId&) = default;
  /// "usb 0403:6001 serial A50285BI".
  [[nodiscard]] std::string describe() const;
};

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
  /// udev's stable names for it: /dev/serial/by-id/usb-FTDI_..._A50285BI-if00-port0.
  std::vector<std::string> byId;
  /// FTDI adapters: the latency timer in ms (sysfs latency_timer).
  std::optional<int> latencyTimerMs;
  /// ASYNC_LOW_LATENCY, where it is known without opening the port (the
  /// sysfs `flags` of serial-core ports) or was read by opening it.
  std::optional<bool> lowLatency;

  /// Whether this is the adapter `id` names.
  [[nodiscard]] bool matches(const UsbId& id) const;
  /// One line for `director ports`.
  [[nodiscard]] std::string describe() const;
};

/// Lists serial ports from `sysfsRoot` (normally /sys), naming device nodes
/// and by-id links under `devRoot` (normally /dev). Sorted by name.
/// Placeholders are included only with `includePlaceholders`.
[[nodiscard]] std::vector<SerialPortInfo> listSerialPorts(
    const std::filesystem::path& sysfsRoot = "/sys", const std::filesystem::path& devRoot = "/dev",
    bool includePlaceholders = false);

/// The device node of the one port `id` names. nullopt with the reason in
/// `status` when no such adapter is plugged in (the present ones listed) or
/// when several match (their by-id names listed: add the serial number, or
/// name one by its /dev/serial/by-id path).
[[nodiscard]] std::optional<std::string> findUsbSerialPort(const UsbId& id,
                                                           const std::filesystem::path& sysfsRoot,
                                                           const std::filesystem::path& devRoot,
                                                           Status& status);

/// The tty name a device path opens, through symlinks (/dev/serial/by-id/x
/// -> "ttyUSB0"); "" if it is not a file.
[[nodiscard]] std::string ttyNameOf(const std::filesystem::path& device);

/// An adapter's latency timer file.
struct LatencyTimer {
  std::filesystem::path file;  ///< /sys/bus/usb-serial/devices/ttyUSB0/latency_timer
  int ms = 0;
};
/// nullopt when the port has none (not an FTDI adapter).
[[nodiscard]] std::optional<LatencyTimer> readLatencyTimer(const std::filesystem::path& sysfsRoot,
                                                           const std::string& ttyName);

/// Writes a sysfs attribute; an errno value on failure (EACCES without root
/// or a udev rule). Injected in tests, where root may write anything.
using SysfsWriter = std::function<int(const std::filesystem::path& file, const std::string& text)>;
[[nodiscard]] int writeSysfs(const std::filesystem::path& file, const std::string& text);

/// The udev rule that sets 1 ms on every FTDI adapter as it appears.
inline constexpr std::string_view kLatencyUdevRule =
    R"(ACTION=="add", SUBSYSTEM=="usb-serial", DRIVER=="ftdi_sio", ATTR{latency_timer}="1")";

/// What bringing an adapter's latency timer to 1 ms did.
struct LatencyTuning {
  std::optional<int> beforeMs;  ///< nullopt: no latency timer (not FTDI)
  std::optional<int> afterMs;
  std::string warning;  ///< "" unless the timer stays above 1 ms: why, and the fix
};
/// Reads the latency timer of `ttyName` and, above 1 ms, writes 1 with
/// `write`; a refusal becomes a warning naming `device` with the udev rule
/// and the one-off command.
[[nodiscard]] LatencyTuning tuneLatencyTimer(const std::filesystem::path& sysfsRoot,
                                             const std::string& ttyName, const std::string& device,
                                             const SysfsWriter& write = writeSysfs);

/// Opens `device` (raising DTR and RTS, as any open does), reads its
/// ASYNC_LOW_LATENCY flag with TIOCGSERIAL and closes it. nullopt where the
/// driver keeps no such flag (a pty) or the port cannot be opened.
[[nodiscard]] std::optional<bool> readLowLatencyFlag(const std::string& device);

}  // namespace director::io
