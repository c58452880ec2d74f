// SPDX-License-Identifier: MIT
/// @file
/// @brief Serial ports arriving and departing (USB-serial hot-plug), for
///        `director ports --watch`.
///
/// The watcher listens to /dev, /dev/serial and /dev/serial/by-id with
/// inotify (io/dir_watch.hpp): the kernel (devtmpfs) creates /dev/ttyUSB0
/// when ftdi_sio has bound the adapter and removes it when the adapter
/// goes, and udev adds and removes the /dev/serial/by-id links; each
/// change, once the directories have been quiet for `settle` (udev makes
/// the links a few milliseconds after the node), relists the ports from
/// sysfs (io/ports.hpp) and reports the differences.
///
/// Why inotify on /dev rather than libusb's hot-plug callbacks or udev's
/// netlink monitor (docs/links.md § Hot-plug): a driver needs the tty node,
/// and the node appearing is exactly the moment it can be opened; libusb
/// reports the USB device before the kernel has made (or after it has
/// removed) the tty, sees no built-in or PCI ports, and would add a
/// library and a thread; udev's monitor needs udevd running (absent in
/// containers and minimal systems, where devtmpfs still makes the nodes)
/// and libudev. inotify is a system call on every Linux and needs no
/// package.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "core/executor.hpp"
#include "io/dir_watch.hpp"
#include "io/ports.hpp"
#include "io/runner.hpp"

namespace director::io {

/// A port that appeared or went away.
struct PortEvent {
  enum class Kind : std::uint8_t { Arrived, Departed };
  Kind kind = Kind::Arrived;
  SerialPortInfo port;
  /// "arrived /dev/ttyUSB0  driver ftdi_sio  usb 0403:6001 ..."
  [[nodiscard]] std::string describe() const;
};

/// What changed from `before` to `after`: a device node gone is a
/// departure, a new one an arrival, and a node that now belongs to another
/// adapter (ttyUSB0 replugged as a different one) both. Departures first.
[[nodiscard]] std::vector<PortEvent> diffPorts(const std::vector<SerialPortInfo>& before,
                                               const std::vector<SerialPortInfo>& after);

struct PortWatchOptions {
  std::filesystem::path sysfsRoot = "/sys";
  std::filesystem::path devRoot = "/dev";
  /// Quiet time after the last change before the ports are listed again.
  Duration settle = std::chrono::milliseconds(100);
};

class PortWatcher {
 public:
  using Handler = std::function<void(const PortEvent&)>;
  PortWatcher(RealtimeRunner& runner, PortWatchOptions options, Handler onEvent);
  ~PortWatcher();
  PortWatcher(const PortWatcher&) = delete;
  PortWatcher& operator=(const PortWatcher&) = delete;

  /// Lists the ports present and starts watching.
  Status start();
  /// The ports as last listed.
  [[nodiscard]] const std::vector<SerialPortInfo>& ports() const { return ports_; }
  /// Lists again now and reports what changed.
  void rescan();

 private:
  PortWatchOptions options_;
  Handler handler_;
  std::vector<SerialPortInfo> ports_;
  std::unique_ptr<DirectoryWatch> watch_;
};

}  // namespace director::io
