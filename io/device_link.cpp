// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements device_link.hpp: The device side of an OS link (pty master, TCP server).
#include "io/device_link.hpp"

#include <algorithm>
#include <utility>

namespace director::io {

DeviceLink::DeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                       const DeviceLinkOptions& options)
    : runner_(runner),
      options_(options),
      settings_(settings),
      gate_(runner, options.receiveBuffer, counters_),
      toHost_(
          runner, link::Direction::DeviceToHost,
          [this](std::span<const std::uint8_t> bytes, Instant, std::uint64_t errors) {
            sendToHost(bytes);
            if (errors > 0) garbledTowardHost(errors);
          },
          [this](const std::string& reason) { hangupByFault(reason); }),
      toDevice_(
          runner, link::Direction::HostToDevice,
          [this](std::span<const std::uint8_t> bytes, Instant at, std::uint64_t errors) {
            deliverToDevice(bytes, at, errors);
          },
          [this](const std::string& reason) { hangupByFault(reason); }) {
  toHost_.setSettings(settings_, settings_);
  toDevice_.setSettings(settings_, settings_);
}

DeviceLink::~DeviceLink() = default;

void DeviceLink::addFault(const link::Fault& fault) {
  if (fault.kind == link::FaultKind::HangUp && fault.atInstant && !fault.atByte) {
    // A hang-up at an instant happens whether or not bytes are flowing.
    auto timer = std::make_unique<Timer>(runner_);
    timer->armAt(*fault.atInstant, [this, fault] {
      detail::PacedChannel& ch =
          fault.direction == link::Direction::DeviceToHost ? toHost_ : toDevice_;
      ch.faults().recordFired(link::FaultEvent{fault, runner_.now(), ch.faults().bytesSeen(), 0});
      hangupByFault("cable pulled by a hang-up fault" +
                    (fault.label.empty() ? std::string{} : " (" + fault.label + ")"));
    });
    timedFaults_.push_back(std::move(timer));
    return;
  }
  (fault.direction == link::Direction::DeviceToHost ? toHost_ : toDevice_).faults().add(fault);
}

void DeviceLink::setRandomFaults(const link::RandomFaults& random) {
  (random.direction == link::Direction::DeviceToHost ? toHost_ : toDevice_)
      .faults()
      .setRandom(random);
}

std::vector<link::FaultEvent> DeviceLink::firedFaults() const {
  std::vector<link::FaultEvent> all = toDevice_.faults().fired();
  const auto& other = toHost_.faults().fired();
  all.insert(all.end(), other.begin(), other.end());
  std::stable_sort(
      all.begin(), all.end(),
      [](const link::FaultEvent& a, const link::FaultEvent& b) { return a.at < b.at; });
  return all;
}

link::LineStats DeviceLink::stats(link::Direction direction) const {
  return direction == link::Direction::DeviceToHost ? toHost_.stats() : toDevice_.stats();
}

void DeviceLink::write(std::span<const std::uint8_t> bytes) {
  counters_.bytesWritten += bytes.size();
  if (!open_ || !attached_) {
    counters_.bytesDiscardedNoPeer += bytes.size();
    return;
  }
  refreshLineModel();
  counters_.bytesDiscardedNoPeer += toHost_.send(bytes);
}

Instant DeviceLink::transmitIdleAt() const {
  return toHost_.idleAt();
}

void DeviceLink::setLineSettings(const link::LineSettings& settings) {
  settings_ = settings;
  refreshLineModel();
}

void DeviceLink::refreshLineModel() {
  // Where the host's settings are invisible (TCP) the line is taken to match.
  const link::LineSettings host = hostLineSettings().value_or(settings_);
  toHost_.setSettings(settings_, host);
  toDevice_.setSettings(host, settings_);
}

void DeviceLink::fromHost(std::span<const std::uint8_t> bytes) {
  if (!open_) return;
  refreshLineModel();
  toDevice_.send(bytes);
}

void DeviceLink::whenHostMaySend(std::function<void()> readMore) {
  if (toDevice_.backlog() < options_.hostTransmitBuffer) {
    readMore();
    return;
  }
  // Only for the host that is attached now: one that left and a new one
  // that came meanwhile are read by their own loop.
  toDevice_.whenBacklogAtMost(options_.hostTransmitBuffer / 2,
                              [this, attach = attachCount_, readMore = std::move(readMore)] {
                                if (attached_ && attachCount_ == attach) readMore();
                              });
}

void DeviceLink::deliverToDevice(std::span<const std::uint8_t> bytes, Instant at,
                                 std::uint64_t framingErrors) {
  counters_.framingErrors += framingErrors;
  if (open_) gate_.accept(bytes, at);
}

void DeviceLink::hostArrived() {
  if (!open_ || attached_) return;
  attached_ = true;
  ++attachCount_;
  refreshLineModel();
}

void DeviceLink::hostLeft(const std::string& reason) {
  if (!attached_) return;
  attached_ = false;
  // Bytes still on their way to the host are lost with it.
  counters_.bytesDiscardedNoPeer += toHost_.reset();
  if (!options_.waitForReconnect) finalHangup(reason);
}

void DeviceLink::finalHangup(const std::string& reason) {
  if (!open_) return;
  markClosed();
  toHost_.reset();
  toDevice_.reset();
  const link::Hangup event{runner_.now(), reason};
  runner_.post([this, event, alive = std::weak_ptr<int>(alive_)] {
    if (!alive.expired() && hangupHandler_) hangupHandler_(event);
  });
}

void DeviceLink::hangupByFault(const std::string& reason) {
  if (!open_) return;
  toHost_.deliverDue();
  toDevice_.deliverDue();
  closeTransport();
  finalHangup(reason);
}

}  // namespace director::io
