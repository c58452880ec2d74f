// SPDX-License-Identifier: MIT
#include "rig/live/live_rig.hpp"

#include "io/link_spec.hpp"

namespace director::rig {

LiveRig::LiveRig(io::RealtimeRunner& runner, RigFile rig, const motion::ScriptedSubject& subject,
                 body::SubjectCalibration calibration, LiveRigOptions options)
    : runner_(runner),
      rig_(std::move(rig)),
      subject_(subject),
      calibration_(std::move(calibration)),
      options_(std::move(options)) {}

LiveRig::~LiveRig() {
  if (layer_) layer_->stop();
  server_.reset();
  layer_.reset();
  emulated_.reset();
  hostLinks_.clear();
  deviceLinks_.clear();
}

Status LiveRig::openLinks() {
  HostLinks hosts;
  DeviceLinks devices;
  // One link: an emulator on a pty (the driver opens its slave) or a
  // device the driver opens directly.
  auto open = [&](const std::string& device, const std::string& spec,
                  const link::LineSettings& line, link::HostEnd** host,
                  link::DeviceEnd** deviceEnd) -> Status {
    LiveLink ll{device, spec, {}, isEmulator(spec)};
    io::LinkSpec hostSpec;
    if (ll.emulated) {
      Status s;
      io::LinkSpec pty;
      pty.kind = io::LinkSpec::Kind::Pty;
      auto dl = io::openDeviceLink(runner_, pty, line, s);
      if (!dl) return {s.code(), device + ": emulator pty: " + s.reason()};
      *deviceEnd = &dl->device();
      ll.path = dl->path();
      hostSpec.kind = io::LinkSpec::Kind::Serial;
      hostSpec.path = ll.path;
      deviceLinks_.push_back(std::move(dl));
    } else {
      std::string error;
      const auto parsed = io::LinkSpec::parse(spec, &error);
      if (!parsed) return {Errc::InvalidArgument, device + ": link '" + spec + "': " + error};
      hostSpec = *parsed;
      ll.path = hostSpec.toString();
    }
    Status s;
    io::HostLinkOptions hostOptions;
    if (options_.onLinkWarning) {
      hostOptions.onWarning = [warn = options_.onLinkWarning, device](const std::string& w) {
        warn(device, w);
      };
    }
    auto he = io::openHostLink(runner_, hostSpec, line, s, hostOptions);
    if (!he) return {s.code(), device + ": " + ll.path + ": " + s.reason()};
    *host = he.get();
    hostLinks_.push_back(std::move(he));
    links_.push_back(std::move(ll));
    return Status::ok();
  };

  if (rig_.flock) {
    const auto names = rig_.links();
    for (std::size_t i = 0; i < rig_.flock->links.size(); ++i) {
      link::HostEnd* h = nullptr;
      link::DeviceEnd* d = nullptr;
      if (Status s = open(names[i].first, rig_.flock->links[i], flockLine(*rig_.flock), &h, &d); !s)
        return s;
      hosts.flock.push_back(h);
      devices.flock.push_back(d);
    }
    // A flock partly emulated is not a flock: the emulator serves every
    // port or none.
    bool any = false;
    for (auto* d : devices.flock) any = any || d != nullptr;
    if (!any) devices.flock.clear();
  }
  for (const GloveSpec& g : rig_.gloves) {
    const auto i = static_cast<std::size_t>(g.side);
    if (Status s = open(std::string(deviceName(gloveDevice(g.side))), g.link, gloveLine(g),
                        &hosts.glove[i], &devices.glove[i]);
        !s)
      return s;
  }
  if (rig_.eye) {
    if (Status s = open("eye", rig_.eye->link, eyeLine(*rig_.eye), &hosts.eye, &devices.eye); !s)
      return s;
  }
  emulated_ = std::make_unique<EmulatedRig>(runner_, rig_, subject_, devices, options_.seed);
  if (!emulated_->status()) return emulated_->status();
  layer_ = std::make_unique<DeviceLayer>(runner_, rig_, calibration_, hosts);
  return Status::ok();
}

Status LiveRig::start() {
  if (layer_) return Status::ok();
  if (Status s = openLinks(); !s) {
    emulated_.reset();
    hostLinks_.clear();
    deviceLinks_.clear();
    links_.clear();
    return s;
  }
  bms::SourceInfo info = layer_->frames().info();
  info.midnightAt = server::localMidnight(runner_.now());
  layer_->frames().setInfo(std::move(info));
  if (Status s = layer_->start(); !s) return s;
  if (options_.serve) {
    server_ = std::make_unique<server::BodyModelServer>(runner_, layer_->frames(), options_.server);
    if (Status s = server_->start(); !s) {
      layer_->stop();
      return {s.code(), "BMS server: " + s.reason()};
    }
  }
  return Status::ok();
}

void LiveRig::stop(std::string reason, std::function<void()> done) {
  if (layer_) layer_->stop();
  if (server_ && !stopped_) {
    stopped_ = true;
    server_->shutdown(std::move(reason), std::move(done));
  } else if (done) {
    done();
  }
}

std::string LiveRig::endpoint() const { return server_ ? server_->endpoint() : std::string(); }

}  // namespace director::rig
