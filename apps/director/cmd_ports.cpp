// SPDX-License-Identifier: MIT
/// @file
/// @brief `director ports`: the serial ports a device can be plugged into.
#include <iostream>
#include <memory>

#include "apps/director/commands.hpp"
#include "io/ports.hpp"

namespace director::app {
namespace {

struct PortsOptions {
  bool all = false;
  std::string sysfs = "/sys";
};

int runPorts(const PortsOptions& options) {
  const auto ports = io::listSerialPorts(options.sysfs, "/dev", options.all);
  if (ports.empty()) {
    std::cout << "no serial ports found (plug in a USB-serial adapter and run this again; "
                 "emulators need none: they make ptys)\n";
    return kExitOk;
  }
  for (const auto& port : ports) std::cout << port.describe() << "\n";
  return kExitOk;
}

}  // namespace

void registerPortsCommand(CLI::App& root, Action& action) {
  auto options = std::make_shared<PortsOptions>();
  CLI::App* ports = root.add_subcommand(
      "ports",
      "List serial ports a device can be plugged into (from sysfs): device node, kernel driver, "
      "and for USB-serial adapters the USB vendor:product id, manufacturer, product and serial");
  ports->add_flag("--all", options->all,
                  "Also list 8250 port slots where the kernel found no UART");
  ports->add_option("--sysfs", options->sysfs, "Where sysfs is mounted (for testing)")
      ->capture_default_str();
  onChosen(ports, action, [options] { return runPorts(*options); });
}

}  // namespace director::app
