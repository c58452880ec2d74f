// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements link_spec.hpp: Link specs.
#include "io/link_spec.hpp"

#include <charconv>

#include "io/pty.hpp"
#include "io/serial_port.hpp"
#include "io/tcp.hpp"

namespace director::io {
namespace {

std::optional<LinkSpec> fail(std::string* error, std::string why) {
  if (error) *error = std::move(why);
  return std::nullopt;
}

constexpr std::string_view kForms =
    " (expected pty, pty:LINKPATH, tcp:HOST:PORT, serial:PATH or /dev/PATH)";

}  // namespace

std::optional<LinkSpec> LinkSpec::parse(std::string_view text, std::string* error) {
  const std::string quoted = "link spec '" + std::string(text) + "'";
  LinkSpec spec;
  if (text == "pty") return spec;
  if (text.starts_with("pty:")) {
    spec.path = std::string(text.substr(4));
    if (spec.path.empty()) return fail(error, quoted + ": pty: needs a link path after the colon");
    return spec;
  }
  if (text.starts_with("/dev/")) {
    spec.kind = Kind::Serial;
    spec.path = std::string(text);
    return spec;
  }
  if (text.starts_with("serial:")) {
    spec.kind = Kind::Serial;
    spec.path = std::string(text.substr(7));
    if (spec.path.empty())
      return fail(error, quoted + ": serial: needs a device path, e.g. serial:/dev/ttyUSB0");
    return spec;
  }
  if (text.starts_with("tcp:")) {
    spec.kind = Kind::Tcp;
    std::string_view rest = text.substr(4);
    std::string_view host;
    std::string_view port;
    if (rest.starts_with("[")) {  // [IPv6]:port
      const auto close = rest.find(']');
      if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
        return fail(error, quoted + ": an IPv6 host is written tcp:[ADDRESS]:PORT");
      }
      host = rest.substr(1, close - 1);
      port = rest.substr(close + 2);
    } else {
      const auto colon = rest.rfind(':');
      if (colon == std::string_view::npos)
        return fail(error, quoted + ": tcp: needs HOST:PORT, e.g. tcp:127.0.0.1:4001");
      host = rest.substr(0, colon);
      port = rest.substr(colon + 1);
      if (host.find(':') != std::string_view::npos) {
        return fail(error, quoted + ": write an IPv6 host in brackets, tcp:[ADDRESS]:PORT");
      }
    }
    if (host.empty()) return fail(error, quoted + ": tcp: needs a host before the port");
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (port.empty() || ec != std::errc{} || end != port.data() + port.size() || value > 65535) {
      return fail(error, quoted + ": '" + std::string(port) + "' is not a TCP port (0..65535)");
    }
    spec.host = std::string(host);
    spec.port = static_cast<std::uint16_t>(value);
    return spec;
  }
  if (text.empty()) return fail(error, "empty link spec" + std::string(kForms));
  return fail(error, quoted + " is not one I know" + std::string(kForms));
}

std::string LinkSpec::toString() const {
  switch (kind) {
    case Kind::Pty:
      return path.empty() ? "pty" : "pty:" + path;
    case Kind::Serial:
      return "serial:" + path;
    case Kind::Tcp: {
      const bool v6 = host.find(':') != std::string::npos;
      return "tcp:" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
    }
  }
  return {};
}

std::unique_ptr<DeviceLink> openDeviceLink(RealtimeRunner& runner, const LinkSpec& spec,
                                           const link::LineSettings& line, Status& status,
                                           const DeviceLinkOptions& options) {
  switch (spec.kind) {
    case LinkSpec::Kind::Pty:
      return PtyDeviceLink::open(runner, line, spec.path, options, status);
    case LinkSpec::Kind::Tcp:
      return TcpDeviceLink::listen(runner, spec.host, spec.port, line, options, status);
    case LinkSpec::Kind::Serial:
      break;
  }
  status = {Errc::Unsupported, "an emulator cannot serve on a serial port (" + spec.toString() +
                                   ") yet: use pty, pty:LINKPATH or tcp:HOST:PORT"};
  return nullptr;
}

std::unique_ptr<link::HostEnd> openHostLink(RealtimeRunner& runner, const LinkSpec& spec,
                                            const link::LineSettings& line, Status& status,
                                            const HostLinkOptions& options) {
  switch (spec.kind) {
    case LinkSpec::Kind::Serial:
      return SerialPortHostEnd::open(runner, spec.path, line, status, options);
    case LinkSpec::Kind::Tcp:
      return TcpHostEnd::connect(runner, spec.host, spec.port, line, status, options);
    case LinkSpec::Kind::Pty:
      break;
  }
  status = {Errc::InvalidArgument,
            "'" + spec.toString() +
                "' makes a new pty for an emulator; a driver opens the emulator's port by its path "
                "(the `link <unit> <path>` line it printed), e.g. /dev/pts/7 or serial:/tmp/fob0"};
  return nullptr;
}

}  // namespace director::io
