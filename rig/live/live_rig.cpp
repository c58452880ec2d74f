// SPDX-License-Identifier: MIT
/// @file
/// @brief LiveRig: every adapter's links opened in real time (an emulator
///        on a pty, or the device itself), the device layer and the BMS
///        server on top.
#include "rig/live/live_rig.hpp"

#include <algorithm>
#include <filesystem>

#include "io/link_spec.hpp"
#include "server/bms_client.hpp"

namespace director::rig {
namespace {

class TcpBms final : public BmsConnection {
 public:
  explicit TcpBms(std::unique_ptr<server::BodyModelClient> client) : client_(std::move(client)) {}
  void close() override { client_->close(); }

 private:
  std::unique_ptr<server::BodyModelClient> client_;
};

}  // namespace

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

Status LiveRig::openLink(const std::string& device, const LinkPlan& plan, link::HostEnd** host,
                         link::DeviceEnd** deviceEnd) {
  LiveLink ll{plan.name, plan.spec, {}, isEmulator(plan.spec)};
  io::LinkSpec hostSpec;
  if (ll.emulated) {
    // An emulator on a pty: the driver opens its slave like any serial port.
    Status s;
    io::LinkSpec pty;
    pty.kind = io::LinkSpec::Kind::Pty;
    auto dl = io::openDeviceLink(runner_, pty, plan.line, s);
    if (!dl) return {s.code(), plan.name + ": emulator pty: " + s.reason()};
    *deviceEnd = &dl->device();
    ll.path = dl->path();
    hostSpec.kind = io::LinkSpec::Kind::Serial;
    hostSpec.path = ll.path;
    deviceLinks_.push_back(std::move(dl));
  } else {
    std::string error;
    const auto parsed = io::LinkSpec::parse(plan.spec, &error);
    if (!parsed) return {Errc::InvalidArgument, plan.name + ": link '" + plan.spec + "': " + error};
    hostSpec = *parsed;
    ll.path = hostSpec.toString();
  }
  Status s;
  io::HostLinkOptions hostOptions;
  if (options_.onLinkWarning) {
    hostOptions.onWarning = [warn = options_.onLinkWarning,
                             name = plan.name](const std::string& w) { warn(name, w); };
  }
  std::unique_ptr<link::HostEnd> he;
  const bool port =
      hostSpec.kind == io::LinkSpec::Kind::Serial || hostSpec.kind == io::LinkSpec::Kind::Usb;
  if (port && !ll.emulated) {
    // A port that can be unplugged: opened again when it is back. Its
    // directory changes then (/dev/serial/by-id/..., /dev/ttyUSB0).
    io::ReopeningHostEnd::Options reopen;
    if (hostSpec.kind == io::LinkSpec::Kind::Usb) {
      reopen.watch = {hostOptions.devRoot, std::filesystem::path(hostOptions.devRoot) / "serial" / "by-id"};
    } else {
      reopen.watch = {std::filesystem::path(hostSpec.path).parent_path()};
    }
    auto opener = [this, hostSpec, hostOptions](const link::LineSettings& line, Status& st) {
      return io::openHostLink(runner_, hostSpec, line, st, hostOptions);
    };
    const std::string name =
        hostSpec.kind == io::LinkSpec::Kind::Serial ? hostSpec.path : hostSpec.toString();
    auto r = io::ReopeningHostEnd::open(runner_, name, opener, plan.line, reopen, s);
    if (r) {
      r->onReopen([this, device](Instant) { reopened(device); });
      reopening_[device].push_back(r.get());
      he = std::move(r);
    }
  } else {
    he = io::openHostLink(runner_, hostSpec, plan.line, s, hostOptions);
  }
  if (!he) return {s.code(), plan.name + ": " + ll.path + ": " + s.reason()};
  *host = he.get();
  hostLinks_.push_back(std::move(he));
  links_.push_back(std::move(ll));
  return Status::ok();
}

Status LiveRig::openLinks() {
  HostLinks hosts;
  DeviceLinks devices;
  for (const auto& adapter : adaptersOf(rig_)) {
    hosts.emplace_back();
    devices.emplace_back();
    for (const LinkPlan& plan : adapter->links()) {
      link::HostEnd* h = nullptr;
      link::DeviceEnd* d = nullptr;
      if (Status s = openLink(adapter->name(), plan, &h, &d); !s) return s;
      hosts.back().push_back(h);
      devices.back().push_back(d);
    }
  }
  emulated_ = std::make_unique<EmulatedRig>(runner_, rig_, subject_, devices, options_.seed);
  if (!emulated_->status()) return emulated_->status();
  layer_ = std::make_unique<DeviceLayer>(runner_, rig_, calibration_, hosts);
  return Status::ok();
}

void LiveRig::reopened(const std::string& device) {
  const auto& ports = reopening_[device];
  const bool all = std::all_of(ports.begin(), ports.end(),
                               [](const io::ReopeningHostEnd* p) { return p->present(); });
  if (all && layer_) (void)layer_->restart(device);
}

Status LiveRig::start() {
  if (layer_) return Status::ok();
  if (Status s = openLinks(); !s) {
    emulated_.reset();
    reopening_.clear();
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

bool LiveRig::runUntil(const std::function<bool()>& done, Duration limit) {
  return runner_.runUntil(done, limit);
}

void LiveRig::runUntil(Instant end) {
  runner_.runUntil([&] { return runner_.now() >= end; }, (end - runner_.now()) + 10s);
}

std::vector<std::string> LiveRig::notes() const {
  std::vector<std::string> out;
  for (const LiveLink& l : links_)
    out.push_back("link " + l.device + " " + l.path + (l.emulated ? " (emulated)" : ""));
  return out;
}

std::unique_ptr<BmsConnection> LiveRig::connect(const bms::SessionConfig& config,
                                                bms::ClientSession::Handlers handlers,
                                                Status& status) {
  server::ClientOptions co;
  co.connect = endpoint();
  co.config = config;
  auto client = server::BodyModelClient::open(runner_, co, std::move(handlers), status);
  if (!client) return nullptr;
  return std::make_unique<TcpBms>(std::move(client));
}

std::string LiveRig::endpoint() const { return server_ ? server_->endpoint() : std::string(); }

}  // namespace director::rig
