// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements serial_port.hpp: The host end on a serial port.
#include "io/serial_port.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <utility>

#include "io/ports.hpp"
#include "io/termios.hpp"

namespace director::io {
namespace {

/// Unix98 pty slaves are character devices with majors 136..143.
bool isPtySlave(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned major = (static_cast<unsigned>(st.st_rdev) >> 8) & 0xfffU;
  return major >= 136 && major <= 143;
}

}  // namespace

std::unique_ptr<SerialPortHostEnd> SerialPortHostEnd::open(RealtimeRunner& runner,
                                                           const std::string& path,
                                                           const link::LineSettings& settings,
                                                           Status& status,
                                                           const HostLinkOptions& options) {
  std::unique_ptr<SerialPortHostEnd> end(new SerialPortHostEnd(runner, path, options));
  boost::system::error_code error;
  end->stream_.open(path, error);  // O_RDWR | O_NOCTTY | O_NONBLOCK
  if (error) {
    std::string hint;
    if (error.value() == EACCES) {
      hint = " (add yourself to the group owning it, usually 'dialout', and log in again)";
    } else if (error.value() == ENOENT) {
      hint = " (no such port; `director ports` lists the ones present)";
    }
    status = {Errc::IoError, "cannot open " + path + ": " + error.message() + hint};
    return nullptr;
  }
  const int fd = end->stream_.native_handle();
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  end->pty_ = isPtySlave(fd);
  if (Status s = end->configure(settings); !s) {
    status = std::move(s);
    return nullptr;
  }
  int bits = 0;
  if (::ioctl(fd, TIOCMGET, &bits) == 0) {
    end->modem_ = {(bits & TIOCM_RTS) != 0, (bits & TIOCM_DTR) != 0};
  }
  if (!end->pty_) end->lowerAdapterLatency(options.sysfsRoot);
  // What the device sent before we opened is stale.
  ::tcflush(fd, TCIFLUSH);
  end->startRead();
  status = Status::ok();
  return end;
}

SerialPortHostEnd::SerialPortHostEnd(RealtimeRunner& runner, std::string path,
                                     const HostLinkOptions& options)
    : StreamHostEnd(runner, std::move(path), options) {}

std::string SerialPortHostEnd::peerClosedReason(const std::string& error) const {
  return std::string(pty_ ? "the emulator closed the pty " : "the device went away from ") + name_ +
         " (read: " + error + ")";
}

void SerialPortHostEnd::lowerAdapterLatency(const std::string& sysfsRoot) {
  const int fd = stream_.native_handle();
  serial_struct info{};
  if (::ioctl(fd, TIOCGSERIAL, &info) == 0) {
    lowLatency_ = (info.flags & ASYNC_LOW_LATENCY) != 0;
    if (!*lowLatency_) {
      info.flags |= ASYNC_LOW_LATENCY;
      if (::ioctl(fd, TIOCSSERIAL, &info) == 0) {
        lowLatency_ = true;
      } else {
        warn(name_ + ": the driver refused ASYNC_LOW_LATENCY (TIOCSSERIAL: " + errnoText(errno) +
             ")");
      }
    }
  }
  const LatencyTuning t = tuneLatencyTimer(sysfsRoot, ttyNameOf(name_), name_);
  latencyTimerMs_ = t.afterMs;
  if (!t.warning.empty()) warn(t.warning);
}

link::Capabilities SerialPortHostEnd::capabilities() const {
  return {true, !pty_, pty_ ? "pty" : "serial"};
}

Status SerialPortHostEnd::configure(const link::LineSettings& settings) {
  const int fd = stream_.native_handle();
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    return {Errc::IoError, name_ + " is not a terminal: " + errnoText(errno)};
  }
  makeRaw(t);
  if (Status s = applyLineSettings(t, settings); !s) {
    return {s.code(), name_ + ": " + s.reason()};
  }
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    return {Errc::IoError,
            "cannot set " + settings.toString() + " on " + name_ + ": " + errnoText(errno)};
  }
  settings_ = settings;
  return Status::ok();
}

Status SerialPortHostEnd::setLineSettings(const link::LineSettings& settings) {
  if (!open_) return {Errc::Closed, name_ + " is closed"};
  return configure(settings);
}

Status SerialPortHostEnd::setModemBit(int bit, bool asserted, const char* line) {
  if (!open_) return {Errc::Closed, name_ + " is closed"};
  const int fd = stream_.native_handle();
  if (::ioctl(fd, asserted ? TIOCMBIS : TIOCMBIC, &bit) != 0) {
    const int error = errno;
    if (error == ENOTTY || error == EINVAL || pty_) {
      return {Errc::Unsupported, std::string(line) + " cannot be driven on " + name_ +
                                     (pty_ ? ": it is a pty, which has no modem lines"
                                           : ": the port has no modem lines") +
                                     " (" + errnoText(error) + ")"};
    }
    return {Errc::IoError,
            std::string("cannot set ") + line + " on " + name_ + ": " + errnoText(error)};
  }
  return Status::ok();
}

Status SerialPortHostEnd::setRts(bool asserted) {
  Status s = setModemBit(TIOCM_RTS, asserted, "RTS");
  if (s) modem_.rts = asserted;
  return s;
}

Status SerialPortHostEnd::setDtr(bool asserted) {
  Status s = setModemBit(TIOCM_DTR, asserted, "DTR");
  if (s) modem_.dtr = asserted;
  return s;
}

std::optional<link::ModemStatus> SerialPortHostEnd::modemStatus() const {
  if (!open_) return std::nullopt;
  int bits = 0;
  if (::ioctl(const_cast<boost::asio::serial_port&>(stream_).native_handle(), TIOCMGET, &bits) !=
      0) {
    return std::nullopt;
  }
  return link::ModemStatus{(bits & TIOCM_CTS) != 0, (bits & TIOCM_DSR) != 0,
                           (bits & TIOCM_CAR) != 0, (bits & TIOCM_RNG) != 0};
}

Status SerialPortHostEnd::flushInput() {
  gate_.clear();
  if (!open_) return {Errc::Closed, name_ + " is closed"};
  if (::tcflush(stream_.native_handle(), TCIFLUSH) != 0) {
    return {Errc::IoError, "tcflush on " + name_ + ": " + errnoText(errno)};
  }
  return Status::ok();
}

}  // namespace director::io
