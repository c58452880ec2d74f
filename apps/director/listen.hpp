// SPDX-License-Identifier: MIT
/// @file
/// @brief The `--listen HOST:PORT` and `--allow-remote` of every command
///        that listens (serve, live, view, play, bee, emulate ... --link
///        tcp:|rfc2217-server:), told the same way everywhere (docs/limits.md,
///        "Exposure").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <spdlog/spdlog.h>

#include "apps/director/command.hpp"
#include "io/link_spec.hpp"
#include "io/tcp.hpp"
#include "server/bms_client.hpp"

namespace director::app {

/// "HOST:PORT" of a --listen option (port 0: any free port); nullopt after
/// logging why.
inline std::optional<std::pair<std::string, std::uint16_t>> parseListenOption(
    const std::string& text) {
  std::string error;
  auto endpoint = server::parseEndpoint(text, &error, true);
  if (!endpoint) spdlog::error("--listen: {}", error);
  return endpoint;
}

/// Adds --allow-remote to a command that listens.
inline void addAllowRemoteFlag(CLI::App* sub, bool& allow) {
  sub->add_flag("--allow-remote", allow,
                "Allow listening on an address other machines can reach (not loopback): they "
                "connect without any authentication (docs/limits.md, Exposure)");
}

/// The warning a listener prints once it serves beyond this machine:
/// `reachable` says what a remote client can then do.
inline void warnIfRemote(const std::string& host, const std::string& bound,
                         std::string_view reachable) {
  Status ignored;
  const auto address = io::listenAddress(host, true, "", ignored);
  if (!address || io::isLoopback(*address)) return;
  spdlog::warn(
      "listening on {} (--allow-remote): {}. There is no authentication and no encryption; "
      "limits in docs/limits.md",
      bound, reachable);
}

/// An emulator's device link (`director emulate ... --link`): a TCP or
/// RFC 2217 server link listens only on loopback unless `allowRemote`, and
/// warns when it does not. nullptr with the reason in `status` (InvalidArgument: refused).
inline std::unique_ptr<io::DeviceLink> openEmulatorLink(io::RealtimeRunner& runner,
                                                        const io::LinkSpec& spec,
                                                        const link::LineSettings& line,
                                                        bool allowRemote, Status& status) {
  io::DeviceLinkOptions options;
  options.allowRemote = allowRemote;
  auto link = io::openDeviceLink(runner, spec, line, status, options);
  if (link && (spec.kind == io::LinkSpec::Kind::Tcp ||
               spec.kind == io::LinkSpec::Kind::Rfc2217Server)) {
    warnIfRemote(spec.host, link->path(),
                 "the emulated device: any machine that reaches it can drive it (one host at a "
                 "time)");
  }
  return link;
}

/// The exit status for a link or listener that would not open.
[[nodiscard]] inline int openFailureExit(const Status& status) {
  return status.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
}

}  // namespace director::app
