// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock's EXAMINE and CHANGE (§6): one row per
///        parameter saying what EXAMINE answers and what CHANGE does; the
///        parameter's lengths, target and firmware limit are the driver's
///        row (drivers/flock_of_birds/protocol.hpp), which the host session
///        reads too. Also the status words and auto-configuration.
#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

std::uint16_t FlockDevice::Impl::statusWord(Unit& u, const Port& p) {
  using namespace status;
  std::uint16_t w = 0;
  if (u.address == 1 && !standalone()) w |= kMaster;
  if (u.initialised) w |= kInitialised;
  if (u.statusError) w |= kError;
  const bool running = unitRunning(u) && !sleeping && !fatal;
  if (running) w |= kRunning;
  if (syncType == 8) w |= kHostSync;
  if (config.addressing != AddressingMode::Normal) w |= kExpandedAddressing;
  if (syncType >= 1 && syncType <= 3) w |= kCrtSync;
  if (syncType == 0) w |= kNoSync;
  if (p.xoff && masterLike(u)) w |= kXoff;
  // §6.3 UNCERTAIN: "B5 same as B12" read as B5 = NOT B12.
  if (!running) w |= kSleep;
  w |= static_cast<std::uint16_t>(static_cast<unsigned>(u.format) << kFormatShift);
  const bool streaming =
      std::any_of(ports.begin(), ports.end(), [&](const std::unique_ptr<Port>& q) {
        return q->stream && (q->stream->unit == indexOf(u) || (q->stream->group && u.inFlock));
      });
  if (streaming) w |= kStream;
  return w;
}

std::uint8_t FlockDevice::Impl::systemStatusByte(Unit& u) {
  using namespace system_status;
  if (!u.up()) return 0;
  std::uint8_t b = kAccessible;
  // §11.5: before auto-configuration only bit 7 is reported.
  if (!standalone() && configuredUnits == 0) return b;
  if (!standalone() && !u.inFlock) return b;
  if (!sleeping && !fatal) b |= kRunning;
  if (u.hasSensor()) b |= kHasSensor;
  if (u.config.kind == UnitKind::Erc) b |= kErt;
  for (int i = 0; i < u.transmitters(); ++i) b |= static_cast<std::uint8_t>(1U << i);
  return b;
}

bytes::Bytes FlockDevice::Impl::autoConfigReply() {
  // §6.3: mode byte, then "devices" and "dependents" words (LS byte
  // first, UNCERTAIN). Dependents (our reading): running units whose
  // sensor uses the flock's transmitter.
  const int n = std::max(configuredUnits, 0);
  std::vector<std::uint16_t> devices(8, 0), dependents(8, 0);
  auto setBit = [](std::vector<std::uint16_t>& words, int address) {
    if (address <= 14) {
      words[0] |= static_cast<std::uint16_t>(1U << address);
    } else if (address <= 30) {
      words[1] |= static_cast<std::uint16_t>(1U << (address - 15));
    } else {
      const int k = address - 31;
      words[static_cast<std::size_t>(2 + k / 16)] |= static_cast<std::uint16_t>(1U << (k % 16));
    }
  };
  for (auto& u : units) {
    if (u->address >= 1 && u->address <= n && u->inFlock) {
      setBit(devices, u->address);
      if (u->hasSensor()) setBit(dependents, u->address);
    }
  }
  bytes::Bytes out{static_cast<std::uint8_t>(n > 0 ? 1 : 0)};
  bytes::putU16LE(out, devices[0]);
  bytes::putU16LE(out, dependents[0]);
  if (config.addressing != AddressingMode::Normal) bytes::putU16LE(out, devices[1]);
  if (config.addressing == AddressingMode::SuperExpanded) {
    for (std::size_t k = 2; k < 8; ++k) bytes::putU16LE(out, devices[k]);
  }
  return out;
}

namespace {

using Impl = FlockDevice::Impl;
using Data = std::span<const std::uint8_t>;

bytes::Bytes plainWords(std::span<const std::int16_t> ws) {
  bytes::Bytes out;
  for (std::int16_t w : ws) putPlainWord(out, w);
  return out;
}
bytes::Bytes plainWord(std::int64_t v) {
  bytes::Bytes out;
  putPlainWord(out, static_cast<std::int16_t>(static_cast<std::uint16_t>(v)));
  return out;
}
template <std::size_t N>
void readWords(Data d, std::array<std::int16_t, N>& out) {
  for (std::size_t i = 0; i < N; ++i) out[i] = getPlainWord(d, 2 * i);
}
// Outside 20..144 Hz is refused (our choice, §6.3).
bool rateOk(double hz) { return hz >= kMinMeasurementRateHz && hz <= kMaxMeasurementRateHz; }

/// One parameter: what EXAMINE answers, what CHANGE does (false: refused
/// with error 6). A read-only parameter has no `change`.
struct ParamRow {
  std::uint8_t number;
  bytes::Bytes (*examine)(Impl& f, Unit& t, const Port& p);
  bool (*change)(Impl& f, Unit& t, Data d);
  bool fbbMaster = false;  ///< CHANGE needs a flock master (params 35, 50)
};

const ParamRow kRows[] = {
    {param::kBirdStatus,
     [](Impl& f, Unit& t, const Port& p) {
       const bytes::Bytes out = plainWord(f.statusWord(t, p));
       t.statusError = false;  // §6.3: reading the status clears B13
       return out;
     },
     nullptr},
    {param::kSoftwareRevision,
     [](Impl& f, Unit& t, const Port&) {
       // §6.2 notes: an ERC's major revision is one higher (VESS).
       return bytes::Bytes{static_cast<std::uint8_t>(f.config.firmwareMajor +
                                                     (t.config.kind == UnitKind::Erc ? 1 : 0)),
                           f.config.firmwareMinor};
     },
     nullptr},
    {param::kCrystalSpeed,
     [](Impl& f, Unit&, const Port&) {
       return bytes::Bytes{static_cast<std::uint8_t>(f.config.crystalMHz), 0};
     },
     nullptr},
    {param::kPositionScaling,
     [](Impl&, Unit& t, const Port&) {
       return bytes::Bytes{static_cast<std::uint8_t>(t.positionScale72 ? 1 : 0), 0};
     },
     [](Impl&, Unit& t, Data d) {
       t.positionScale72 = d[0] != 0;
       return true;
     }},
    {param::kFilterOnOff, [](Impl&, Unit& t, const Port&) { return bytes::Bytes{t.filterFlags, 0}; },
     [](Impl&, Unit& t, Data d) {
       t.filterFlags = d[0] & 0x07;
       return true;
     }},
    {param::kAlphaMin, [](Impl&, Unit& t, const Port&) { return plainWords(t.alphaMin); },
     [](Impl&, Unit& t, Data d) {
       readWords(d, t.alphaMin);
       return true;
     }},
    {param::kMeasurementRateCount,
     [](Impl& f, Unit&, const Port&) { return plainWord(f.rateCount); },
     [](Impl& f, Unit&, Data d) {
       const auto count = static_cast<std::uint16_t>(getPlainWord(d, 0));
       if (count == 0 || !rateOk(measurementRateHz(count, f.config.crystalMHz))) return false;
       f.rateCount = count;
       if (f.flockRunning()) f.restartMeasurement(f.ex.now());
       return true;
     }},
    {param::kMeasurementRate,
     [](Impl& f, Unit&, const Port&) {
       return plainWord(std::lround(measurementRateHz(f.rateCount, f.config.crystalMHz) * 256.0));
     },
     [](Impl& f, Unit&, Data d) {
       const double hz = static_cast<std::uint16_t>(getPlainWord(d, 0)) / 256.0;
       if (!rateOk(hz)) return false;
       f.rateCount = measurementCountFor(hz, f.config.crystalMHz);  // §6.3: keep 6 and 7 consistent
       if (f.flockRunning()) f.restartMeasurement(f.ex.now());
       return true;
     }},
    {param::kDataReadyOutput,
     [](Impl& f, Unit&, const Port&) {
       return bytes::Bytes{static_cast<std::uint8_t>(f.dataReady ? 1 : 0)};
     },
     [](Impl& f, Unit&, Data d) {
       f.dataReady = d[0] != 0;
       return true;
     }},
    {param::kDataReadyCharacter,
     [](Impl& f, Unit&, const Port&) { return bytes::Bytes{f.dataReadyChar}; },
     [](Impl& f, Unit&, Data d) {
       f.dataReadyChar = d[0];
       return true;
     }},
    {param::kErrorCode,
     [](Impl&, Unit& t, const Port&) {
       // §7: reading param 10 resets the error register to 0.
       const bytes::Bytes out{t.errors.empty() ? std::uint8_t{0} : t.errors.front().first};
       t.errors.clear();
       return out;
     },
     nullptr},
    {param::kErrorDetectMask, [](Impl&, Unit& t, const Port&) { return bytes::Bytes{t.errorMask}; },
     [](Impl&, Unit& t, Data d) {
       if (d[0] != 0 && d[0] != 1 && d[0] != 3) return false;
       t.errorMask = d[0];
       return true;
     }},
    {param::kDcFilterVm, [](Impl&, Unit& t, const Port&) { return plainWords(t.vm); },
     [](Impl&, Unit& t, Data d) {
       readWords(d, t.vm);
       return true;
     }},
    {param::kAlphaMax, [](Impl&, Unit& t, const Port&) { return plainWords(t.alphaMax); },
     [](Impl&, Unit& t, Data d) {
       readWords(d, t.alphaMax);
       return true;
     }},
    {param::kSuddenOutputLock,
     [](Impl&, Unit& t, const Port&) { return bytes::Bytes{t.suddenLock}; },
     [](Impl&, Unit& t, Data d) {
       t.suddenLock = d[0] ? 1 : 0;
       return true;
     }},
    {param::kSystemModelId,
     [](Impl&, Unit& t, const Port&) {
       const std::string_view model = t.config.kind == UnitKind::Erc ? kModelErc : kModelBird;
       return bytes::Bytes(model.begin(), model.end());
     },
     nullptr},
    {param::kExpandedErrorCode,
     [](Impl&, Unit& t, const Port&) {
       // §7: VR Juggler reads this until 0, draining queued errors.
       if (t.errors.empty()) return bytes::Bytes{0, 0};
       const bytes::Bytes out{t.errors.front().first, t.errors.front().second};
       t.errors.pop_front();
       return out;
     },
     nullptr},
    {param::kXyzReferenceFrame,
     [](Impl&, Unit& t, const Port&) { return bytes::Bytes{t.xyzReference}; },
     [](Impl&, Unit& t, Data d) {
       t.xyzReference = d[0] ? 1 : 0;
       return true;
     }},
    {param::kTransmitterMode,
     [](Impl& f, Unit&, const Port&) { return bytes::Bytes{f.transmitterMode}; },
     [](Impl& f, Unit&, Data d) {
       if (d[0] > 2) return false;
       f.transmitterMode = d[0];
       return true;
     }},
    // §6.2 UNCERTAIN: binary 0/1/3 (the majority), not VESS's ASCII digit.
    {param::kAddressingMode,
     [](Impl& f, Unit&, const Port&) {
       return bytes::Bytes{static_cast<std::uint8_t>(f.config.addressing)};
     },
     nullptr},
    {param::kLineFrequency,
     [](Impl&, Unit& t, const Port&) { return bytes::Bytes{t.lineFrequency}; },
     [](Impl&, Unit& t, Data d) {
       t.lineFrequency = d[0];
       return true;
     }},
    {param::kFbbAddress,
     [](Impl&, Unit& t, const Port&) { return bytes::Bytes{static_cast<std::uint8_t>(t.address)}; },
     nullptr},
    {param::kHemisphere,
     [](Impl&, Unit& t, const Port&) {
       // §9 pitfall 18: meaningful only if last set through param 22.
       const auto h = t.hemisphereParam.value_or(std::array<std::uint8_t, 2>{0, 0});
       return bytes::Bytes{h[0], h[1]};
     },
     [](Impl&, Unit& t, Data d) {
       const HemisphereInfo* h = hemisphereFromBytes(d[0], d[1]);
       if (!h) return false;
       t.hemisphere = h->hemisphere;
       t.hemisphereParam = std::array<std::uint8_t, 2>{d[0], d[1]};
       return true;
     }},
    {param::kAngleAlign2,
     [](Impl&, Unit& t, const Port&) {
       return plainWords(t.align2Param.value_or(std::array<std::int16_t, 3>{}));
     },
     [](Impl&, Unit& t, Data d) {
       t.align2Param =
           std::array<std::int16_t, 3>{getPlainWord(d, 0), getPlainWord(d, 2), getPlainWord(d, 4)};
       t.align = rotationFromAngles(Impl::anglesFromWords(d));
       return true;
     }},
    {param::kReferenceFrame2,
     [](Impl& f, Unit&, const Port&) {
       return plainWords(f.reference2Param.value_or(std::array<std::int16_t, 3>{}));
     },
     [](Impl& f, Unit&, Data d) {
       f.reference2Param =
           std::array<std::int16_t, 3>{getPlainWord(d, 0), getPlainWord(d, 2), getPlainWord(d, 4)};
       f.referenceFrame = rotationFromAngles(Impl::anglesFromWords(d));
       return true;
     }},
    {param::kBirdSerial, [](Impl&, Unit& t, const Port&) { return plainWord(t.config.birdSerial); },
     nullptr},
    {param::kSensorSerial,
     [](Impl&, Unit& t, const Port&) { return plainWord(t.config.sensorSerial); }, nullptr},
    {param::kTransmitterSerial,
     [](Impl&, Unit& t, const Port&) { return plainWord(t.config.transmitterSerial); }, nullptr},
    {param::kMetalDetection, [](Impl&, Unit& t, const Port&) { return plainWords(t.metalParams); },
     [](Impl&, Unit& t, Data d) {
       readWords(d, t.metalParams);
       t.metalFlag = t.metalParams[0] >= 1 ? 1 : 0;
       return true;
     }},
    {param::kReportRate,
     [](Impl& f, Unit&, const Port&) { return bytes::Bytes{static_cast<std::uint8_t>(f.divisor)}; },
     [](Impl& f, Unit&, Data d) {
       if (d[0] < 1 || d[0] > 127) return false;
       f.divisor = d[0];
       return true;
     }},
    {param::kHostResponseDelay, [](Impl&, Unit& t, const Port&) { return plainWord(t.hostDelay); },
     [](Impl&, Unit& t, Data d) {
       t.hostDelay = getPlainWord(d, 0);
       return true;
     }},
    {param::kGroupMode,
     [](Impl& f, Unit&, const Port&) { return bytes::Bytes{static_cast<std::uint8_t>(f.group ? 1 : 0)}; },
     [](Impl& f, Unit&, Data d) {
       if (d[0] > 1) return false;
       f.group = d[0] == 1;
       return true;
     },
     true},
    {param::kSystemStatus,
     [](Impl& f, Unit& t, const Port&) {
       const std::size_t n = paramInfo(param::kSystemStatus)->replyLength(f.config.addressing);
       bytes::Bytes out(n, 0);
       if (f.standalone()) {
         // §6.3 UNCERTAIN for a standalone unit; it reports itself first.
         out[0] = f.systemStatusByte(t);
       } else {
         for (std::size_t a = 1; a <= n; ++a) {
           if (Unit* u = f.unitAt(static_cast<int>(a))) out[a - 1] = f.systemStatusByte(*u);
         }
       }
       return out;
     },
     nullptr},
    {param::kAutoConfig, [](Impl& f, Unit&, const Port&) { return f.autoConfigReply(); },
     [](Impl& f, Unit& t, Data d) {
       f.autoConfigure(t, d[0]);  // raises its own errors
       return true;
     },
     true},
};

const ParamRow* rowOf(std::uint8_t number) {
  for (const ParamRow& r : kRows) {
    if (r.number == number) return &r;
  }
  return nullptr;
}

}  // namespace

bool FlockDevice::Impl::hasParameter(const ParamInfo* info) const {
  // §6.2 notes: a parameter newer than the firmware is unknown to it.
  return info && rowOf(info->number) &&
         info->availableOn(config.firmwareMajor, config.firmwareMinor);
}

void FlockDevice::Impl::examine(Port& p, Unit& t, std::uint8_t number, Instant replyAt) {
  const ParamInfo* info = paramInfo(number);
  if (!hasParameter(info)) {
    raise(t, error::kInvalidCommand);
    return;
  }
  if (!checkTarget(t, info->target)) return;
  enqueue(p, rowOf(number)->examine(*this, t, p), false, replyAt);
}

void FlockDevice::Impl::change(Unit& t, std::uint8_t number, std::span<const std::uint8_t> d) {
  const ParamInfo* info = paramInfo(number);
  const ParamRow* row = hasParameter(info) ? rowOf(number) : nullptr;
  if (!row || !info->changeData || !row->change) {
    raise(t, error::kInvalidCommand);
    return;
  }
  if (row->fbbMaster ? !requireFbbMaster(t) : !checkTarget(t, info->target)) return;
  if (!row->change(*this, t, d)) raise(t, error::kInvalidCommand);
}

void FlockDevice::Impl::autoConfigure(Unit& t, int n) {
  // §6.3 CHANGE 50: use the units at 1..N (contiguous; an ERC counts).
  if (n < 1 || n > maxUnitAddress(config.addressing)) {
    raise(t, error::kInvalidCommand);
    return;
  }
  for (auto& p : ports) endStream(*p);  // "stream mode must be stopped first"
  flockDown();
  fatal = false;  // "re-sending it reconfigures the flock or clears errors"
  for (int a = 1; a <= n; ++a) {
    Unit* u = unitAt(a);
    if (!u || !u->up()) {
      raise(t, error::kNoFbbResponse, static_cast<std::uint8_t>(a));
      return;
    }
  }
  int transmitterUnit = -1;
  for (auto& u : units) {
    if (u->address >= 1 && u->address <= n && u->hasTransmitter()) {
      transmitterUnit = indexOf(*u);
      break;
    }
  }
  if (transmitterUnit < 0) {
    raise(t, error::kTransmitterNotAccessible);
    return;
  }
  for (auto& u : units) {
    u->inFlock = u->address >= 1 && u->address <= n;
    u->initialised = u->inFlock;
  }
  configuredUnits = n;
  activeTransmitterUnit = transmitterUnit;
  activeTransmitterNumber = 0;
  sleeping = false;
  ++counters.autoConfigs;
  busyUntil = ex.now() + config.autoConfigBusy;
  restartMeasurement(busyUntil);
}

}  // namespace director::fob::emu
