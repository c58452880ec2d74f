// SPDX-License-Identifier: MIT
/// @file
/// @brief Test support: a driver session and a device model joined by SimWires in virtual time,
///        one wire per RS-232 port of the configuration.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "drivers/flock_of_birds/session.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"

namespace director::fob::testing {

struct PairOptions {
  Configuration configuration = Configuration::Standalone;
  int birds = 1;
  bool erc = false;
  DataMode mode = DataMode::Stream;
  std::uint32_t baud = 115200;
  bool modemLines = true;  ///< false: a 3-wire cable or a pty (no RTS: software reset)
  Format format = Format::PositionAngles;
  std::function<void(SessionConfig&)> configureSession;
  std::function<void(emu::FlockConfig&)> configureDevice;
};

/// Each bird holds a pose that differs per address, so a record delivered
/// for the wrong bird shows.
inline emu::BirdReading poseFor(int address) {
  emu::BirdReading r;
  r.positionIn = {10.0 + address, -5.0 + 0.5 * address, 3.5 - address};
  r.orientation = rotationFromAngles({90.0 - 10 * address, 5.0 * address, -45.0 + 7 * address});
  return r;
}

/// A different button value per bird (§4.3).
inline std::uint8_t kButtonValuesFor(int address) {
  return kButtonValues[static_cast<std::size_t>(address) % 4];
}

class Pair {
 public:
  explicit Pair(const PairOptions& o) : options(o) {
    const bool perBird = o.configuration == Configuration::FlockPortPerBird;
    emu::FlockConfig fc = o.configuration == Configuration::Standalone
                              ? emu::FlockConfig::standalone(o.baud)
                              : emu::FlockConfig::flock(o.birds, o.erc, o.baud,
                                                        perBird ? emu::PortLayout::PortPerBird
                                                                : emu::PortLayout::OnePort);
    if (o.configureDevice) o.configureDevice(fc);
    for (const emu::UnitConfig& u : fc.units) source.set(u.address, poseFor(u.address));
    device = std::make_unique<emu::FlockDevice>(sched, fc, source);
    std::vector<link::HostEnd*> hosts;
    auto addWire = [&](int address) {
      link::SimWireConfig wc;
      wc.name = "fob" + std::to_string(address);
      wc.device = link::serial8N1(o.baud);
      wc.host = link::serial8N1(9600);  // the driver sets the baud
      wc.modemLines = o.modemLines;
      wires.push_back(std::make_unique<link::SimWire>(sched, wc));
      hosts.push_back(&wires.back()->host());
      return &wires.back()->device();
    };
    if (perBird) {
      for (const emu::UnitConfig& u : fc.units)
        EXPECT_TRUE(device->attach(u.address, *addWire(u.address)).isOk());
    } else {
      EXPECT_TRUE(device->attach(*addWire(fc.units.front().address)).isOk());
    }
    SessionConfig sc;
    sc.configuration = o.configuration;
    sc.birds = o.birds;
    sc.erc = o.erc;
    sc.mode = o.mode;
    sc.format = o.format;
    sc.line = link::serial8N1(o.baud);
    sc.measurementRateHz = 100.0;
    if (o.configureSession) o.configureSession(sc);
    sessionConfig = sc;
    session = std::make_unique<Session>(sched, hosts, sc);
    session->onSample([this](const Sample& s) {
      auto& track = tracks[s.address];
      if (track.count > 0)
        track.maxGap = std::max(track.maxGap, s.timing.firstByte - track.lastFirst);
      track.lastFirst = s.timing.firstByte;
      ++track.count;
      last[s.address] = s;
    });
    session->onEvent([this](const device::Event& e) { events.push_back(e); });
  }

  /// Starts and runs until the session is running (or `limit` passes).
  bool startAndRun(Duration limit = 20s) {
    EXPECT_TRUE(session->start().isOk());
    return runUntilRunning(limit);
  }
  bool runUntilRunning(Duration limit) {
    const Instant end = sched.now() + limit;
    while (sched.now() < end && session->protocolState() != SessionState::Running) sched.runFor(10ms);
    return session->protocolState() == SessionState::Running;
  }

  std::size_t countEvents(EventCode kind) const {
    std::size_t n = 0;
    for (const auto& e : events) n += is(e, kind) ? 1 : 0;
    return n;
  }
  std::string eventLog() const {
    std::string s;
    for (const auto& e : events) {
      s += formatInstant(e.at) + " " + e.describe() + "\n";
    }
    return s;
  }
  /// Forget per-bird gap tracking (after the start-up transient).
  void resetTracks() {
    for (auto& [a, t] : tracks) t.maxGap = Duration::zero();
  }

  struct Track {
    std::uint64_t count = 0;
    Instant lastFirst{};
    Duration maxGap{};
  };

  PairOptions options;
  VirtualScheduler sched;
  emu::StaticSource source;
  std::vector<std::unique_ptr<link::SimWire>> wires;
  std::unique_ptr<emu::FlockDevice> device;
  SessionConfig sessionConfig;
  std::unique_ptr<Session> session;
  std::map<int, Track> tracks;
  std::map<int, Sample> last;
  std::vector<device::Event> events;
};

}  // namespace director::fob::testing
