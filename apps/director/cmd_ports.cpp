// SPDX-License-Identifier: MIT
/// @file
/// @brief `director ports`: the serial ports a device can be plugged into, their adapters' latency,
///        and (with --watch) adapters arriving and departing.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "io/port_watch.hpp"
#include "io/ports.hpp"
#include "io/signals.hpp"

namespace director::app {
namespace {

struct PortsOptions {
  bool all = false;
  bool open = false;
  bool watch = false;
  std::string sysfs = "/sys";
  std::string dev = "/dev";
};

void print(io::SerialPortInfo port, const PortsOptions& options, const char* prefix = "") {
  if (options.open && !port.lowLatency) port.lowLatency = io::readLowLatencyFlag(port.device);
  std::cout << prefix << port.describe() << "\n";
}

int runPorts(const PortsOptions& options) {
  const auto ports = io::listSerialPorts(options.sysfs, options.dev, options.all);
  if (ports.empty()) {
    std::cout << "no serial ports found (plug in a USB-serial adapter and run this again; "
                 "emulators need none: they make ptys)\n";
  }
  bool slow = false;
  for (const auto& port : ports) {
    print(port, options);
    slow = slow || port.latencyTimerMs.value_or(1) > 1;
  }
  if (slow) {
    std::cout << "# a latency timer above 1 ms holds every record that long in the adapter; "
                 "drivers set 1 ms where they may. For good, as root:\n#   echo '"
              << io::kLatencyUdevRule
              << "' > /etc/udev/rules.d/99-ftdi-latency.rules  (then replug; docs/links.md)\n";
  }
  std::cout.flush();
  if (!options.watch) return kExitOk;

  io::RealtimeRunner runner;
  io::PortWatchOptions watchOptions;
  watchOptions.sysfsRoot = options.sysfs;
  watchOptions.devRoot = options.dev;
  io::PortWatcher watcher(runner, watchOptions, [&](const io::PortEvent& e) {
    print(e.port, options, e.kind == io::PortEvent::Kind::Arrived ? "arrived " : "departed ");
    std::cout.flush();
  });
  if (Status s = watcher.start(); !s) {
    spdlog::error("--watch: {}", s.reason());
    return kExitCheckFailed;
  }
  std::cout << "watching " << options.dev << " for serial ports (Ctrl-C ends)\n";
  std::cout.flush();
  return io::runUntilSignal(runner);
}

}  // namespace

void registerPortsCommand(CLI::App& root, Action& action) {
  auto options = std::make_shared<PortsOptions>();
  CLI::App* ports = root.add_subcommand(
      "ports",
      "List serial ports a device can be plugged into (from sysfs): device node, kernel driver, "
      "for USB-serial adapters the USB vendor:product id, manufacturer, product, serial and "
      "/dev/serial/by-id names, and an FTDI adapter's latency timer");
  ports->add_flag("--all", options->all,
                  "Also list 8250 port slots where the kernel found no UART");
  ports->add_flag("--watch", options->watch,
                  "Then print each port arriving or departing (USB-serial adapters plugged in "
                  "and out) until Ctrl-C");
  ports->add_flag("--open", options->open,
                  "Open each port to read its ASYNC_LOW_LATENCY flag where sysfs does not show "
                  "it (USB-serial). Opening a port raises DTR and RTS, which resets a Flock of "
                  "Birds that is plugged in");
  ports->add_option("--sysfs", options->sysfs, "Where sysfs is mounted (for testing)")
      ->capture_default_str();
  ports->add_option("--dev", options->dev, "Where device nodes are (for testing)")
      ->capture_default_str();
  onChosen(ports, action, [options] { return runPorts(*options); });
}

}  // namespace director::app
