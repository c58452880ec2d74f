// SPDX-License-Identifier: MIT
/// @file
/// @brief `director bee --listen HOST:PORT`: the animated bee, taking its command language
///        (docs/bee-protocol.md) over TCP until SIGINT/SIGTERM.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "apps/director/listen.hpp"
#include "io/runner.hpp"
#include "io/signals.hpp"
#include "server/bee/bee_server.hpp"

namespace director::app {
namespace {

/// A command as --log-commands prints it: a `data` line's values counted,
/// not listed ("data left.finger.flex 85 [412 values]"), since one example
/// is thousands of numbers (and a reader of the log that falls behind by a
/// pipe's 64 KiB would stall the bee's replies).
std::string loggedCommand(std::string_view line) {
  if (line.rfind("data ", 0) != 0) return std::string(line);
  std::size_t tokens = 0, headEnd = line.size();
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && line[i] == ' ') ++i;
    if (i == line.size()) break;
    if (++tokens == 4) headEnd = i;  // verb, target, rate: then the values
    while (i < line.size() && line[i] != ' ') ++i;
  }
  if (tokens < 4) return std::string(line);
  std::string head(line.substr(0, headEnd));
  while (!head.empty() && head.back() == ' ') head.pop_back();
  return head + " [" + std::to_string(tokens - 3) + " values]";
}

struct BeeOptions {
  std::string listen = "127.0.0.1:4100";
  bool allowRemote = false;
  std::size_t maxClients = 32;
  bool logCommands = false;
};

int runBee(const BeeOptions& options) {
  const auto endpoint = parseListenOption(options.listen);
  if (!endpoint) return kExitUsage;
  beeserver::BeeServerConfig config;
  config.host = endpoint->first;
  config.port = endpoint->second;
  config.allowRemote = options.allowRemote;
  config.maxClients = options.maxClients;
  io::RealtimeRunner runner;
  beeserver::BeeService service(runner);
  Status status;
  auto server = beeserver::BeeServer::listen(runner, service, config, status);
  if (!server) {
    spdlog::error("--listen: {}", status.reason());
    return status.code() == Errc::InvalidArgument ? kExitUsage : kExitCheckFailed;
  }
  if (options.logCommands) {
    service.setCommandLog([](std::string_view line, std::string_view reply) {
      std::cout << "command " << loggedCommand(line) << " -> " << reply << std::endl;
    });
  }
  service.start(runner.now());
  warnIfRemote(config.host, server->address(),
               "the bee: any machine that reaches it can command it and read its frames");
  std::cout << "listening " << server->address() << std::endl;
  spdlog::info("bee: serving the bee command language on {} (60 Hz animation)", server->address());
  const int rc = io::runUntilSignal(runner);
  spdlog::info("bee: {} commands, {} rejected, {} frames dropped", service.commands(),
               service.rejected(), server->framesDropped());
  return rc;
}

}  // namespace

void registerBeeCommand(CLI::App& root, Action& action) {
  auto options = std::make_shared<BeeOptions>();
  CLI::App* bee = root.add_subcommand(
      "bee",
      "Run the animated bee (thesis 4.2.2) and serve its command language over TCP: one command "
      "per line (fly, bounce, control, flap, hold, puff, turn, shake, stop, quit, data, frames), "
      "each answered 'ok' or 'error <reason>' (docs/bee-protocol.md)");
  bee->add_option("--listen", options->listen,
                  "HOST:PORT to listen on: loopback or localhost unless --allow-remote (port 0: "
                  "any free port)")
      ->capture_default_str();
  addAllowRemoteFlag(bee, options->allowRemote);
  bee->add_option("--max-clients", options->maxClients,
                  "Clients served at once (beyond them: 'error server full')")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bee->add_flag("--log-commands", options->logCommands,
                "Print every command line received and its reply on stdout: `command LINE -> "
                "REPLY` (a data line's values counted: `data TARGET RATE [N values]`)");
  onChosen(bee, action, [options] { return runBee(*options); });
}

}  // namespace director::app
