// SPDX-License-Identifier: MIT
/// @file
/// @brief Link specs: how a user names the link a device or driver uses,
///        and the one place that turns a spec into an open OS link.
///
/// Accepted forms:
///
/// | spec                 | device side (emulator)          | host side (driver)          |
/// | -------------------- | ------------------------------- | --------------------------- |
/// | `pty`                | a new pty, slave at /dev/pts/N  | (not a host link)           |
/// | `pty:LINKPATH`       | the same, plus symlink LINKPATH | (not a host link)           |
/// | `tcp:HOST:PORT`      | TCP server on HOST:PORT         | TCP client to HOST:PORT     |
/// | `serial:PATH`        | (not supported yet)             | serial port PATH            |
/// | `/dev/...`           | as serial:PATH                  | as serial:PATH              |
///
/// HOST may be a name, an IPv4 address or a bracketed IPv6 address
/// (`tcp:[::1]:4001`); PORT 0 on the device side picks a free port.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/link/link.hpp"
#include "io/device_link.hpp"
#include "io/runner.hpp"
#include "io/stream_host_end.hpp"

namespace director::io {

struct LinkSpec {
  enum class Kind : std::uint8_t { Pty, Tcp, Serial };

  Kind kind = Kind::Pty;
  std::string path;        ///< Pty: symlink path (may be empty); Serial: device path
  std::string host;        ///< Tcp
  std::uint16_t port = 0;  ///< Tcp

  /// Parses a spec; on failure returns nullopt and says why in `error`.
  [[nodiscard]] static std::optional<LinkSpec> parse(std::string_view text,
                                                     std::string* error = nullptr);
  /// The canonical text ("pty:/tmp/fob0", "tcp:127.0.0.1:4001", "serial:/dev/ttyUSB0").
  [[nodiscard]] std::string toString() const;
  friend bool operator==(const LinkSpec&, const LinkSpec&) = default;
};

/// The forms above, for --help texts.
inline constexpr std::string_view kLinkSpecHelp =
    "pty, pty:LINKPATH, tcp:HOST:PORT, serial:PATH or /dev/PATH";

/// Opens the device side of `spec` for a device whose UART is `line`.
/// nullptr with the reason in `status` on failure (a serial spec is refused:
/// an emulator on a real port is not built yet).
[[nodiscard]] std::unique_ptr<DeviceLink> openDeviceLink(RealtimeRunner& runner,
                                                         const LinkSpec& spec,
                                                         const link::LineSettings& line,
                                                         Status& status,
                                                         const DeviceLinkOptions& options = {});

/// Opens the host side of `spec` at `line` (a serial port or pty slave, or a
/// TCP client). nullptr with the reason in `status` on failure.
[[nodiscard]] std::unique_ptr<link::HostEnd> openHostLink(RealtimeRunner& runner,
                                                          const LinkSpec& spec,
                                                          const link::LineSettings& line,
                                                          Status& status,
                                                          const HostLinkOptions& options = {});

}  // namespace director::io
