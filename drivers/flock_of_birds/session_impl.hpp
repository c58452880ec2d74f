// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock session's insides, shared by its two files: session.cpp
///        (events, records, the watchdog, polling, requests and recovery)
///        and init_plans.cpp (the reset, initialisation, start and pause
///        plans). Internal to drivers/flock_of_birds/.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/device/step_program.hpp"
#include "core/device/stream_loss.hpp"
#include "drivers/flock_of_birds/codec.hpp"
#include "drivers/flock_of_birds/session.hpp"

namespace director::fob {

/// A step of a Flock plan: its replies are EXAMINE bytes (empty when an
/// optional EXAMINE went unanswered).
using FlockStep = device::Step<bytes::Bytes>;

struct Session::Impl {
  struct Port {
    link::HostEnd* end = nullptr;
    RecordDecoder decoder;
    int unitAddress = 0;
  };
  struct Bird {
    int address = 0;
    int port = 0;
    Format format = Format::PositionAngles;
    BirdCounters counters;
    device::StreamLossMeter loss;  ///< stream gaps and unanswered POINTs
    std::uint64_t sequence = 0;
    bool awaiting = false;  ///< point mode: requested, not yet received
  };

  Impl(Executor& e, std::vector<link::HostEnd*> endPorts, SessionConfig config);

  Executor& ex;
  SessionConfig cfg;
  std::vector<Port> ports;
  std::vector<Bird> birds;
  SampleHandler sampleHandler;
  EventHandler eventHandler;
  SessionState state = SessionState::Idle;

  device::StepProgram<bytes::Bytes> program;
  std::uint32_t nextTag = 1;
  std::uint32_t awaitTag = 0;  ///< the EXAMINE under way, as the decoder tags its reply
  int awaitPort = -1;
  int timedOutPort = -1;  ///< the port of the EXAMINE that timed out last
  bool draining = false;
  bool forceSoftwareReset = false;

  Timer watchdogTimer;
  Timer pollTimer;
  Timer errorTimer;
  Timer retryTimer;
  Instant lastPollAt{};
  std::optional<Instant> runningSince;
  std::optional<Instant> recoveringSince;

  FlockInfo info;
  ProtocolCounters c;
  device::LinkLoss linkLoss;
  std::vector<std::function<std::vector<FlockStep>()>> pending;

  // --- configuration (session.cpp) ---
  [[nodiscard]] bool isStandalone() const { return cfg.configuration == Configuration::Standalone; }
  [[nodiscard]] bool isFlock() const { return !isStandalone(); }
  [[nodiscard]] bool onePort() const { return cfg.configuration == Configuration::FlockOnePort; }
  [[nodiscard]] int units() const { return cfg.birds + (cfg.erc ? 1 : 0); }
  [[nodiscard]] double fullScale() const;
  [[nodiscard]] Command toBird(const Bird& b, Command command) const;
  /// Ports that stream or answer POINT: the master's, or every bird's.
  [[nodiscard]] std::vector<int> dataPorts() const;
  [[nodiscard]] RecordShape shapeOf(const Bird& b) const;

  // --- events (session.cpp) ---
  void emit(EventCode code, std::string text, int unit = -1, std::uint64_t count = 0);
  void setState(SessionState s);

  // --- the step program (init_plans.cpp) ---
  FlockStep writeStep(int port, Command command) const;
  FlockStep lineStep(bool rts, int port, bool on);
  FlockStep flushStep(int port);
  FlockStep drainStep(Duration d);
  FlockStep examineStep(int port, std::uint8_t parameter,
                        std::function<void(const bytes::Bytes&)> onReply, bool optional = false);
  void abortProgram();
  void startProgram(std::vector<FlockStep> steps);
  void onReply(int portIndex, std::uint32_t tag, const bytes::Bytes& reply);

  // --- plans (init_plans.cpp; docs/flock_of_birds.md, "Init sequences") ---
  [[nodiscard]] bool hardwareResetPossible() const;
  std::vector<FlockStep> resetPlan();
  FlockStep errorReadStep(int reads, bool diagnose);
  std::vector<FlockStep> errorDrainPlan(bool diagnose);
  void reportError(std::uint8_t code, std::uint8_t extra, bool diagnose);
  std::vector<FlockStep> initPlan();
  void updateRate();
  std::vector<FlockStep> startPlan();
  std::vector<FlockStep> pausePlan();
  std::vector<FlockStep> fullPlan();
  [[nodiscard]] Duration planDuration(const std::vector<FlockStep>& steps,
                                      std::size_t extraExamines) const;

  // --- requests, failures, recovery (session.cpp) ---
  void request(std::function<std::vector<FlockStep>()> build);
  void fail(std::string reason);
  void stopTimers();
  void recover(std::string reason, bool watchdog);

  // --- watchdog, polling (session.cpp) ---
  [[nodiscard]] Duration watchdogTick() const { return std::max<Duration>(cfg.watchdogTimeout / 4, 1ms); }
  void armWatchdog();
  void checkWatchdog();
  void poll();
  void pollComplete();

  // --- receiving (session.cpp) ---
  void onBytes(int portIndex, std::span<const std::uint8_t> data, Instant at);
  void closeSegment(Bird& b);
  void deliver(const DecodedRecord& r);
};

}  // namespace director::fob
