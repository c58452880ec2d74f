// SPDX-License-Identifier: MIT
#include "rig/sim_rig.hpp"

namespace director::rig {
namespace {

std::unique_ptr<link::SimWire> makeWire(VirtualScheduler& scheduler, std::string name,
                                        const link::LineSettings& device) {
  link::SimWireConfig c;
  c.name = std::move(name);
  c.device = device;
  c.host = link::serial8N1(9600);  // until the driver sets its line
  return std::make_unique<link::SimWire>(scheduler, c);
}

}  // namespace

SimRig::SimRig(VirtualScheduler& scheduler, const RigFile& rig,
               const motion::ScriptedSubject& subject, body::SubjectCalibration calibration,
               std::uint64_t seed)
    : scheduler_(scheduler), rig_(rig) {
  HostLinks hosts;
  DeviceLinks devices;
  if (rig_.flock) {
    for (std::size_t i = 0; i < rig_.flock->links.size(); ++i) {
      flockWires_.push_back(
          makeWire(scheduler, "flock" + std::to_string(i + 1), flockLine(*rig_.flock)));
      hosts.flock.push_back(&flockWires_.back()->host());
      devices.flock.push_back(&flockWires_.back()->device());
    }
  }
  for (const GloveSpec& g : rig_.gloves) {
    const auto i = static_cast<std::size_t>(g.side);
    gloveWires_[i] =
        makeWire(scheduler, std::string(deviceName(gloveDevice(g.side))), gloveLine(g));
    hosts.glove[i] = &gloveWires_[i]->host();
    devices.glove[i] = &gloveWires_[i]->device();
  }
  if (rig_.eye) {
    eyeWire_ = makeWire(scheduler, "eye", eyeLine(*rig_.eye));
    hosts.eye = &eyeWire_->host();
    devices.eye = &eyeWire_->device();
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

void SimRig::stop() {
  layer_->stop();
}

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

link::SimWire* SimRig::flockWire(std::size_t i) {
  return i < flockWires_.size() ? flockWires_[i].get() : nullptr;
}
link::SimWire* SimRig::gloveWire(body::Side side) {
  return gloveWires_[static_cast<std::size_t>(side)].get();
}
link::SimWire* SimRig::eyeWire() {
  return eyeWire_.get();
}

link::SimWire* SimRig::wire(DeviceId id) {
  switch (id) {
    case DeviceId::Flock:
      return flockWire(0);
    case DeviceId::LeftGlove:
      return gloveWire(body::Side::Left);
    case DeviceId::RightGlove:
      return gloveWire(body::Side::Right);
    case DeviceId::Eye:
      return eyeWire();
  }
  return nullptr;
}

}  // namespace director::rig
