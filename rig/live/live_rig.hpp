// SPDX-License-Identifier: MIT
/// @file
/// @brief A rig in real time: `director serve`'s engine.
///
/// For each device of the RigFile: link `emulator` → an io pty DeviceLink
/// with the EmulatedRig's device on it, and the driver opens the pty's
/// slave with io::openHostLink like any serial port; any other link string
/// (io::LinkSpec: `/dev/ttyUSB0`, `serial:PATH`, `usb:VID:PID`,
/// `rfc2217:HOST:PORT`, `tcp:HOST:PORT`) → the driver opens it directly.
/// Owns the DeviceLayer and a server::BodyModelServer serving the layer's
/// frames.
///
/// A serial port the rig names (a path or `usb:`) is opened through an
/// io::ReopeningHostEnd: when the adapter is unplugged the driver reports
/// the hang-up (a Disconnected event) and keeps its state; when the port
/// is back (inotify on its directory, io/dir_watch.hpp) it is opened again
/// and the device's session started again, its ordinary initialisation,
/// which counts the reconnection (device::Counters::reconnections, a
/// Reconnected event). Network links are not reopened: connecting may
/// block for as long as the host takes to refuse, and that belongs to the
/// user (restart `director serve`).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/scripted_subject.hpp"
#include "io/device_link.hpp"
#include "io/reopening_host_end.hpp"
#include "io/runner.hpp"
#include "rig/device_layer.hpp"
#include "rig/emulated_rig.hpp"
#include "rig/rig_facade.hpp"
#include "server/bms_server.hpp"

namespace director::rig {

struct LiveRigOptions {
  /// Where the BMS listens; port 0 picks a free one (see LiveRig::endpoint()).
  server::ServerConfig server;
  bool serve = true;       ///< false: no BMS server (device layer only)
  std::uint64_t seed = 1;  ///< the emulators' noise
  /// What a link wants the user to know (io::HostLinkOptions::onWarning):
  /// an adapter's latency timer, modem lines an RFC 2217 server keeps.
  std::function<void(const std::string& device, const std::string& warning)> onLinkWarning;
};

/// One device link as opened: for printing `link <device> <path>`.
struct LiveLink {
  std::string device;  ///< the link's name: "flock", "flock-2" (port per bird), "glove-left", ...
  std::string spec;    ///< as in the rig file
  std::string path;    ///< what the driver opened (the pty slave for an emulator)
  bool emulated = false;
};

class LiveRig final : public RigFacade {
 public:
  /// `subject` drives the emulated devices (unused when none is emulated)
  /// and must outlive the rig.
  LiveRig(io::RealtimeRunner& runner, RigFile rig, const motion::ScriptedSubject& subject,
          body::SubjectCalibration calibration, LiveRigOptions options = {});
  ~LiveRig() override;
  LiveRig(const LiveRig&) = delete;
  LiveRig& operator=(const LiveRig&) = delete;

  /// Opens the links, powers the emulators, starts the device layer and
  /// the server. On failure nothing keeps running and the reason names the
  /// device and link.
  Status start() override;
  /// Stops the device layer and shuts the server down (telling every
  /// client why); `done` runs once the connections are closed (at once
  /// without a server).
  void stop(std::string reason, std::function<void()> done);
  void stop() override { stop("server stopping", {}); }

  [[nodiscard]] const std::vector<LiveLink>& links() const { return links_; }
  [[nodiscard]] std::string endpoint() const;  ///< "127.0.0.1:7700" once started
  /// After a successful start().
  [[nodiscard]] DeviceLayer& layer() override { return *layer_; }
  [[nodiscard]] EmulatedRig& emulators() override { return *emulated_; }
  [[nodiscard]] server::BodyModelServer* server() { return server_.get(); }
  [[nodiscard]] const RigFile& rigFile() const { return rig_; }

  // RigFacade: real time; no line faults (the lines are real); the BMS
  // client is a TCP client of the rig's server.
  [[nodiscard]] Executor& executor() override { return runner_; }
  [[nodiscard]] link::SimWire* wire(std::string_view) override { return nullptr; }
  bool runUntil(const std::function<bool()>& done, Duration limit) override;
  void runUntil(Instant end) override;
  [[nodiscard]] std::string_view timeBase() const override { return "real time"; }
  /// "link <device> <path> [(emulated)]" for every link opened.
  [[nodiscard]] std::vector<std::string> notes() const override;
  [[nodiscard]] std::unique_ptr<BmsConnection> connect(const bms::SessionConfig& config,
                                                       bms::ClientSession::Handlers handlers,
                                                       Status& status) override;

 private:
  Status openLinks();
  Status openLink(const std::string& device, const LinkPlan& plan, link::HostEnd** host,
                  link::DeviceEnd** deviceEnd);
  /// A port of `device` was opened again: restart it once all its ports are.
  void reopened(const std::string& device);

  io::RealtimeRunner& runner_;
  RigFile rig_;
  const motion::ScriptedSubject& subject_;
  body::SubjectCalibration calibration_;
  LiveRigOptions options_;
  std::vector<std::unique_ptr<io::DeviceLink>> deviceLinks_;
  std::vector<std::unique_ptr<link::HostEnd>> hostLinks_;
  /// The ports that are opened again after a hang-up, by device.
  std::map<std::string, std::vector<io::ReopeningHostEnd*>> reopening_;
  std::vector<LiveLink> links_;
  std::unique_ptr<EmulatedRig> emulated_;
  std::unique_ptr<DeviceLayer> layer_;
  std::unique_ptr<server::BodyModelServer> server_;
  bool stopped_ = false;
};

}  // namespace director::rig
