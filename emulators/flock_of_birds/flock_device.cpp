// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock's configurations and its public face: attach
///        the ports, inject faults, report status (flock_device.hpp).
#include "emulators/flock_of_birds/flock_device.hpp"

#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

FlockConfig FlockConfig::standalone(std::uint32_t baud) {
  FlockConfig c;
  c.line = link::serial8N1(baud);
  UnitConfig u;
  u.address = 0;
  u.transmitter = true;
  c.units.push_back(u);
  return c;
}

FlockConfig FlockConfig::flock(int birds, bool erc, std::uint32_t baud, PortLayout ports) {
  FlockConfig c;
  c.line = link::serial8N1(baud);
  c.ports = ports;
  int address = 1;
  if (erc) {
    UnitConfig e;
    e.address = address++;
    e.kind = UnitKind::Erc;
    e.sensor = false;
    e.erts = 1;
    c.units.push_back(e);
  }
  for (int i = 0; i < birds; ++i) {
    UnitConfig b;
    b.address = address++;
    b.transmitter = !erc && i == 0;
    b.birdSerial = static_cast<std::uint16_t>(1001 + i);
    b.sensorSerial = static_cast<std::uint16_t>(2001 + i);
    c.units.push_back(b);
  }
  return c;
}
;

// --- FlockDevice -----------------------------------------------------------------------

FlockDevice::FlockDevice(Executor& executor, FlockConfig config, SensorSource& sensors)
    : impl_(std::make_unique<Impl>(executor, std::move(config), sensors)) {
  Impl& s = *impl_;
  for (UnitConfig u : s.config.units) {
    bool illegal = false;
    if (u.dip) {
      const DipDecoded d = decodeDipSwitches(s.config.addressing, *u.dip);
      u.address = d.address;
      illegal = d.baud == 0;
    }
    auto unit = std::make_unique<Unit>(executor, u);
    unit->illegalBaud = illegal;
    s.units.push_back(std::move(unit));
  }
  std::sort(s.units.begin(), s.units.end(),
            [](const auto& a, const auto& b) { return a->address < b->address; });
  s.rateCount = s.config.powerUpRateCount;
  // Power on: every unit boots (§1.5); a port attached with RTS high puts
  // its unit back into reset.
  for (auto& u : s.units) s.startBoot(*u);
}

FlockDevice::~FlockDevice() {
  // The links may outlive the device: they must not call into it.
  for (auto& p : impl_->ports) {
    p->end->onReceive(nullptr);
    p->end->onModemControl(nullptr);
  }
}

Status FlockDevice::attach(link::DeviceEnd& end) {
  if (impl_->config.ports != PortLayout::OnePort) {
    return {Errc::InvalidArgument, "this flock has one port per bird: attach(address, end)"};
  }
  Impl& s = *impl_;
  if (s.units.empty()) return {Errc::InvalidArgument, "the flock has no units"};
  Unit* m = s.master();
  if (!m) return {Errc::InvalidArgument, "a one-port flock needs a master at FBB address 1"};
  return attach(m->address, end);
}

Status FlockDevice::attach(int fbbAddress, link::DeviceEnd& end) {
  Impl& s = *impl_;
  Unit* u = s.unitAt(fbbAddress);
  if (!u) return {Errc::InvalidArgument, "no unit at FBB address " + std::to_string(fbbAddress)};
  if (u->port >= 0)
    return {Errc::Busy, "unit " + std::to_string(fbbAddress) + " already has a port"};
  auto port = std::make_unique<Port>(s.ex, s.config.addressing);
  Port& p = *port;
  p.end = &end;
  p.owner = s.indexOf(*u);
  p.byteByByte = end.capabilities().modemLines && end.capabilities().kind == "sim";
  u->port = static_cast<int>(s.ports.size());
  s.ports.push_back(std::move(port));

  link::LineSettings line = s.config.line;
  if (u->config.dip) {
    const DipDecoded d = decodeDipSwitches(s.config.addressing, *u->config.dip);
    if (d.baud != 0) line.baud = d.baud;
  }
  end.setLineSettings(line);
  end.onReceive([&s, &p](std::span<const std::uint8_t> b, Instant) { s.onBytes(p, b); });
  end.onModemControl([&s, &p](link::ModemControl mc, Instant) { s.onModem(p, mc); });
  if (const auto mc = end.modemControl()) {
    // The host's lines as they are now; §11.1 RTS high holds the unit.
    if (mc->rts) {
      p.rtsHeld = true;
      s.holdReset(*u);
    }
    p.dtr = mc->dtr;
  }  // else: no modem lines (a pty): as if unconnected, RTS low and DTR high.
  s.setModemStatus(*u, u->up());
  return Status::ok();
}

Status FlockDevice::inject(const device::Fault& fault) { return impl_->inject(fault); }

DeviceStatus FlockDevice::status() const {
  Impl& s = *impl_;
  DeviceStatus out;
  for (const auto& u : s.units) {
    UnitStatus us;
    us.address = u->address;
    us.kind = u->config.kind;
    us.up = u->up();
    us.running = s.unitRunning(*u) && !s.sleeping && !s.fatal;
    us.format = u->format;
    us.errorCode = u->errors.empty() ? 0 : u->errors.front().first;
    us.recordsSent = u->recordsSent;
    for (const auto& p : s.ports) {
      if (p->stream && (p->stream->unit == s.indexOf(*u) || (p->stream->group && u->inFlock))) {
        us.streaming = true;
      }
    }
    out.units.push_back(us);
  }
  out.measurementRateHz = measurementRateHz(s.rateCount, s.config.crystalMHz);
  out.reportRateDivisor = s.divisor;
  out.groupMode = s.group;
  out.sleeping = s.sleeping;
  out.configured = s.flockRunning();
  out.lineSaturated = s.lineSaturated;
  out.counters = s.counters;
  return out;
}

const DeviceCounters& FlockDevice::counters() const {
  return impl_->counters;
}
const FlockConfig& FlockDevice::config() const {
  return impl_->config;
}

std::uint64_t FlockDevice::recordsSent(int fbbAddress) const {
  const Unit* u = impl_->unitAt(fbbAddress);
  return u ? u->recordsSent : 0;
}

}  // namespace director::fob::emu
