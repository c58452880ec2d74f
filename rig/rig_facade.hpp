// SPDX-License-Identifier: MIT
/// @file
/// @brief What a whole running rig offers the one scenario run body, in
///        virtual time (SimRig) and in real time (LiveRig) alike: its
///        executor, device layer, emulators, line-fault hooks, a way to run
///        time forward and a BMS client connection to its body model.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/bms/client_session.hpp"
#include "core/executor.hpp"
#include "core/link/sim_wire.hpp"
#include "rig/device_layer.hpp"
#include "rig/emulated_rig.hpp"

namespace director::rig {

/// A BMS client joined to a rig's body model; closing it (or destroying
/// it) ends the session.
class BmsConnection {
 public:
  virtual ~BmsConnection() = default;
  virtual void close() = 0;
};

class RigFacade {
 public:
  virtual ~RigFacade() = default;

  [[nodiscard]] virtual Executor& executor() = 0;
  /// Opens the links, powers the emulators, starts the device layer.
  virtual Status start() = 0;
  virtual void stop() = 0;
  [[nodiscard]] virtual DeviceLayer& layer() = 0;
  /// The emulated devices (none of a real rig's devices is emulated).
  [[nodiscard]] virtual EmulatedRig& emulators() = 0;
  /// The wire of a link for line faults; nullptr where the link is a real
  /// line (real time: line faults are not made there).
  [[nodiscard]] virtual link::SimWire* wire(std::string_view name) = 0;
  /// Runs until `done` is true or `limit` passes; true when it was done.
  virtual bool runUntil(const std::function<bool()>& done, Duration limit) = 0;
  /// Runs until the executor's time is `end`.
  virtual void runUntil(Instant end) = 0;
  /// "virtual time" or "real time", for notes.
  [[nodiscard]] virtual std::string_view timeBase() const = 0;
  /// What a report should say about the links ("link eye /dev/pts/3 (emulated)").
  [[nodiscard]] virtual std::vector<std::string> notes() const { return {}; }
  /// A BMS client on the rig's body model with `config`, its records
  /// handed to `handlers`: in virtual time the sans-I/O sessions joined
  /// in memory, in real time a TCP client of the rig's server.
  [[nodiscard]] virtual std::unique_ptr<BmsConnection> connect(
      const bms::SessionConfig& config, bms::ClientSession::Handlers handlers, Status& status) = 0;
};

}  // namespace director::rig
