// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock: unit state: lookups, power, boot and reset, flock membership, the §7
/// error queues.
#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

// --- lookups ---
Unit* FlockDevice::Impl::unitAt(int address) {
  for (auto& u : units) {
    if (u->address == address) return u.get();
  }
  return nullptr;
}

int FlockDevice::Impl::indexOf(const Unit& u) const {
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (units[i].get() == &u) return static_cast<int>(i);
  }
  return -1;
}

bool FlockDevice::Impl::flockRunning() {
  Unit* m = master();
  if (!m || !m->up()) return false;
  return standalone() || configuredUnits > 0;
}

bool FlockDevice::Impl::unitRunning(const Unit& u) {
  return u.up() && flockRunning() && (standalone() || u.inFlock);
}

double FlockDevice::Impl::fullScale(const Unit& u) {
  // §5.1: 144 in with an ERT; otherwise param 3.
  const bool ert =
      activeTransmitterUnit >= 0 &&
      units[static_cast<std::size_t>(activeTransmitterUnit)]->config.kind == UnitKind::Erc;
  if (ert) return kFullScaleErtIn;
  return u.positionScale72 ? kFullScaleStandard72In : kFullScaleStandardIn;
}

// --- errors (§7) ---
void FlockDevice::Impl::raise(Unit& u, std::uint8_t code, std::uint8_t extra) {
  ++counters.errorsRaised;
  if (code == error::kInvalidCommand) ++counters.invalidCommands;
  auto push = [](Unit& at, std::uint8_t c, std::uint8_t x) {
    if (at.errors.size() == kErrorQueueDepth) at.errors.pop_front();
    at.errors.emplace_back(c, x);
    at.statusError = true;
  };
  push(u, code, extra);
  // Our model: an error a slave detects also reaches the master's
  // expanded error code (param 16 is master-only, §2.3), with the
  // slave's address as the extra byte, as error 13 carries it.
  Unit* m = master();
  if (m && m != &u) push(*m, code, static_cast<std::uint8_t>(u.address));
  const ErrorInfo* info = errorInfo(code);
  if (info && info->type == ErrorType::Fatal) {
    fatal = true;  // §7: the flock stops
    for (auto& p : ports) endStream(*p);
  }
}

// --- lifecycle ---
void FlockDevice::Impl::startBoot(Unit& u) {
  u.power = Unit::Power::Booting;
  setModemStatus(u, false);
  u.bootTimer.armAfter(config.bootTime, [this, &u] { powerUp(u); });
}

void FlockDevice::Impl::holdReset(Unit& u) {
  // §11.1: discard input, no output, no CD/DSR/CTS.
  u.bootTimer.cancel();
  u.power = Unit::Power::Reset;
  setModemStatus(u, false);
  if (u.port >= 0) {
    Port& p = *ports[static_cast<std::size_t>(u.port)];
    p.queue.clear();
    p.parser.reset();
    p.stream.reset();
    p.xoff = false;
  }
  leaveFlock(u);
}

void FlockDevice::Impl::leaveFlock(Unit& u) {
  if (masterLike(u)) {
    flockDown();  // without its master the flock is no longer configured
    return;
  }
  u.inFlock = false;
  u.initialised = false;
  for (auto& p : ports) {
    if (p->stream && !p->stream->group && p->stream->unit == indexOf(u)) p->stream.reset();
  }
}

void FlockDevice::Impl::flockDown() {
  configuredUnits = 0;
  for (auto& x : units) {
    x->inFlock = false;
    x->initialised = false;
  }
  for (auto& p : ports) p->stream.reset();
  measureTimer.stop();
}

void FlockDevice::Impl::powerUp(Unit& u) {
  // §1.5: the state after the boot blinks.
  ++counters.resets;
  u.power = Unit::Power::Up;
  u.powerUpDefaults();
  if (u.port >= 0) {
    Port& p = *ports[static_cast<std::size_t>(u.port)];
    p.parser.reset();
    p.queue.clear();
    p.xoff = false;  // XON at power-up
  }
  setModemStatus(u, true);
  if (masterLike(u)) {
    rateCount = config.powerUpRateCount;
    divisor = 1;
    group = false;
    sleeping = false;
    syncType = 0;
    dataReady = false;
    dataReadyChar = 0x2C;
    referenceFrame = identityMatrix();
    reference2Param.reset();
    transmitterMode = 0;
    fatal = false;
    activeTransmitterUnit = -1;
    flockDown();
    if (standalone()) {
      // §1.5: a standalone unit runs at once.
      u.inFlock = true;
      activeTransmitterUnit = 0;
      restartMeasurement(ex.now());
    }
  }
  if (u.illegalBaud) raise(u, error::kIllegalBaud);
}

void FlockDevice::Impl::setModemStatus(Unit& u, bool flying) {
  // §1.1: CD, DSR and CTS are high while the bird FLYs.
  if (u.port < 0) return;
  Port& p = *ports[static_cast<std::size_t>(u.port)];
  if (p.end) p.end->setModemStatus({flying, flying, flying, false});
}

}  // namespace director::fob::emu
