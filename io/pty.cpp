// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements pty.hpp: A pseudo-terminal pair with the emulator on the master side.
#include "io/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

#include "io/termios.hpp"

namespace director::io {

std::unique_ptr<PtyDeviceLink> PtyDeviceLink::open(RealtimeRunner& runner,
                                                   const link::LineSettings& settings,
                                                   const std::string& symlinkPath,
                                                   const DeviceLinkOptions& options,
                                                   Status& status) {
  termios raw{};
  makeRaw(raw);
  if (Status s = applyLineSettings(raw, settings); !s) {
    status = std::move(s);
    return nullptr;
  }
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) {
    status = {Errc::IoError, "openpty failed: " + errnoText(errno)};
    return nullptr;
  }
  // The slave is only held long enough to configure it: the host opens it
  // by path, and our closing it is what lets the master see the host leave.
  ::tcsetattr(slave, TCSANOW, &raw);
  ::close(slave);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);

  if (!symlinkPath.empty()) {
    struct stat st {};
    if (::lstat(symlinkPath.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(master);
        status = {Errc::InvalidArgument,
                  symlinkPath + " exists and is not a symlink; choose another pty link path"};
        return nullptr;
      }
      ::unlink(symlinkPath.c_str());
    }
    if (::symlink(name, symlinkPath.c_str()) != 0) {
      const int error = errno;
      ::close(master);
      status = {Errc::IoError,
                "cannot create symlink " + symlinkPath + " -> " + name + ": " + errnoText(error)};
      return nullptr;
    }
  }
  status = Status::ok();
  return std::unique_ptr<PtyDeviceLink>(
      new PtyDeviceLink(runner, settings, options, master, name, symlinkPath));
}

PtyDeviceLink::PtyDeviceLink(RealtimeRunner& runner, const link::LineSettings& settings,
                             const DeviceLinkOptions& options, int masterFd, std::string slavePath,
                             std::string symlinkPath)
    : DeviceLink(runner, settings, options),
      fd_(masterFd),
      slavePath_(std::move(slavePath)),
      symlinkPath_(std::move(symlinkPath)),
      probeTimer_(runner),
      master_(runner.context(), masterFd),
      writer_(master_, [](const boost::system::error_code&) {
        // A failed write means the host left; the read side reports it.
      }) {
  lastHostSettings_ = settings;
  writer_.setLimit(options.hostReceiveBuffer);
  probe();
}

PtyDeviceLink::~PtyDeviceLink() {
  closeMaster();
}

std::string PtyDeviceLink::path() const {
  return symlinkPath_.empty() ? slavePath_ : symlinkPath_;
}

std::optional<link::LineSettings> PtyDeviceLink::hostLineSettings() const {
  // Linux answers tcgetattr on a pty master with the slave's termios. Its
  // pty driver forces CS8 and clears PARENB on every tcsetattr
  // (drivers/tty/pty.c, pty_set_termios), so only baud and stop bits get
  // through; data bits and parity are taken to be the device's.
  termios t{};
  if (fd_ >= 0 && ::tcgetattr(fd_, &t) == 0) {
    if (auto s = lineSettingsOf(t)) {
      s->dataBits = lineSettings().dataBits;
      s->parity = lineSettings().parity;
      lastHostSettings_ = s;
    }
  }
  return lastHostSettings_;
}

void PtyDeviceLink::probe() {
  if (fd_ < 0) return;
  pollfd p{fd_, POLLIN, 0};
  const int n = ::poll(&p, 1, 0);
  if (n >= 0 && (p.revents & POLLHUP) == 0) {
    hostArrived();
    startRead();
    return;
  }
  probeTimer_.armAfter(options().attachProbe, [this] { probe(); });
}

void PtyDeviceLink::startRead() {
  master_.async_read_some(
      boost::asio::buffer(readBuffer_), [this, alive = std::weak_ptr<int>(alive_)](
                                            const boost::system::error_code& error, std::size_t n) {
        if (alive.expired() || error == boost::asio::error::operation_aborted || fd_ < 0) return;
        if (n > 0) fromHost(std::span<const std::uint8_t>(readBuffer_.data(), n));
        if (!error) {
          if (isOpen()) {
            whenHostMaySend([this, alive] {
              if (!alive.expired() && fd_ >= 0 && isOpen()) startRead();
            });
          }
          return;
        }
        if (error == boost::asio::error::eof || error.value() == EIO) {
          hostLeft("host closed the pty slave " + path() + " (master read: " + error.message() +
                   ")");
          if (isOpen()) {
            probe();
          } else {
            closeMaster();
          }
          return;
        }
        closeMaster();
        finalHangup("pty master read failed: " + error.message());
      });
}

void PtyDeviceLink::sendToHost(std::span<const std::uint8_t> bytes) {
  if (fd_ >= 0) countUnread(writer_.send(bytes));
}

void PtyDeviceLink::closeTransport() {
  drainThenClose(runner().now());
}

void PtyDeviceLink::drainThenClose(Instant started) {
  if (fd_ < 0) return;
  probeTimer_.cancel();
  // TIOCINQ on the slave counts what its line discipline holds unread;
  // bytes the kernel has not moved from the pty's flip buffer yet are not
  // counted, hence the minimum wait.
  constexpr Duration kMinimum = std::chrono::milliseconds(5);
  constexpr Duration kDeadline = std::chrono::milliseconds(250);
  const Duration waited = runner().now() - started;
  bool pending = writer_.backlog() > 0;
  if (!pending) {
    const int slave = ::open(slavePath_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    int waiting = 0;
    if (slave >= 0) {
      if (::ioctl(slave, TIOCINQ, &waiting) != 0) waiting = 0;
      ::close(slave);
    }
    pending = waiting > 0;
  }
  if ((pending || waited < kMinimum) && waited < kDeadline) {
    probeTimer_.armAfter(std::chrono::milliseconds(1),
                         [this, started] { drainThenClose(started); });
    return;
  }
  closeMaster();
}

void PtyDeviceLink::closeMaster() {
  probeTimer_.cancel();
  if (fd_ >= 0) {
    boost::system::error_code ignored;
    master_.close(ignored);
    fd_ = -1;
  }
  removeSymlink();
}

void PtyDeviceLink::removeSymlink() {
  if (symlinkPath_.empty()) return;
  // Only remove the link if it is still ours.
  char target[256] = {};
  const ssize_t n = ::readlink(symlinkPath_.c_str(), target, sizeof target - 1);
  if (n > 0 && std::string(target, static_cast<std::size_t>(n)) == slavePath_) {
    ::unlink(symlinkPath_.c_str());
  }
}

void PtyDeviceLink::close() {
  if (!isOpen()) return;
  markClosed();
  removeSymlink();  // nobody new should find a pty that is going away
  drainThenClose(runner().now());
}

}  // namespace director::io
