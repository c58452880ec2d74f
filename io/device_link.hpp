// SPDX-License-Identifier: MIT
/// @file
/// @brief The device side of an OS link (pty master, TCP server): what an
///        emulator writes to, with the line modelled as SimWire models it.
///
/// A `DeviceLink` is a `link::DeviceEnd` that owns its OS objects. Bytes the
/// device writes are paced at the device's LineSettings on absolute
/// deadlines (a pty or socket would otherwise deliver a 1000-byte burst at
/// once); bytes from the host are timed as a UART at the host's settings
/// would receive them. Where the host's settings are visible (a pty, read
/// through the master) and differ from the device's, both directions are
/// garbled by core/link/uart.hpp, the same model SimWire uses. Faults from
/// core/link/faults.hpp apply to both directions, so a scenario's wire
/// faults work over ptys and TCP too. There are no modem lines on these
/// links: modemControl() is nullopt and a device model behaves as if the
/// pins were unconnected.
///
/// Host presence: while no host is attached (nobody has the pty slave open,
/// no TCP client), bytes the device writes are discarded and counted in
/// `bytesDiscardedNoPeer`, like a UART transmitting into an unplugged
/// cable; so are bytes beyond `hostReceiveBuffer` that an attached host
/// does not read (its UART would overrun). When the attached host goes away the device end reports a Hangup,
/// unless `waitForReconnect` is set: then it keeps serving and resumes when
/// the next host arrives.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/link/faults.hpp"
#include "core/link/link.hpp"
#include "core/link/sim_wire.hpp"
#include "io/paced_channel.hpp"
#include "io/receive_gate.hpp"
#include "io/runner.hpp"

namespace director::io {

struct DeviceLinkOptions {
  /// Keep serving after the host disconnects (emulators that run until
  /// SIGINT); otherwise the first disconnect is a Hangup and the end closes.
  bool waitForReconnect = true;
  /// The device's UART receive FIFO (a 16550A's 16 bytes), which holds
  /// what arrives while the device does not read (setReceiving(false));
  /// beyond it bytes are overrun: lost and counted in
  /// EndCounters::bytesDroppedOverflow, as on SimWire.
  std::size_t receiveBuffer = 16;
  /// What the host may have written that the line has not yet carried: its
  /// serial driver's transmit buffer (Linux: 4 KiB, UART_XMIT_SIZE). A pty
  /// or a socket takes a host's writes at memory speed; beyond this the
  /// link stops reading them until the line (paced at the baud) has carried
  /// half, so the host's write waits as it would on a real port and the
  /// emulator holds at most this much.
  std::size_t hostTransmitBuffer = 4096;
  /// What the device has sent that an attached host has not read, beyond
  /// what the kernel's pty or socket buffers hold: a host that stops
  /// reading loses the rest (counted in bytesDiscardedNoPeer), as its
  /// UART would, and the emulator holds no more than this.
  std::size_t hostReceiveBuffer = 64 * 1024;
  /// How often a pty device end checks whether a host has opened the slave
  /// while none is attached (a timer, not a busy loop).
  Duration attachProbe = std::chrono::milliseconds(10);
  /// A TCP device end may listen on a non-loopback address (io::listenAddress).
  bool allowRemote = false;
};

class DeviceLink : public link::DeviceEnd {
 public:
  ~DeviceLink() override;

  /// The end an emulator talks to (this object).
  [[nodiscard]] link::DeviceEnd& device() { return *this; }
  /// What a host opens: the slave path (or its stable symlink) of a pty,
  /// "host:port" of a TCP server. Printed as `link <unit> <path>`.
  [[nodiscard]] virtual std::string path() const = 0;
  /// True while a host is connected.
  [[nodiscard]] bool hostAttached() const { return attached_; }
  /// Bytes read from the host that the line has not yet carried to the
  /// device (at most about DeviceLinkOptions::hostTransmitBuffer).
  [[nodiscard]] std::size_t hostBacklog() const { return toDevice_.backlog(); }
  /// Hosts that have attached so far.
  [[nodiscard]] std::uint64_t attachCount() const { return attachCount_; }

  /// Faults, as on SimWire::addFault (both directions).
  void addFault(const link::Fault& fault);
  void setRandomFaults(const link::RandomFaults& random);
  [[nodiscard]] std::vector<link::FaultEvent> firedFaults() const;
  [[nodiscard]] link::LineStats stats(link::Direction direction) const;

  // link::DeviceEnd
  void write(std::span<const std::uint8_t> bytes) override;
  [[nodiscard]] Instant transmitIdleAt() const override;
  void onReceive(link::ReceiveHandler handler) override { gate_.onReceive(std::move(handler)); }
  void onHangup(link::HangupHandler handler) override { hangupHandler_ = std::move(handler); }
  void setReceiving(bool receiving) override { gate_.setReceiving(receiving); }
  [[nodiscard]] bool isOpen() const override { return open_; }
  [[nodiscard]] link::EndCounters counters() const override { return counters_; }
  [[nodiscard]] link::LineSettings lineSettings() const override { return settings_; }
  void setLineSettings(const link::LineSettings& settings) override;
  [[nodiscard]] std::optional<link::ModemControl> modemControl() const override {
    return std::nullopt;
  }
  void onModemControl(std::function<void(link::ModemControl, Instant)> handler) override {
    // No modem lines on this link: the handler is never called.
    (void)handler;
  }
  void setModemStatus(const link::ModemStatus& status) override { (void)status; }

 protected:
  DeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
             const DeviceLinkOptions& options);

  /// Hands bytes the device has put on the line to the OS.
  virtual void sendToHost(std::span<const std::uint8_t> bytes) = 0;
  /// Characters toward the host that a UART at the host's settings received
  /// garbled (a baud or framing mismatch); a link that can report line
  /// errors to the host (RFC 2217's NOTIFY-LINESTATE) does.
  virtual void garbledTowardHost(std::uint64_t characters) { (void)characters; }
  /// Closes the OS side because a hang-up fault fired.
  virtual void closeTransport() = 0;

  /// Bytes the OS has just read from the host (timed from now()).
  void fromHost(std::span<const std::uint8_t> bytes);
  /// Calls `readMore` at once if the host's transmit buffer has room for
  /// another read, else once the line has carried half of it (the OS
  /// links call this instead of reading again at once).
  void whenHostMaySend(std::function<void()> readMore);
  /// A host connected (opened the slave, was accepted).
  void hostArrived();
  /// The host went away. With waitForReconnect the end stays open;
  /// otherwise it is closed and the Hangup handler runs (in its own task).
  void hostLeft(const std::string& reason);
  /// The end is gone for good (closed by a fault or the OS): Hangup.
  void finalHangup(const std::string& reason);
  /// Re-reads the host's settings and re-arms garbling if they changed.
  void refreshLineModel();
  /// Drops the host's bytes still on their way to the device (a purge of
  /// the server's transmit buffer); returns how many.
  std::size_t purgeTowardDevice() { return toDevice_.reset(); }
  /// The device's bytes that never reached the host, counted as discarded:
  /// the OS link could not hand them to a host that does not read (beyond
  /// hostReceiveBuffer), or the host threw them away unsent (a purge of the
  /// server's receive buffer).
  void countDiscarded(std::size_t bytes) { counters_.bytesDiscardedNoPeer += bytes; }
  [[nodiscard]] const DeviceLinkOptions& options() const { return options_; }
  [[nodiscard]] RealtimeRunner& runner() { return runner_; }
  void markClosed() {
    open_ = false;
    attached_ = false;
  }

 private:
  void deliverToDevice(std::span<const std::uint8_t> bytes, Instant at,
                       std::uint64_t framingErrors);
  void hangupByFault(const std::string& reason);

  RealtimeRunner& runner_;
  DeviceLinkOptions options_;
  link::LineSettings settings_;
  bool open_ = true;
  bool attached_ = false;
  std::uint64_t attachCount_ = 0;
  link::EndCounters counters_;
  detail::ReceiveGate gate_;
  link::HangupHandler hangupHandler_;
  std::vector<std::unique_ptr<Timer>> timedFaults_;
  detail::PacedChannel toHost_;
  detail::PacedChannel toDevice_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io
