// SPDX-License-Identifier: MIT
/// @file
/// @brief LineReader on an Asio stream descriptor, or a whole read for
///        descriptors epoll cannot watch (line_reader.hpp).
#include "io/line_reader.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/asio.hpp"

namespace director::io {

struct LineReader::Impl : std::enable_shared_from_this<LineReader::Impl> {
  explicit Impl(RealtimeRunner& r) : runner(r), stream(r.context()) {}

  void deliver(std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++lines;
    if (onLine) onLine(std::move(line));
  }
  void end(const Status& why) {
    if (stopped) return;
    stopped = true;
    if (onEnd) onEnd(why);
  }
  /// Splits `pending` into complete lines (and cuts an overlong one).
  void split() {
    for (;;) {
      const auto nl = pending.find('\n');
      if (nl == std::string::npos) {
        if (pending.size() >= kMaxLineBytes) {
          std::string line = pending.substr(0, kMaxLineBytes);
          pending.erase(0, kMaxLineBytes);
          deliver(std::move(line));
          if (stopped) return;
          continue;
        }
        return;
      }
      std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      deliver(std::move(line));
      if (stopped) return;
    }
  }
  void readSome() {
    stream.async_read_some(
        boost::asio::buffer(chunk),
        [self = shared_from_this()](const boost::system::error_code& error, std::size_t n) {
          if (self->stopped) return;
          self->pending.append(self->chunk.data(), n);
          self->split();
          if (self->stopped) return;
          if (error) {
            if (!self->pending.empty()) self->deliver(std::exchange(self->pending, {}));
            self->end(error == boost::asio::error::eof
                          ? Status::ok()
                          : Status{Errc::IoError, "reading standard input: " + error.message()});
            return;
          }
          self->readSome();
        });
  }

  RealtimeRunner& runner;
  boost::asio::posix::stream_descriptor stream;
  std::array<char, 1024> chunk{};
  std::string pending;
  std::function<void(std::string)> onLine;
  std::function<void(const Status&)> onEnd;
  std::uint64_t lines = 0;
  int fd = -1;
  int flags = -1;  ///< the descriptor's flags before reading began
  bool stopped = false;
};

LineReader::LineReader(RealtimeRunner& runner, int fd) : impl_(std::make_shared<Impl>(runner)) {
  impl_->fd = ::dup(fd);
}

LineReader::~LineReader() {
  stop();
}

Status LineReader::start(std::function<void(std::string)> onLine,
                         std::function<void(const Status&)> onEnd) {
  Impl& i = *impl_;
  if (i.fd < 0) return {Errc::IoError, std::string("standard input: ") + std::strerror(errno)};
  i.onLine = std::move(onLine);
  i.onEnd = std::move(onEnd);
  boost::system::error_code error;
  i.stream.assign(i.fd, error);
  if (!error) {
    // Asio makes the descriptor non-blocking, and a duplicate shares that
    // flag with the terminal: stop() puts the flags back.
    i.flags = ::fcntl(i.fd, F_GETFL);
    i.readSome();
    return Status::ok();
  }
  // Not pollable (a regular file, /dev/null): it is all there already.
  // Hand its lines over from the runner, after start() returns.
  const int fd = std::exchange(i.fd, -1);
  std::string all;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      all.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  ::close(fd);
  i.runner.scheduleAt(i.runner.now(), [self = impl_, all = std::move(all)]() mutable {
    if (self->stopped) return;
    self->pending = std::move(all);
    self->split();
    if (!self->pending.empty()) self->deliver(std::exchange(self->pending, {}));
    self->end(Status::ok());
  });
  return Status::ok();
}

void LineReader::stop() {
  Impl& i = *impl_;
  i.stopped = true;
  i.onLine = {};
  i.onEnd = {};
  boost::system::error_code ignored;
  if (i.stream.is_open()) {
    if (i.flags >= 0) ::fcntl(i.stream.native_handle(), F_SETFL, i.flags);
    i.stream.cancel(ignored);
    i.stream.close(ignored);
  } else if (i.fd >= 0) {
    ::close(std::exchange(i.fd, -1));
  }
}

std::uint64_t LineReader::lines() const {
  return impl_->lines;
}

}  // namespace director::io
