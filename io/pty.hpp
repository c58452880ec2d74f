// SPDX-License-Identifier: MIT
/// @file
/// @brief A pseudo-terminal pair with the emulator on the master side.
///
/// `PtyDeviceLink::open` makes a pty pair (openpty), puts the slave in raw
/// mode at the device's line settings (so a host that never sets them, such
/// as `cat`, matches the device), makes the master non-blocking and
/// close-on-exec, and optionally points a stable symlink (e.g. /tmp/fob0)
/// at the slave; the symlink is removed again on close. A host (driver,
/// minicom, socat) opens the slave path like a serial port.
///
/// Pty specifics (docs/links.md):
/// - A pty moves bytes as fast as they are written and ignores baud, so the
///   device end paces its writes itself (DeviceLink).
/// - The host's termios is read through the master with tcgetattr (Linux
///   returns the slave's settings there). A baud or stop-bit mismatch
///   garbles both directions as a UART would. Linux's pty driver forces CS8
///   and no parity on the slave whatever the host asks for, so the host's
///   data bits and parity cannot be seen and are taken to match the
///   device's.
/// - A pty has no modem lines (TIOCMGET on it gives ENOTTY): modemControl()
///   is nullopt.
/// - Host presence is the master's POLLHUP: set while nobody has the slave
///   open. The end starts waiting for a host (a timer probes POLLHUP every
///   `attachProbe`); while one is attached the master is read
///   asynchronously, and the read failing with EIO is the host closing the
///   slave.
/// - Closing the device end (or a hang-up fault) closes the master: the
///   host's reads return 0 or EIO (a hang-up, never a hang). A tty hang-up
///   flushes input the host has not read, so the master is closed only
///   once the slave's input queue is empty (or after 250 ms): bytes already
///   on the line when the cable is pulled still arrive.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "io/async_writer.hpp"
#include "io/device_link.hpp"

namespace director::io {

class PtyDeviceLink final : public DeviceLink {
 public:
  /// Opens a pty for a device at `settings`. `symlinkPath` (may be empty)
  /// becomes a symlink to the slave; an existing symlink there is replaced
  /// (a stale one from a killed emulator), anything else is an error.
  static std::unique_ptr<PtyDeviceLink> open(RealtimeRunner& runner,
                                             const link::LineSettings& settings,
                                             const std::string& symlinkPath,
                                             const DeviceLinkOptions& options, Status& status);
  ~PtyDeviceLink() override;

  /// The symlink if there is one, else the slave path.
  [[nodiscard]] std::string path() const override;
  /// The slave's /dev/pts/N path.
  [[nodiscard]] const std::string& slavePath() const { return slavePath_; }
  /// The master's file descriptor (tests and diagnostics only).
  [[nodiscard]] int masterFd() const { return fd_; }

  [[nodiscard]] std::string name() const override { return "pty:" + path(); }
  [[nodiscard]] link::Capabilities capabilities() const override { return {true, false, "pty"}; }
  /// The slave's termios as the host last set it, read through the master:
  /// the host's baud and stop bits, with the device's data bits and parity
  /// (a pty cannot carry those; see the file comment).
  [[nodiscard]] std::optional<link::LineSettings> hostLineSettings() const override;
  void close() override;

  /// The pty's adapter is pulled out for `away` and plugged in again, with
  /// the device still attached and powered (as a USB-serial adapter
  /// between a host and a device): the master closes (the host's reads
  /// fail: a hang-up), the symlink goes, and after `away` a new pty pair
  /// appears under the same symlink (perhaps another /dev/pts/N). What the
  /// device writes meanwhile is discarded and counted. Needs
  /// waitForReconnect (the emulators' default).
  void unplugFor(Duration away);

 private:
  PtyDeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                const DeviceLinkOptions& options, int masterFd, std::string slavePath,
                std::string symlinkPath);

  void sendToHost(std::span<const std::uint8_t> bytes) override;
  void closeTransport() override;
  void probe();
  void startRead();
  void closeMaster();
  void removeSymlink();
  /// Closes the master once the host has read what is already in the pty
  /// (a tty hang-up flushes unread input), or after a deadline.
  void drainThenClose(Instant started);

  int fd_;
  std::string slavePath_;
  std::string symlinkPath_;
  mutable std::optional<link::LineSettings> lastHostSettings_;
  std::array<std::uint8_t, 4096> readBuffer_{};
  Timer probeTimer_;
  Timer replugTimer_;
  boost::asio::posix::stream_descriptor master_;
  detail::AsyncWriter<boost::asio::posix::stream_descriptor> writer_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
};

}  // namespace director::io
