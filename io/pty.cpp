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

namespace {

/// A raw pty pair at `settings`; the slave is closed again (the host opens
/// it by path). The master is non-blocking and close-on-exec.
bool openPair(const link::LineSettings& settings, int& master, std::string& slavePath,
              Status& status) {
  termios raw{};
  makeRaw(raw);
  if (Status s = applyLineSettings(raw, settings); !s) {
    status = std::move(s);
    return false;
  }
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) {
    status = {Errc::IoError, "openpty failed: " + errnoText(errno)};
    return false;
  }
  // The slave is only held long enough to configure it: the host opens it
  // by path, and our closing it is what lets the master see the host leave.
  ::tcsetattr(slave, TCSANOW, &raw);
  ::close(slave);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  slavePath = name;
  return true;
}

/// Points `symlinkPath` at `target`, replacing a symlink already there.
Status pointSymlink(const std::string& symlinkPath, const std::string& target) {
  struct stat st {};
  if (::lstat(symlinkPath.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      return {Errc::InvalidArgument,
              symlinkPath + " exists and is not a symlink; choose another pty link path"};
    }
    ::unlink(symlinkPath.c_str());
  }
  if (::symlink(target.c_str(), symlinkPath.c_str()) != 0) {
    return {Errc::IoError,
            "cannot create symlink " + symlinkPath + " -> " + target + ": " + errnoText(errno)};
  }
  return Status::ok();
}

}  // namespace

std::unique_ptr<PtyDeviceLink> PtyDeviceLink::open(RealtimeRunner& runner,
                                                   const link::LineSettings& settings,
                                                   const std::string& symlinkPath,
                                                   const DeviceLinkOptions& options,
                                                   Status& status) {
  int master = -1;
  std::string name;
  if (!openPair(settings, master, name, status)) return nullptr;
  if (!symlinkPath.empty()) {
    if (Status s = pointSymlink(symlinkPath, name); !s) {
      ::close(master);
      status = std::move(s);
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
      replugTimer_(runner),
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
  if (fd_ >= 0) countDiscarded(writer_.send(bytes));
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

void PtyDeviceLink::unplugFor(Duration away) {
  if (fd_ < 0 || !isOpen()) return;
  hostLeft("the adapter of " + path() + " was unplugged");
  closeMaster();  // the host's reads fail; the symlink goes
  replugTimer_.armAfter(away, [this] {
    if (!isOpen()) return;
    int master = -1;
    std::string name;
    Status status;
    // openpty may give another /dev/pts/N: the symlink says where it is.
    if (!openPair(lineSettings(), master, name, status)) {
      finalHangup("the adapter could not come back: " + status.reason());
      return;
    }
    if (!symlinkPath_.empty()) {
      if (Status s = pointSymlink(symlinkPath_, name); !s) {
        ::close(master);
        finalHangup("the adapter could not come back: " + s.reason());
        return;
      }
    }
    master_.assign(master);
    fd_ = master;
    slavePath_ = name;
    probe();
  });
}

void PtyDeviceLink::close() {
  if (!isOpen()) return;
  replugTimer_.cancel();
  markClosed();
  removeSymlink();  // nobody new should find a pty that is going away
  drainThenClose(runner().now());
}

}  // namespace director::io
