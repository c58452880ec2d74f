// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock: command dispatch: routing through the FBB, target checks, every §3
/// command.
#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

// --- commands (§3) ---
void FlockDevice::Impl::handle(Port& p, const CommandParser::Item& item) {
  ++counters.commands;
  Unit& owner = *units[static_cast<std::size_t>(p.owner)];
  const Command& c = item.command;
  Unit* target = &owner;
  bool viaFbb = false;
  if (c.address && *c.address != owner.address) {
    // §2.2: route through the FBB; a prefix to the master itself behaves
    // like no prefix.
    if (*c.address >= broadcastAddress(config.addressing)) {
      raise(owner, error::kInvalidCommand);
      return;
    }
    target = unitAt(*c.address);
    if (!target || !target->up()) {
      raise(owner, error::kNoFbbResponse, *c.address);  // §7 error 13
      return;
    }
    viaFbb = true;
  }
  if (item.issue != CommandParser::Issue::None) {
    raise(*target, error::kInvalidCommand);  // §2.1
    return;
  }
  execute(p, *target, c, viaFbb ? ex.now() + config.fbbResponseDelay : ex.now());
}

bool FlockDevice::Impl::requireMaster(Unit& t) {
  if (masterLike(t)) return true;
  raise(t, error::kNotMaster);  // §7 error 7
  return false;
}

bool FlockDevice::Impl::requireFbbMaster(Unit& t) {
  // FBB-only commands (/, params 35, 50) need a flock master; a
  // standalone unit is not one (§6.3 example: its status lacks B15).
  if (t.address == 1 && !standalone()) return true;
  raise(t, error::kNotMaster);
  return false;
}

bool FlockDevice::Impl::requireGroupTarget(Unit& t) {
  // §2.3: master only in group mode.
  if (!group || masterLike(t)) return true;
  raise(t, error::kNotMaster);
  return false;
}

bool FlockDevice::Impl::checkTarget(Unit& t, Target target) {
  switch (target) {
    case Target::Any:
    case Target::Sensor:
      return true;
    case Target::MasterOnly:
      return requireMaster(t);
    case Target::MasterInGroup:
      return requireGroupTarget(t);
  }
  return true;
}

void FlockDevice::Impl::dataRequest(Port& p, Unit& t, Instant notBefore) {
  if (fatal) return;  // §7: the flock has stopped
  if (!unitRunning(t)) {
    // §11.5 UNCERTAIN: a data request before auto-configuration raises
    // error 9 and sends nothing.
    raise(t, error::kNotInitialised);
    return;
  }
  if (group && masterLike(t)) {
    emitSet(p, notBefore);
  } else {
    emitRecord(p, t, false, notBefore);
  }
}

Angles FlockDevice::Impl::anglesFromWords(std::span<const std::uint8_t> d) {
  return {fromCount(getPlainWord(d, 0), Quantity::Angle, 0),
          fromCount(getPlainWord(d, 2), Quantity::Angle, 0),
          fromCount(getPlainWord(d, 4), Quantity::Angle, 0)};
}

Angles FlockDevice::Impl::anglesFromSinCos(std::span<const std::uint8_t> d) {
  auto angle = [&](std::size_t at) {
    return std::atan2(getPlainWord(d, at), getPlainWord(d, at + 2)) / kDeg;
  };
  return {angle(0), angle(4), angle(8)};
}

void FlockDevice::Impl::execute(Port& p, Unit& t, const Command& c, Instant replyAt) {
  const CommandInfo* info = commandInfo(c.code);
  if (info && c.code != code::kExamine && c.code != code::kChange &&
      !checkTarget(t, info->target)) {
    return;
  }
  const auto d = c.payload();
  if (const RecordLayout* layout = layoutForCommand(c.code)) {
    t.format = layout->format;
    endStream(p);  // §3 STREAM: any output-format command stops it
    return;
  }
  if (const auto div = reportRateDivisor(c.code)) {
    divisor = *div;
    return;
  }
  switch (c.code) {
    case code::kPoint:
      endStream(p);  // §3: POINT also ends stream mode and still outputs a record
      dataRequest(p, t, replyAt);
      return;
    case code::kStream:
      if (fatal) return;
      if (!unitRunning(t)) {
        raise(t, error::kNotInitialised);
        return;
      }
      // §4.5: records from the next measurement cycle on.
      p.stream = Port::Stream{group && masterLike(t), indexOf(t), 0};
      return;
    case code::kStreamStop:
      endStream(p);
      return;
    case code::kRun:
      if (!standalone() && configuredUnits == 0) {
        raise(t, error::kNotInitialised);
        return;
      }
      sleeping = false;
      return;
    case code::kSleep:
      sleeping = true;
      return;
    case code::kExamine:
      examine(p, t, d[0], replyAt);
      return;
    case code::kChange:
      change(t, d[0], d.subspan(1));
      return;
    case code::kHemisphere: {
      const HemisphereInfo* h = hemisphereFromBytes(d[0], d[1]);
      if (!h) {
        raise(t, error::kInvalidCommand);
        return;
      }
      t.hemisphere = h->hemisphere;
      return;
    }
    case code::kButtonMode:
      if (d[0] > 1) {
        raise(t, error::kInvalidCommand);
        return;
      }
      t.buttonMode = d[0] == 1;
      return;
    case code::kButtonRead: {
      const std::uint8_t b = t.hasSensor() ? measure(t, ex.now()).buttons : 0;
      enqueue(p, {b}, false, replyAt);
      return;
    }
    case code::kAngleAlign1:
      t.align = rotationFromAngles(anglesFromSinCos(d));
      return;
    case code::kAngleAlign2:
      t.align = rotationFromAngles(anglesFromWords(d));
      return;
    case code::kReferenceFrame1:
      referenceFrame = rotationFromAngles(anglesFromSinCos(d));
      return;
    case code::kReferenceFrame2:
      referenceFrame = rotationFromAngles(anglesFromWords(d));
      return;
    case code::kBoresight:
      // Output becomes zero orientation at this instant.
      if (t.hasSensor())
        t.align = multiply(transpose(referenceFrame), measure(t, ex.now()).orientation);
      return;
    case code::kBoresightRemove:
      t.align = identityMatrix();
      return;
    case code::kOffset:
      for (std::size_t i = 0; i < 3; ++i) {
        t.offsetIn[i] = fromCount(getPlainWord(d, 2 * i), Quantity::Position, fullScale(t));
      }
      return;
    case code::kMetal:
      // §3: flag >= 1 appends the metal byte. The data byte's meaning
      // (sensitivity, offset, ... by flag value) is not in the spec; it is
      // accepted and not modelled.
      t.metalFlag = d[0];
      t.metalParams[0] = t.metalFlag >= 1 ? 1 : 0;
      return;
    case code::kMetalError: {
      const std::uint8_t m = t.hasSensor() ? (measure(t, ex.now()).metal & 0x7F) : 0;
      enqueue(p, {m}, false, replyAt);
      return;
    }
    case code::kNextTransmitter: {
      const int address = d[0] >> 4;
      const int number = d[0] & 0x0F;
      Unit* x = unitAt(address);
      if (!x || !x->up() || number >= x->transmitters()) {
        raise(t, error::kTransmitterNotAccessible);  // §3: error 29
        return;
      }
      activeTransmitterUnit = indexOf(*x);
      activeTransmitterNumber = number;
      return;
    }
    case code::kFbbReset:
      if (!requireFbbMaster(t)) return;
      // §3: the master resets all slaves; the flock must be configured again.
      for (auto& u : units) {
        if (u->address > 1) {
          holdReset(*u);
          startBoot(*u);
        }
      }
      flockDown();
      return;
    case code::kSync:
      if (d[0] == 255) {
        // §3: pickup placement: scan voltage and scan-rate count, plain
        // words. No CRT pickup is emulated, so both are 0.
        enqueue(p, {0, 0, 0, 0}, false, replyAt);
      } else if (d[0] <= 3 || d[0] == 8) {
        syncType = d[0];
      } else {
        raise(t, error::kInvalidCommand);
      }
      return;
    case code::kXoff:
      p.xoff = true;
      return;
    case code::kXon:
      p.xoff = false;
      pump(p);
      return;
    default:
      raise(t, error::kInvalidCommand);
      return;
  }
}

}  // namespace director::fob::emu
