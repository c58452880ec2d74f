// SPDX-License-Identifier: MIT
/// @file
/// @brief "Third-party driver" conformance: the exact init sequences of VRPN and VR Juggler (§1.6)
///        replayed against the device model, with their waits and their own record arithmetic
///        (written here independently of Director's codec). If these pass, drivers that follow the
///        manual work unmodified.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/link/sim_wire.hpp"
#include "core/scheduler.hpp"
#include "emulators/flock_of_birds/flock_device.hpp"

namespace director::fob::emu {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// A host written the way the third-party drivers are: bytes out, waits,
/// blocking reads of a known length.
class ScriptedHost {
 public:
  ScriptedHost(VirtualScheduler& sched, link::HostEnd& end) : sched_(sched), end_(end) {
    end_.onReceive([this](std::span<const std::uint8_t> b, Instant) {
      rx_.insert(rx_.end(), b.begin(), b.end());
    });
  }
  void rts(bool on) { ASSERT_TRUE(end_.setRts(on).isOk()); }
  void wait(Duration d) { sched_.runFor(d); }
  void send(std::initializer_list<std::uint8_t> bytes) {
    const Bytes b(bytes);
    end_.write(b);
  }
  void flush() {
    sched_.runFor(1ms);
    rx_.clear();
  }
  /// Reads exactly n bytes, waiting up to `timeout` (as the drivers do).
  Bytes read(std::size_t n, Duration timeout = 2s) {
    const Instant end = sched_.now() + timeout;
    while (rx_.size() < n && sched_.now() < end) sched_.runFor(1ms);
    const std::size_t k = std::min(n, rx_.size());
    Bytes out(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(k));
    rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(k));
    return out;
  }
  std::size_t pending() const { return rx_.size(); }

 private:
  VirtualScheduler& sched_;
  link::HostEnd& end_;
  Bytes rx_;
};

/// VRPN's word arithmetic (vrpn_Flock.C): mask the flag, shift LS left 1,
/// combine with MS, shift the word left 1.
std::int16_t vrpnWord(std::uint8_t ls, std::uint8_t ms) {
  auto lsb = static_cast<std::uint16_t>(ls & 0x7F);
  lsb = static_cast<std::uint16_t>(lsb << 1);
  auto w = static_cast<std::uint16_t>((ms << 8) | lsb);
  w = static_cast<std::uint16_t>(w << 1);
  return static_cast<std::int16_t>(w);
}

/// VR Juggler's (FlockStandalone.cpp): (MS & 0x7f) << 9 | (LS & 0x7f) << 2.
std::int16_t juggler(std::uint8_t ls, std::uint8_t ms) {
  return static_cast<std::int16_t>(((ms & 0x7F) << 9) | ((ls & 0x7F) << 2));
}

BirdReading restingPose(int address) {
  BirdReading r;
  r.positionIn = {12.0 + address, 2.0 * address, 4.0};  // +Z: the Lower hemisphere VRPN asks for
  return r;
}

struct Flock {
  explicit Flock(FlockConfig config, std::uint32_t baud = 38400)
      : wire(sched,
             [&] {
               link::SimWireConfig c;
               c.device = link::serial8N1(baud);
               c.host = link::serial8N1(baud);  // both drivers default to 38400 (§1.3)
               c.hostReceiveBuffer = 1 << 20;
               return c;
             }()),
        device(sched, std::move(config), source),
        host(sched, wire.host()) {
    for (int a = 0; a <= 14; ++a) source.set(a, restingPose(a));
    EXPECT_TRUE(device.attach(wire.device()).isOk());
  }
  VirtualScheduler sched;
  link::SimWire wire;
  StaticSource source;
  FlockDevice device;
  ScriptedHost host;
};

// --- VRPN vrpn_Tracker_Flock::reset (§1.6) -----------------------------------------

void runVrpn(int sensors, bool useErt) {
  FlockConfig config = FlockConfig::flock(sensors, useErt, 38400);
  Flock f(config);
  ScriptedHost& h = f.host;
  const int units = sensors + (useErt ? 1 : 0);

  // RTS high 1000 ms, RTS low, wait 2000 ms.
  h.rts(true);
  h.wait(1000ms);
  h.rts(false);
  h.wait(2000ms);
  // 'B', wait 5000 ms (leaves stream mode; before auto-config it answers nothing).
  h.send({'B'});
  h.wait(5000ms);
  // P 50 N, wait 10000 ms.
  h.send({'P', 50, static_cast<std::uint8_t>(units)});
  h.wait(10000ms);
  // P 35 1, then per sensor F0+a ']' and F0+a 'L' 0C 00 (+Z hemisphere).
  h.send({'P', 35, 1});
  for (int i = 0; i < sensors; ++i) {
    const auto a = static_cast<std::uint8_t>(0xF0 + i + 1 + (useErt ? 1 : 0));
    h.send({a, ']'});
    h.send({a, 'L', 0x0C, 0x00});
  }
  // Flush, O 36, wait 500 ms, read 14 bytes; every unit must be accessible
  // and running (VRPN requires bits 7 and 6).
  h.flush();
  h.send({'O', 36});
  h.wait(500ms);
  const Bytes status = h.read(14);
  ASSERT_EQ(status.size(), 14u);
  for (int a = 1; a <= units; ++a) EXPECT_EQ(status[a - 1] & 0xC0, 0xC0) << "unit " << a;
  for (int a = units + 1; a <= 14; ++a) EXPECT_EQ(status[a - 1], 0) << "unit " << a;
  // O 2 O 6, read 4: [MHz, 0, cntLS, cntMS]; VRPN computes the rate.
  h.send({'O', 2, 'O', 6});
  const Bytes rate = h.read(4);
  ASSERT_EQ(rate.size(), 4u);
  EXPECT_EQ(rate[1], 0);
  const double clockUs = 8.0 / rate[0];
  const double count = rate[2] | (rate[3] << 8);
  const double hz = 1000.0 / (4 * (count * clockUs / 1000.0) + 0.3);
  EXPECT_NEAR(hz, 100.0, 0.01);
  // '@': group records, POSITION/QUATERNION + address, sensor addr - 1 - useERT.
  h.send({'@'});
  h.wait(500ms);
  const double fs = useErt ? 144.0 : 36.0;
  for (int set = 0; set < 20; ++set) {
    for (int i = 0; i < sensors; ++i) {
      const Bytes r = h.read(15);
      ASSERT_EQ(r.size(), 15u);
      ASSERT_EQ(r[0] & 0x80, 0x80) << "set " << set << " sensor " << i;  // phasing bit
      for (std::size_t k = 1; k < 15; ++k) ASSERT_EQ(r[k] & 0x80, 0) << "byte " << k;
      const int sensor = r[14] - 1 - (useErt ? 1 : 0);
      ASSERT_EQ(sensor, i);
      const BirdReading truth = restingPose(r[14]);
      for (int axis = 0; axis < 3; ++axis) {
        const double inches = vrpnWord(r[2 * axis], r[2 * axis + 1]) * fs / 32768.0;
        EXPECT_NEAR(inches, truth.positionIn[axis], fs * 4 / 32768);
      }
      // Identity orientation: q0 = 0x7FFF, the rest 0.
      EXPECT_NEAR(vrpnWord(r[6], r[7]) / 32768.0, 1.0, 1e-3);
      for (int q = 1; q < 4; ++q) EXPECT_EQ(vrpnWord(r[6 + 2 * q], r[7 + 2 * q]), 0);
    }
  }
  // Shutdown: 'B' then 'G' (§1.6).
  h.send({'B'});
  h.send({'G'});
  h.wait(100ms);
  EXPECT_TRUE(f.device.status().sleeping);
  EXPECT_EQ(f.device.counters().invalidCommands, 0u);
}

TEST(FobConformanceVrpn, FourSensorsNoErt) {
  runVrpn(4, false);
}
TEST(FobConformanceVrpn, TwoSensorsWithErt) {
  runVrpn(2, true);
}

// --- VR Juggler FlockStandalone::open (§1.6) -----------------------------------------

void runVrJuggler(int birds) {
  const bool standalone = birds == 1;
  Flock f(standalone ? FlockConfig::standalone(38400) : FlockConfig::flock(birds, false, 38400));
  ScriptedHost& h = f.host;
  // Open and assert RTS 200 ms, close (RTS drops); reopen: RTS high 1000 ms,
  // low 1000 ms, flush.
  h.rts(true);
  h.wait(200ms);
  h.rts(false);
  h.rts(true);
  h.wait(1000ms);
  h.rts(false);
  h.wait(1000ms);
  h.flush();
  // Software revision, model id; 19 and 21 because firmware >= 3.67.
  h.send({'O', 1});
  const Bytes rev = h.read(2);
  ASSERT_EQ(rev.size(), 2u);
  const double firmware = rev[0] + rev[1] / 100.0;
  EXPECT_NEAR(firmware, 3.67, 1e-9);
  h.send({'O', 15});
  const Bytes model = h.read(10);
  EXPECT_EQ(std::string(model.begin(), model.end()), "6DFOB     ");
  ASSERT_GE(firmware, 3.67);
  h.send({'O', 19});
  EXPECT_EQ(h.read(1), Bytes{0});  // normal addressing, binary
  h.send({'O', 21});
  EXPECT_EQ(h.read(1), Bytes{static_cast<std::uint8_t>(standalone ? 0 : 1)});
  int flockSize = 1;
  if (!standalone) {
    // System status; the first non-accessible address ends the flock.
    h.send({'O', 36});
    const Bytes status = h.read(14);
    ASSERT_EQ(status.size(), 14u);
    flockSize = 0;
    while (flockSize < 14 && (status[static_cast<std::size_t>(flockSize)] & 0x80)) ++flockSize;
    EXPECT_EQ(flockSize, birds);
    // Bird status per address.
    for (int a = 1; a <= flockSize; ++a) {
      h.send({static_cast<std::uint8_t>(0xF0 + a), 'O', 0});
      const Bytes s = h.read(2);
      ASSERT_EQ(s.size(), 2u);
      EXPECT_EQ((s[1] & 0x80) != 0, a == 1) << "master bit of bird " << a;
      EXPECT_EQ(s[1] & 0x20, 0) << "error bit of bird " << a;
    }
    h.send({'P', 35, 1});
  } else {
    h.send({'O', 0});
    const Bytes s = h.read(2);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NE(s[1] & 0x10, 0);  // running
  }
  // Hemisphere (LOWER) and format (POSITION/ANGLES) per unit.
  for (int a = standalone ? 0 : 1; a <= (standalone ? 0 : flockSize); ++a) {
    if (standalone) {
      h.send({'L', 0x0C, 0x00});
      h.send({'Y'});
    } else {
      h.send({static_cast<std::uint8_t>(0xF0 + a), 'L', 0x0C, 0x00});
      h.send({static_cast<std::uint8_t>(0xF0 + a), 'Y'});
    }
  }
  h.wait(1000ms);
  if (!standalone) {
    h.send({'P', 50, static_cast<std::uint8_t>(flockSize)});
    h.wait(1500ms);
  }
  // Check the error (param 16) in a loop until 0.
  int reads = 0;
  for (;;) {
    h.send({'O', 16});
    const Bytes e = h.read(2);
    ASSERT_EQ(e.size(), 2u);
    ++reads;
    if (e[0] == 0) break;
    ASSERT_LT(reads, 10) << "error " << int(e[0]) << " keeps coming";
  }
  EXPECT_EQ(reads, 1);  // nothing went wrong
  // Stream; a phasing bit only at the start of each bird's block.
  h.send({'@'});
  h.wait(200ms);
  const std::size_t block = standalone ? 12 : 13;
  for (int set = 0; set < 10; ++set) {
    for (int a = 1; a <= flockSize; ++a) {
      const Bytes r = h.read(block);
      ASSERT_EQ(r.size(), block);
      ASSERT_EQ(r[0] & 0x80, 0x80);
      for (std::size_t k = 1; k < block; ++k) ASSERT_EQ(r[k] & 0x80, 0);
      const int address = standalone ? 0 : r[12];
      if (!standalone) {
        EXPECT_EQ(address, a);
      }
      const BirdReading truth = restingPose(address);
      EXPECT_NEAR(juggler(r[0], r[1]) * 36.0 / 32768, truth.positionIn[0], 36.0 * 4 / 32768);
      for (int w = 3; w < 6; ++w) EXPECT_EQ(juggler(r[2 * w], r[2 * w + 1]), 0);  // zero angles
    }
  }
  // Close: '?', wait 500 ms, flush, 'G'.
  h.send({'?'});
  h.wait(500ms);
  h.flush();
  h.wait(100ms);
  EXPECT_EQ(h.pending(), 0u);
  h.send({'G'});
  h.wait(50ms);
  EXPECT_TRUE(f.device.status().sleeping);
  EXPECT_EQ(f.device.counters().invalidCommands, 0u);
  EXPECT_EQ(f.device.counters().rtsResets, 2u);  // RTS dropped twice after being high
}

TEST(FobConformanceVrJuggler, Standalone) {
  runVrJuggler(1);
}
TEST(FobConformanceVrJuggler, FlockOfFour) {
  runVrJuggler(4);
}

// --- IGSTK / OpenTracker waits (§1.6, §8): the shortest a driver allows ---

TEST(FobConformanceWaits, OpenTrackersShortWaitsAreEnough) {
  // RTS high 100 ms, low, 300 ms; '/' to the master, P 35 0, 600 ms, P 50 n,
  // 600 ms, ']' to each bird 300 ms apart, P 35 1, 500 ms, F0+master '@'.
  Flock f(FlockConfig::flock(3, false, 115200), 115200);
  ScriptedHost& h = f.host;
  h.rts(true);
  h.wait(100ms);
  h.rts(false);
  h.wait(300ms);
  h.send({'/'});
  h.send({'P', 35, 0});
  h.wait(600ms);
  h.send({'P', 50, 3});
  h.wait(600ms);
  for (std::uint8_t a = 1; a <= 3; ++a) {
    h.send({static_cast<std::uint8_t>(0xF0 + a), ']'});
    h.wait(300ms);
  }
  h.send({'P', 35, 1});
  h.wait(500ms);
  h.flush();
  h.send({0xF1, '@'});
  h.wait(100ms);
  const Bytes r = h.read(45);
  ASSERT_EQ(r.size(), 45u);  // three 15-byte records
  EXPECT_EQ(r[14], 1);
  EXPECT_EQ(r[29], 2);
  EXPECT_EQ(r[44], 3);
  EXPECT_EQ(f.device.counters().invalidCommands, 0u);
}

}  // namespace
}  // namespace director::fob::emu
