// SPDX-License-Identifier: MIT
/// @file
/// @brief inotify on a set of directories, each watched through its nearest existing ancestor until
///        it exists, one callback per burst of changes on the real-time runner (dir_watch.hpp).
#include "io/dir_watch.hpp"

#include <sys/inotify.h>

#include <array>
#include <cerrno>
#include <set>

#include "io/termios.hpp"

namespace director::io {
namespace fs = std::filesystem;
namespace {

constexpr std::uint32_t kEvents =
    IN_CREATE | IN_DELETE | IN_MOVED_FROM | IN_MOVED_TO | IN_ATTRIB | IN_DELETE_SELF | IN_MOVE_SELF;

/// `dir`, or the nearest ancestor of it that exists.
fs::path nearestExisting(fs::path dir) {
  std::error_code error;
  while (!dir.empty() && !fs::is_directory(dir, error)) {
    const fs::path up = dir.parent_path();
    if (up == dir) break;
    dir = up;
  }
  return dir;
}

}  // namespace

struct DirectoryWatch::Impl {
  Impl(RealtimeRunner& r, std::vector<fs::path> d, Duration s, std::function<void()> f)
      : wanted(std::move(d)), settle(s), onChange(std::move(f)), timer(r), stream(r.context()) {}
  ~Impl() {
    boost::system::error_code ignored;
    stream.close(ignored);  // closes the inotify descriptor and its watches
  }

  /// (Re)adds a watch for each wanted directory, or for its nearest
  /// existing ancestor while it does not exist.
  void watchAll() {
    std::set<fs::path> dirs;
    for (const fs::path& d : wanted) dirs.insert(nearestExisting(d));
    for (const fs::path& d : dirs) {
      if (d.empty()) continue;
      // Adding a watch twice returns the same descriptor: harmless.
      if (::inotify_add_watch(fd, d.c_str(), kEvents) >= 0) ++watches;
    }
  }

  void read() {
    stream.async_read_some(
        boost::asio::buffer(buffer), [this, alive = std::weak_ptr<int>(alive)](
                                         const boost::system::error_code& error, std::size_t n) {
          if (alive.expired() || error) return;
          bool rewatch = false;
          for (std::size_t at = 0; at + sizeof(inotify_event) <= n;) {
            const auto* e = reinterpret_cast<const inotify_event*>(buffer.data() + at);
            // A directory made or gone (/dev/serial/by-id with the first
            // adapter, or without the last): the watches follow.
            if (e->mask & (IN_ISDIR | IN_IGNORED | IN_DELETE_SELF | IN_MOVE_SELF)) rewatch = true;
            at += sizeof(inotify_event) + e->len;
          }
          if (rewatch) watchAll();
          timer.armAfter(settle, [this] {
            if (onChange) onChange();
          });
          read();
        });
  }

  std::vector<fs::path> wanted;
  Duration settle;
  std::function<void()> onChange;
  Timer timer;
  int fd = -1;
  int watches = 0;
  boost::asio::posix::stream_descriptor stream;
  alignas(inotify_event) std::array<char, 4096> buffer{};
  std::shared_ptr<int> alive = std::make_shared<int>(0);
};

DirectoryWatch::DirectoryWatch(RealtimeRunner& runner, std::vector<fs::path> directories,
                               Duration settle, std::function<void()> onChange)
    : impl_(std::make_unique<Impl>(runner, std::move(directories), settle, std::move(onChange))) {}

DirectoryWatch::~DirectoryWatch() = default;

Status DirectoryWatch::start() {
  impl_->fd = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (impl_->fd < 0) return {Errc::IoError, "inotify_init1: " + errnoText(errno)};
  impl_->stream.assign(impl_->fd);
  impl_->watchAll();
  if (impl_->watches == 0) {
    return {Errc::IoError,
            "cannot watch " +
                (impl_->wanted.empty() ? std::string("nothing") : impl_->wanted.front().string()) +
                ": " + errnoText(errno)};
  }
  impl_->read();
  return Status::ok();
}

}  // namespace director::io
