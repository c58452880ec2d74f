// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements link_spec.hpp: Link specs.
#include "io/link_spec.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "io/ports.hpp"
#include "io/pty.hpp"
#include "io/rfc2217.hpp"
#include "io/serial_port.hpp"
#include "io/tcp.hpp"

namespace director::io {
namespace {

std::optional<LinkSpec> fail(std::string* error, std::string why) {
  if (error) *error = std::move(why);
  return std::nullopt;
}

constexpr std::string_view kForms =
    " (expected pty, pty:LINKPATH, tcp:HOST:PORT, rfc2217:HOST:PORT, rfc2217-server:HOST:PORT, "
    "serial:PATH, /dev/PATH or usb:VID:PID[:SERIAL])";

/// HOST:PORT after a `scheme:` prefix (tcp, rfc2217, rfc2217-server).
bool parseHostPort(std::string_view rest, std::string_view scheme, const std::string& quoted,
                   LinkSpec& spec, std::string* error) {
  auto bad = [&](std::string why) {
    fail(error, quoted + ": " + std::move(why));
    return false;
  };
  const std::string example = std::string(scheme) + ":127.0.0.1:4001";
  std::string_view host;
  std::string_view port;
  if (rest.starts_with("[")) {  // [IPv6]:port
    const auto close = rest.find(']');
    if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      return bad("an IPv6 host is written " + std::string(scheme) + ":[ADDRESS]:PORT");
    }
    host = rest.substr(1, close - 1);
    port = rest.substr(close + 2);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos) {
      return bad(std::string(scheme) + ": needs HOST:PORT, e.g. " + example);
    }
    host = rest.substr(0, colon);
    port = rest.substr(colon + 1);
    if (host.find(':') != std::string_view::npos) {
      return bad("write an IPv6 host in brackets, " + std::string(scheme) + ":[ADDRESS]:PORT");
    }
  }
  if (host.empty()) return bad(std::string(scheme) + ": needs a host before the port");
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc{} || end != port.data() + port.size() || value > 65535) {
    return bad("'" + std::string(port) + "' is not a TCP port (0..65535)");
  }
  spec.host = std::string(host);
  spec.port = static_cast<std::uint16_t>(value);
  return true;
}

bool isHexId(std::string_view s) {
  return s.size() == 4 && std::all_of(s.begin(), s.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c)) != 0;
         });
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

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
  if (text.starts_with("usb:")) {
    spec.kind = Kind::Usb;
    const std::string_view rest = text.substr(4);
    const auto first = rest.find(':');
    const std::string_view vendor = rest.substr(0, first);
    const std::string_view afterVendor =
        first == std::string_view::npos ? std::string_view{} : rest.substr(first + 1);
    const auto second = afterVendor.find(':');
    const std::string_view product = afterVendor.substr(0, second);
    if (!isHexId(vendor) || !isHexId(product)) {
      return fail(error, quoted +
                             ": usb: needs the adapter's vendor and product id, 4 hex digits "
                             "each, e.g. usb:0403:6001 or usb:0403:6001:A50285BI "
                             "(`director ports` lists them)");
    }
    spec.usb.vendor = lower(vendor);
    spec.usb.product = lower(product);
    if (second != std::string_view::npos) {
      spec.usb.serial = std::string(afterVendor.substr(second + 1));
      if (spec.usb.serial.empty()) {
        return fail(error, quoted +
                               ": nothing after the last colon (leave it out to match any "
                               "serial number)");
      }
    }
    return spec;
  }
  struct Scheme {
    std::string_view prefix;
    Kind kind;
  };
  // rfc2217-server: before rfc2217: (a prefix of it).
  for (const Scheme& scheme : {Scheme{"rfc2217-server:", Kind::Rfc2217Server},
                               Scheme{"rfc2217:", Kind::Rfc2217}, Scheme{"tcp:", Kind::Tcp}}) {
    if (!text.starts_with(scheme.prefix)) continue;
    spec.kind = scheme.kind;
    const std::string_view name = scheme.prefix.substr(0, scheme.prefix.size() - 1);
    if (!parseHostPort(text.substr(scheme.prefix.size()), name, quoted, spec, error))
      return std::nullopt;
    return spec;
  }
  if (text.empty()) return fail(error, "empty link spec" + std::string(kForms));
  return fail(error, quoted + " is not one I know" + std::string(kForms));
}

std::string LinkSpec::toString() const {
  const auto hostPort = [this] {
    const bool v6 = host.find(':') != std::string::npos;
    return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
  };
  switch (kind) {
    case Kind::Pty:
      return path.empty() ? "pty" : "pty:" + path;
    case Kind::Serial:
      return "serial:" + path;
    case Kind::Tcp:
      return "tcp:" + hostPort();
    case Kind::Rfc2217:
      return "rfc2217:" + hostPort();
    case Kind::Rfc2217Server:
      return "rfc2217-server:" + hostPort();
    case Kind::Usb:
      return "usb:" + usb.vendor + ":" + usb.product + (usb.serial.empty() ? "" : ":" + usb.serial);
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
    case LinkSpec::Kind::Rfc2217Server:
      return Rfc2217DeviceLink::listen(runner, spec.host, spec.port, line, options, status);
    case LinkSpec::Kind::Rfc2217:
      status = {Errc::InvalidArgument,
                "'" + spec.toString() + "' is what a driver opens; an emulator serves RFC 2217 " +
                    "on rfc2217-server:" + spec.toString().substr(8)};
      return nullptr;
    case LinkSpec::Kind::Serial:
    case LinkSpec::Kind::Usb:
      break;
  }
  status = {Errc::Unsupported, "an emulator cannot serve on a serial port (" + spec.toString() +
                                   ") yet: use pty, pty:LINKPATH, tcp:HOST:PORT or "
                                   "rfc2217-server:HOST:PORT"};
  return nullptr;
}

std::unique_ptr<link::HostEnd> openHostLink(RealtimeRunner& runner, const LinkSpec& spec,
                                            const link::LineSettings& line, Status& status,
                                            const HostLinkOptions& options) {
  switch (spec.kind) {
    case LinkSpec::Kind::Serial:
      return SerialPortHostEnd::open(runner, spec.path, line, status, options);
    case LinkSpec::Kind::Usb: {
      const auto path = findUsbSerialPort(spec.usb, options.sysfsRoot, options.devRoot, status);
      if (!path) return nullptr;
      return SerialPortHostEnd::open(runner, *path, line, status, options);
    }
    case LinkSpec::Kind::Tcp:
      return TcpHostEnd::connect(runner, spec.host, spec.port, line, status, options);
    case LinkSpec::Kind::Rfc2217:
      return Rfc2217HostEnd::connect(runner, spec.host, spec.port, line, status, options);
    case LinkSpec::Kind::Rfc2217Server:
      status = {Errc::InvalidArgument, "'" + spec.toString() +
                                           "' is an emulator's side; a driver opens rfc2217:" +
                                           spec.toString().substr(15)};
      return nullptr;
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
