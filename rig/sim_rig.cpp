// SPDX-License-Identifier: MIT
/// @file
/// @brief SimRig: one SimWire per link of every adapter, the emulators on
///        their device ends, the device layer on their host ends.
#include "rig/sim_rig.hpp"

#include "core/bms/session.hpp"

namespace director::rig {
namespace {

// A BMS client of the layer's frames over an in-memory byte path: the
// client decodes the same DATA records a TCP client would.
class InMemoryBms final : public BmsConnection {
 public:
  InMemoryBms(VirtualScheduler& scheduler, bms::FrameSource& frames,
              const bms::SessionConfig& config, bms::ClientSession::Handlers handlers)
      : scheduler_(scheduler), client_(config, std::move(handlers)) {
    server_ = std::make_unique<bms::ServerSession>(scheduler, frames, bms::SessionLimits{}, 1,
                                                   [this] { wake(); });
    server_->onBytes(client_.hello());
  }
  void close() override { closed_ = true; }

 private:
  void wake() {
    if (wakePosted_) return;
    wakePosted_ = true;
    scheduler_.post([this] {
      wakePosted_ = false;
      if (closed_) return;
      for (const auto& bytes : server_->takeOutput(scheduler_.now(), 64))
        client_.onBytes(bytes, scheduler_.now());
    });
  }

  VirtualScheduler& scheduler_;
  bms::ClientSession client_;
  std::unique_ptr<bms::ServerSession> server_;
  bool wakePosted_ = false;
  bool closed_ = false;
};

}  // namespace

SimRig::SimRig(VirtualScheduler& scheduler, const RigFile& rig,
               const motion::ScriptedSubject& subject, body::SubjectCalibration calibration,
               std::uint64_t seed)
    : scheduler_(scheduler), rig_(rig) {
  HostLinks hosts;
  DeviceLinks devices;
  for (const auto& adapter : adaptersOf(rig_)) {
    hosts.emplace_back();
    devices.emplace_back();
    for (const LinkPlan& plan : adapter->links()) {
      link::SimWireConfig c;
      c.name = plan.name;
      c.device = plan.line;
      c.host = link::serial8N1(9600);  // until the driver sets its line
      wires_.push_back({plan.name, adapter->name(), std::make_unique<link::SimWire>(scheduler, c)});
      hosts.back().push_back(&wires_.back().wire->host());
      devices.back().push_back(&wires_.back().wire->device());
    }
  }
  emulated_ = std::make_unique<EmulatedRig>(scheduler, rig_, subject, devices, seed);
  layer_ = std::make_unique<DeviceLayer>(scheduler, rig_, std::move(calibration), hosts);
}

SimRig::~SimRig() {
  // The sessions and devices hold references to the wires: drop them first.
  layer_.reset();
  emulated_.reset();
}

Status SimRig::start() {
  if (!emulated_->status()) return emulated_->status();
  return layer_->start();
}

void SimRig::stop() { layer_->stop(); }

bool SimRig::runUntilStreaming(Duration limit) {
  const Instant end = scheduler_.now() + limit;
  while (scheduler_.now() < end) {
    scheduler_.runFor(std::chrono::milliseconds(10));
    // Every device the rig has is fresh and a frame is out. (Parts of a
    // device the rig does not have stay stale in every frame.)
    if (!layer_->frames().latest()) continue;
    bool all = true;
    for (const DeviceStatus& s : layer_->status()) all = all && !s.stale;
    if (all) return true;
  }
  return false;
}

bool SimRig::runUntil(const std::function<bool()>& done, Duration limit) {
  const Instant end = scheduler_.now() + limit;
  while (!done() && scheduler_.now() < end) scheduler_.runFor(std::chrono::milliseconds(10));
  return done();
}

void SimRig::runUntil(Instant end) { scheduler_.runUntil(end); }

std::unique_ptr<BmsConnection> SimRig::connect(const bms::SessionConfig& config,
                                               bms::ClientSession::Handlers handlers, Status&) {
  return std::make_unique<InMemoryBms>(scheduler_, layer_->frames(), config, std::move(handlers));
}

link::SimWire* SimRig::wire(std::string_view name) {
  for (const Wire& w : wires_) {
    if (w.link == name) return w.wire.get();
  }
  for (const Wire& w : wires_) {
    if (w.device == name) return w.wire.get();
  }
  return nullptr;
}

}  // namespace director::rig
