// SPDX-License-Identifier: MIT
/// @file
/// @brief Link specs: how a user names the link a device or driver uses,
///        and the one place that turns a spec into an open OS link.
///
/// Accepted forms:
///
/// | spec                      | device side (emulator)          | host side (driver)           |
/// | ------------------------- | ------------------------------- | ---------------------------- |
/// | `pty`                     | a new pty, slave at /dev/pts/N  | (not a host link)            |
/// | `pty:LINKPATH`            | the same, plus symlink LINKPATH | (not a host link)            |
/// | `tcp:HOST:PORT`           | TCP server on HOST:PORT         | TCP client to HOST:PORT      |
/// | `rfc2217:HOST:PORT`       | (not a device link)             | RFC 2217 client (ser2net)    |
/// | `rfc2217-server:HOST:PORT`| RFC 2217 server on HOST:PORT    | (not a host link)            |
/// | `serial:PATH`             | (not supported yet)             | serial port PATH             |
/// | `/dev/...`                | as serial:PATH                  | as serial:PATH               |
/// | `usb:VID:PID[:SERIAL]`    | (not a device link)             | the USB-serial adapter's tty |
///
/// HOST may be a name, an IPv4 address or a bracketed IPv6 address
/// (`tcp:[::1]:4001`); PORT 0 on the device side picks a free port. VID and
/// PID are the adapter's USB ids in hex (`usb:0403:6001`), SERIAL its
/// serial number (`director ports` lists all three); the tty is found
/// through sysfs when the link is opened, so it may be another ttyUSB<n>
/// every time the adapter is plugged in. `/dev/serial/by-id/...` names are
/// serial paths like any other (udev's stable symlinks).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/link/link.hpp"
#include "io/device_link.hpp"
#include "io/ports.hpp"
#include "io/runner.hpp"
#include "io/stream_host_end.hpp"

namespace director::io {

struct LinkSpec {
  enum class Kind : std::uint8_t { Pty, Tcp, Serial, Rfc2217, Rfc2217Server, Usb };

  Kind kind = Kind::Pty;
  std::string path;        ///< Pty: symlink path (may be empty); Serial: device path
  std::string host;        ///< Tcp, Rfc2217, Rfc2217Server
  std::uint16_t port = 0;  ///< Tcp, Rfc2217, Rfc2217Server
  UsbId usb;               ///< Usb

  /// Parses a spec; on failure returns nullopt and says why in `error`.
  [[nodiscard]] static std::optional<LinkSpec> parse(std::string_view text,
                                                     std::string* error = nullptr);
  /// The canonical text ("pty:/tmp/fob0", "tcp:127.0.0.1:4001", "serial:/dev/ttyUSB0",
  /// "rfc2217:host:4001", "usb:0403:6001:A50285BI").
  [[nodiscard]] std::string toString() const;
  friend bool operator==(const LinkSpec&, const LinkSpec&) = default;
};

/// The forms above, for --help texts.
inline constexpr std::string_view kLinkSpecHelp =
    "/dev/PATH, serial:PATH, usb:VID:PID[:SERIAL], rfc2217:HOST:PORT or tcp:HOST:PORT";
/// The forms an emulator serves on, for --help texts.
inline constexpr std::string_view kDeviceLinkSpecHelp =
    "pty, pty:LINKPATH, tcp:HOST:PORT or rfc2217-server:HOST:PORT";

/// Opens the device side of `spec` for a device whose UART is `line`.
/// nullptr with the reason in `status` on failure (a serial spec is refused:
/// an emulator on a real port is not built yet).
[[nodiscard]] std::unique_ptr<DeviceLink> openDeviceLink(RealtimeRunner& runner,
                                                         const LinkSpec& spec,
                                                         const link::LineSettings& line,
                                                         Status& status,
                                                         const DeviceLinkOptions& options = {});

/// Opens the host side of `spec` at `line` (a serial port or pty slave, a
/// USB-serial adapter found through sysfs, a TCP or RFC 2217 client).
/// nullptr with the reason in `status` on failure.
[[nodiscard]] std::unique_ptr<link::HostEnd> openHostLink(RealtimeRunner& runner,
                                                          const LinkSpec& spec,
                                                          const link::LineSettings& line,
                                                          Status& status,
                                                          const HostLinkOptions& options = {});

}  // namespace director::io
