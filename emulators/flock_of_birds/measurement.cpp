// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock: the measurement clock, stream cycles, records and their faults.
#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

// --- measurement (§4.5, §6.3) ---
void FlockDevice::Impl::restartMeasurement(Instant first) {
  measureTimer.start(first, measurementPeriodNumeratorNs(rateCount, config.crystalMHz),
                     config.crystalMHz, [this](std::int64_t, Instant t) { onMeasurement(t); });
}

BirdReading FlockDevice::Impl::measure(Unit& u, Instant t) {
  if (!u.latest) u.latest = sensors.read(u.address, t);
  return *u.latest;
}

void FlockDevice::Impl::onMeasurement(Instant t) {
  if (!flockRunning() || fatal || sleeping) return;  // §3 SLEEP: the data no longer changes
  ++counters.measurements;
  for (auto& u : units) {
    if (u->hasSensor() && unitRunning(*u)) u->latest = sensors.read(u->address, t);
  }
  for (auto& p : ports) streamCycle(*p, t);
  if (dataReady) {
    // §6.2 param 8: one character per measurement cycle.
    if (Unit* m = master(); m && m->port >= 0) {
      enqueue(*ports[static_cast<std::size_t>(m->port)], {dataReadyChar}, false, ex.now());
    }
  }
}

void FlockDevice::Impl::streamCycle(Port& p, Instant cycleAt) {
  if (!p.stream) return;
  Port::Stream& s = *p.stream;
  const std::int64_t k = s.cycles++;
  if (k % divisor != 0) return;  // §4.5: one record set per `divisor` cycles
  if (silent() || !p.dtr || p.xoff) {
    ++counters.cyclesSuppressed;
    return;
  }
  // §4.5 UNCERTAIN, our choice: the bird never queues stream data behind
  // a set still on the line; it skips the cycle whole, so records stay
  // whole and fresh and the line is never asked for more than it carries.
  // Where the link is paced by the device (SimWire) its idle instant is
  // exact. Where the executor may run late (real time over a pty) the
  // line is judged from the cycle's scheduled instant, so a stalled
  // process does not make the device skip cycles the line could carry.
  const bool busy =
      p.byteByByte ? p.end->transmitIdleAt() > ex.now() : p.streamLineFree > cycleAt;
  if (!p.queue.empty() || busy) {
    ++counters.cyclesSkippedLineBusy;
    lineSaturated = true;
    return;
  }
  const std::size_t bytesOut =
      s.group ? emitSet(p, ex.now())
              : emitRecord(p, *units[static_cast<std::size_t>(s.unit)], false, ex.now());
  p.streamLineFree =
      p.end->lineSettings().charactersEnd(cycleAt, static_cast<std::int64_t>(bytesOut));
}

// --- records ---
RecordValues FlockDevice::Impl::valuesFor(Unit& u) {
  RecordValues v;
  if (u.config.kind == UnitKind::Erc) {
    // §2.3: the ERC has no sensor: a fixed position and zero orientation.
    v.positionIn = config.ercFixedPositionIn;
    v.angles = {};
    v.matrix = identityMatrix();
    v.quaternion = {};
    return v;
  }
  const BirdReading r = measure(u, ex.now());
  std::array<double, 3> p = r.positionIn;
  const Matrix3& rTS = r.orientation;
  // §5.5: mirror through the origin when the hemisphere's axis has the
  // wrong sign (MANUAL).
  const HemisphereInfo& h = hemisphereInfo(u.hemisphere);
  if (p[static_cast<std::size_t>(h.coordinate)] * h.forcedSign < 0) p = {-p[0], -p[1], -p[2]};
  // OFFSET (§3; our reading of the manual): the reported point is offset
  // from the sensor centre by the given vector in sensor axes.
  const auto off = applyMatrix(rTS, u.offsetIn);
  for (int i = 0; i < 3; ++i) p[i] += off[i];
  // REFERENCE FRAME (§3): orientation relative to the reference frame;
  // position too when param 17 is set.
  const Matrix3 refT = transpose(referenceFrame);
  Matrix3 out = multiply(refT, rTS);
  if (u.xyzReference) p = applyMatrix(refT, p);
  // ANGLE ALIGN / BORESIGHT (§3): the orientation of what the sensor is
  // mounted on, R * A^T.
  out = multiply(out, transpose(u.align));
  // §1.3, §9 pitfall 19: in expanded addressing a sensor closer than 10 in
  // (32 in with an ERT) outputs all zeros.
  const double range = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  if (config.addressing != AddressingMode::Normal &&
      range < (fullScale(u) == kFullScaleErtIn ? 32.0 : 10.0)) {
    v.positionIn = {};
    v.angles = {};
    v.matrix.fill(0.0);
    v.quaternion = {0, 0, 0, 0};
    return v;
  }
  v.positionIn = p;
  v.angles = anglesFromRotation(out);
  v.matrix = transpose(out);  // §5.3: M = R^T
  v.quaternion = birdQuaternion(out, config.quaternion);
  return v;
}

bytes::Bytes FlockDevice::Impl::buildRecord(Unit& u, bool groupByte) {
  const RecordShape shape{u.format, u.buttonMode, u.metalFlag >= 1, groupByte};
  const BirdReading reading = u.hasSensor() ? measure(u, ex.now()) : BirdReading{};
  const RecordValues values = valuesFor(u);
  bytes::Bytes out;
  out.reserve(shape.length());
  const RecordTrailer trailer{isButtonValue(reading.buttons) ? reading.buttons : std::uint8_t{0},
                              static_cast<std::uint8_t>(reading.metal & 0x7F),
                              static_cast<std::uint8_t>(u.address)};
  encodeRecord(shape, quantise(shape.layout(), values, fullScale(u)), trailer, out);
  return out;
}

void FlockDevice::Impl::applyRecordFaults(int address, bytes::Bytes& rec) {
  namespace k = device::fault;
  for (auto it = recordFaults.begin(); it != recordFaults.end(); ++it) {
    if (it->bird != 0 && it->bird != address) continue;
    const device::Fault f = *it;
    recordFaults.erase(it);
    ++counters.faultsFired;
    if (f.is(k::kLoseByte)) {
      // Default: the phasing byte, the one the host frames records by (§4.1).
      const std::size_t i = std::min<std::size_t>(f.index.value_or(0), rec.size() - 1);
      rec.erase(rec.begin() + static_cast<std::ptrdiff_t>(i));
    } else if (f.is(k::kTruncate)) {
      rec.resize(std::min<std::size_t>(f.count.value_or(8), rec.size() - 1));
    } else if (f.is(k::kFlip)) {
      rec[f.index.value_or(0) % rec.size()] ^= f.mask.value_or(0x01);
    } else if (f.is(k::kGarbage)) {
      bytes::Bytes garbage(f.count.value_or(8));
      for (auto& b : garbage) b = rng.byte();
      rec.insert(rec.begin(), garbage.begin(), garbage.end());
    }
    return;
  }
}

/// Returns the bytes queued.
std::size_t FlockDevice::Impl::emitRecord(Port& p, Unit& u, bool groupByte, Instant notBefore) {
  bytes::Bytes rec = buildRecord(u, groupByte);
  applyRecordFaults(u.address, rec);
  ++u.recordsSent;
  ++counters.recordsSent;
  const std::size_t n = rec.size();
  enqueue(p, std::move(rec), true, notBefore);
  return n;
}

std::size_t FlockDevice::Impl::emitSet(Port& p, Instant notBefore) {
  // §4.4: one record per running bird with a sensor, ascending address,
  // each ending with its address byte.
  std::size_t n = 0;
  for (auto& u : units) {
    if (u->hasSensor() && unitRunning(*u)) n += emitRecord(p, *u, true, notBefore);
  }
  return n;
}

// --- faults (faults.hpp) ---
Status FlockDevice::Impl::inject(const device::Fault& f) {
  namespace k = device::fault;
  if (f.bird != 0 && !unitAt(f.bird))
    return {Errc::InvalidArgument, "no unit at FBB address " + std::to_string(f.bird)};
  if (f.is(k::kLoseByte) || f.is(k::kGarbage) || f.is(k::kTruncate) || f.is(k::kFlip)) {
    recordFaults.push_back(f);
    return Status::ok();
  }
  if (f.is(kBirdError)) {
    const std::uint32_t raw = f.code.value_or(error::kSensorSaturated);
    const auto code = static_cast<std::uint8_t>(raw);
    if (raw == 0 || raw > 0xFF || !errorInfo(code))
      return {Errc::InvalidArgument, "error code must be 1..35 (§7)"};
    ++counters.faultsFired;
    Unit* u = f.bird != 0 ? unitAt(f.bird) : master();
    if (u) raise(*u, code);
    return Status::ok();
  }
  if (f.is(k::kSilence)) {
    ++counters.faultsFired;
    silentUntil = ex.now() + f.duration.value_or(1s);
    for (auto& p : ports) {
      p->queue.clear();
      p->txTimer.cancel();
    }
    silenceTimer.armAt(*silentUntil, [this] {
      silentUntil.reset();
      for (auto& p : ports) pump(*p);
    });
    return Status::ok();
  }
  if (f.is(k::kReset)) {
    ++counters.faultsFired;
    Unit* u = f.bird != 0 ? unitAt(f.bird) : master();
    if (!u) return Status::ok();
    endSilence();
    holdReset(*u);
    startBoot(*u);
    return Status::ok();
  }
  return device::unsupportedFault("the flock", f.kind, supportedFaults());
}

}  // namespace director::fob::emu
