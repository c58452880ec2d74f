// SPDX-License-Identifier: MIT
/// @file
/// @brief The host end on a serial port: a real RS-232 port, a USB-serial
///        adapter, or the slave side of a pty (an emulator's port).
///
/// Opened with Boost.Asio's serial_port and configured through termios
/// directly: raw mode (cfmakeraw semantics: no IXON/IXOFF, ICRNL, ISTRIP,
/// canonical mode, echo or signals), CLOCAL|CREAD, no hardware flow
/// control, and the baud/data/parity/stop of a LineSettings (a baud termios
/// has no constant for is rejected with a clear error). RTS/DTR go through
/// TIOCMBIS/TIOCMBIC and the status lines through TIOCMGET; a pty answers
/// those with ENOTTY, which becomes Errc::Unsupported with a reason naming
/// the pty (never a crash). flushInput() is tcflush(TCIFLUSH). Every read is
/// stamped with the runner's now() when it completes; EOF or EIO on a read
/// (the device side closed, the adapter was unplugged) is a Hangup.
///
/// Latency (docs/links.md § Adapter latency): on a real port, open sets
/// ASYNC_LOW_LATENCY (TIOCSSERIAL; on an FTDI adapter ftdi_sio then runs
/// the chip's latency timer at 1 ms) and, where the adapter has a latency
/// timer above 1 ms, writes 1 to it in sysfs. Where neither may be done it
/// warns (HostLinkOptions::onWarning) with the fix: the udev rule.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "io/stream_host_end.hpp"

namespace director::io {

class SerialPortHostEnd final : public detail::StreamHostEnd<boost::asio::serial_port> {
 public:
  /// Opens `path` (e.g. /dev/ttyUSB0, /dev/pts/7, a pty symlink) at
  /// `settings`. On failure returns nullptr and the reason in `status`.
  static std::unique_ptr<SerialPortHostEnd> open(RealtimeRunner& runner, const std::string& path,
                                                 const link::LineSettings& settings, Status& status,
                                                 const HostLinkOptions& options = {});
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] link::Capabilities capabilities() const override;

  Status setLineSettings(const link::LineSettings& settings) override;
  [[nodiscard]] link::LineSettings lineSettings() const override { return settings_; }
  Status setRts(bool asserted) override;
  Status setDtr(bool asserted) override;
  [[nodiscard]] link::ModemControl modemControl() const override { return modem_; }
  [[nodiscard]] std::optional<link::ModemStatus> modemStatus() const override;
  Status flushInput() override;

  /// True when the device node is a pty slave (no modem lines).
  [[nodiscard]] bool isPty() const { return pty_; }
  /// ASYNC_LOW_LATENCY after open; nullopt where the driver has no such
  /// flag (a pty).
  [[nodiscard]] std::optional<bool> lowLatency() const { return lowLatency_; }
  /// The adapter's latency timer after open (FTDI only).
  [[nodiscard]] std::optional<int> latencyTimerMs() const { return latencyTimerMs_; }

 private:
  SerialPortHostEnd(RealtimeRunner& runner, std::string path, const HostLinkOptions& options);
  [[nodiscard]] std::string peerClosedReason(const std::string& error) const override;
  Status configure(const link::LineSettings& settings);
  Status setModemBit(int bit, bool asserted, const char* line);
  void lowerAdapterLatency(const std::string& sysfsRoot);

  link::LineSettings settings_;
  link::ModemControl modem_{};
  bool pty_ = false;
  std::optional<bool> lowLatency_;
  std::optional<int> latencyTimerMs_;
};

}  // namespace director::io
