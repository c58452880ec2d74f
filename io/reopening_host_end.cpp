// SPDX-License-Identifier: MIT
/// @file
/// @brief The host end that outlives its port: a hang-up reported, the port's directory watched,
///        the port opened again under its name and adopted, counters summed across openings
///        (reopening_host_end.hpp).
#include "io/reopening_host_end.hpp"

#include <utility>

namespace director::io {
namespace {

link::EndCounters sum(link::EndCounters a, const link::EndCounters& b) {
  a.bytesWritten += b.bytesWritten;
  a.bytesReceived += b.bytesReceived;
  a.bytesDroppedOverflow += b.bytesDroppedOverflow;
  a.framingErrors += b.framingErrors;
  a.bytesDiscardedNoPeer += b.bytesDiscardedNoPeer;
  return a;
}

}  // namespace

std::unique_ptr<ReopeningHostEnd> ReopeningHostEnd::open(RealtimeRunner& runner, std::string name,
                                                         Opener opener,
                                                         const link::LineSettings& line,
                                                         Options options, Status& status) {
  auto port = opener(line, status);
  if (!port) return nullptr;
  std::unique_ptr<ReopeningHostEnd> end(
      new ReopeningHostEnd(runner, std::move(name), std::move(opener), line, std::move(options)));
  end->adopt(std::move(port));
  status = Status::ok();
  return end;
}

ReopeningHostEnd::ReopeningHostEnd(RealtimeRunner& runner, std::string name, Opener opener,
                                   const link::LineSettings& line, Options options)
    : runner_(runner),
      name_(std::move(name)),
      opener_(std::move(opener)),
      line_(line),
      options_(std::move(options)) {}

ReopeningHostEnd::~ReopeningHostEnd() {
  if (port_) {
    port_->onReceive({});
    port_->onHangup({});
  }
}

void ReopeningHostEnd::adopt(std::unique_ptr<link::HostEnd> port) {
  port_ = std::move(port);
  capabilities_ = port_->capabilities();
  modem_ = port_->modemControl();
  port_->onReceive(receiveHandler_);
  port_->onHangup([this](const link::Hangup& h) { portHungUp(h); });
  port_->setReceiving(receiving_);
}

void ReopeningHostEnd::portHungUp(const link::Hangup& hangup) {
  // The port's own task is running this: it is destroyed in a later one.
  earlier_ = sum(earlier_, port_->counters());
  modem_ = port_->modemControl();
  gone_ = std::move(port_);
  runner_.post([this, alive = std::weak_ptr<int>(alive_)] {
    if (!alive.expired()) gone_.reset();
  });
  hangup_ = hangup;
  if (hangupHandler_) hangupHandler_(hangup);
  if (!closed_) waitForPort();
}

void ReopeningHostEnd::waitForPort() {
  if (!options_.watch.empty()) {
    watch_ = std::make_unique<DirectoryWatch>(runner_, options_.watch, options_.settle,
                                              [this] { tryReopen(); });
    if (Status s = watch_->start(); !s) {
      lastAttempt_ = s.reason();  // the retry timer still runs
      watch_.reset();
    }
  }
  retry_ = std::make_unique<PeriodicTimer>(runner_);
  retry_->startHz(runner_.now() + options_.retry, 1.0 / toSeconds(options_.retry),
                  [this](std::int64_t, Instant) { tryReopen(); });
}

void ReopeningHostEnd::tryReopen() {
  if (port_ || closed_) return;
  Status status;
  auto port = opener_(line_, status);
  if (!port) {
    lastAttempt_ = status.reason();
    return;
  }
  lastAttempt_.clear();
  ++reopens_;
  adopt(std::move(port));
  // The watch and the timer may be what is running this: stop them later.
  runner_.post([this, alive = std::weak_ptr<int>(alive_)] {
    if (alive.expired() || !port_) return;
    watch_.reset();
    retry_.reset();
    if (reopenHandler_) reopenHandler_(runner_.now());
  });
}

Status ReopeningHostEnd::away() const {
  return {Errc::Closed, name_ + " is gone (" + (hangup_ ? hangup_->reason : std::string("closed")) +
                            "); waiting for it to come back"};
}

link::Capabilities ReopeningHostEnd::capabilities() const {
  return port_ ? port_->capabilities() : capabilities_;
}

void ReopeningHostEnd::write(std::span<const std::uint8_t> bytes) {
  if (port_) {
    port_->write(bytes);
    return;
  }
  // Into an unplugged cable.
  earlier_.bytesWritten += bytes.size();
  earlier_.bytesDiscardedNoPeer += bytes.size();
}

Instant ReopeningHostEnd::transmitIdleAt() const {
  return port_ ? port_->transmitIdleAt() : runner_.now();
}

void ReopeningHostEnd::onReceive(link::ReceiveHandler handler) {
  receiveHandler_ = std::move(handler);
  if (port_) port_->onReceive(receiveHandler_);
}

void ReopeningHostEnd::setReceiving(bool receiving) {
  receiving_ = receiving;
  if (port_) port_->setReceiving(receiving);
}

void ReopeningHostEnd::close() {
  closed_ = true;
  watch_.reset();
  retry_.reset();
  if (port_) port_->close();
}

link::EndCounters ReopeningHostEnd::counters() const {
  return port_ ? sum(earlier_, port_->counters()) : earlier_;
}

Status ReopeningHostEnd::setLineSettings(const link::LineSettings& settings) {
  if (!port_) {
    line_ = settings;  // what the port gets when it comes back
    return away();
  }
  Status s = port_->setLineSettings(settings);
  if (s) line_ = settings;
  return s;
}

Status ReopeningHostEnd::setRts(bool asserted) {
  return port_ ? port_->setRts(asserted) : away();
}
Status ReopeningHostEnd::setDtr(bool asserted) {
  return port_ ? port_->setDtr(asserted) : away();
}

link::ModemControl ReopeningHostEnd::modemControl() const {
  return port_ ? port_->modemControl() : modem_;
}

std::optional<link::ModemStatus> ReopeningHostEnd::modemStatus() const {
  return port_ ? port_->modemStatus() : std::nullopt;
}

Status ReopeningHostEnd::flushInput() {
  return port_ ? port_->flushInput() : away();
}

}  // namespace director::io
