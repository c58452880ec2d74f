// SPDX-License-Identifier: MIT
/// @file
/// @brief Port arrivals and departures: a rescan of the serial ports on every directory change,
///        diffed by identity into PortEvents (port_watch.hpp).
#include "io/port_watch.hpp"

#include <map>

namespace director::io {
namespace fs = std::filesystem;
namespace {

/// The identity of what sits behind a device node.
std::string identity(const SerialPortInfo& p) {
  return p.driver + "|" + p.usbVendorId.value_or("") + ":" + p.usbProductId.value_or("") + "|" +
         p.serialNumber.value_or("") + "|" + p.usbPath.value_or("");
}

}  // namespace

std::string PortEvent::describe() const {
  return std::string(kind == Kind::Arrived ? "arrived " : "departed ") + port.describe();
}

std::vector<PortEvent> diffPorts(const std::vector<SerialPortInfo>& before,
                                 const std::vector<SerialPortInfo>& after) {
  std::map<std::string, const SerialPortInfo*> was;
  std::map<std::string, const SerialPortInfo*> now;
  for (const auto& p : before) was[p.device] = &p;
  for (const auto& p : after) now[p.device] = &p;
  std::vector<PortEvent> events;
  for (const auto& [device, p] : was) {
    const auto it = now.find(device);
    if (it == now.end() || identity(*it->second) != identity(*p)) {
      events.push_back({PortEvent::Kind::Departed, *p});
    }
  }
  for (const auto& [device, p] : now) {
    const auto it = was.find(device);
    if (it == was.end() || identity(*it->second) != identity(*p)) {
      events.push_back({PortEvent::Kind::Arrived, *p});
    }
  }
  return events;
}

PortWatcher::PortWatcher(RealtimeRunner& runner, PortWatchOptions options, Handler onEvent)
    : options_(std::move(options)),
      handler_(std::move(onEvent)),
      watch_(std::make_unique<DirectoryWatch>(
          runner,
          std::vector<fs::path>{options_.devRoot, options_.devRoot / "serial",
                                options_.devRoot / "serial" / "by-id"},
          options_.settle, [this] { rescan(); })) {}

PortWatcher::~PortWatcher() = default;

Status PortWatcher::start() {
  ports_ = listSerialPorts(options_.sysfsRoot, options_.devRoot);
  return watch_->start();
}

void PortWatcher::rescan() {
  std::vector<SerialPortInfo> now = listSerialPorts(options_.sysfsRoot, options_.devRoot);
  const auto events = diffPorts(ports_, now);
  ports_ = std::move(now);
  for (const PortEvent& e : events) {
    if (handler_) handler_(e);
  }
}

}  // namespace director::io
