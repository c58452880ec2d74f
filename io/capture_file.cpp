// SPDX-License-Identifier: MIT
#include "io/capture_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "io/file.hpp"
#include "io/termios.hpp"

namespace director::io {
std::unique_ptr<CaptureFileSink> CaptureFileSink::create(const std::filesystem::path& path,
                                                         const capture::Header& header,
                                                         Status& status) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    status = {Errc::IoError, "cannot create capture " + path.string() + ": " + errnoText(errno)};
    return nullptr;
  }
  if (!writeAll(fd, capture::encodeHeader(header))) {
    status = {Errc::IoError, "cannot write capture " + path.string() + ": " + errnoText(errno)};
    ::close(fd);
    return nullptr;
  }
  status = Status::ok();
  return std::unique_ptr<CaptureFileSink>(new CaptureFileSink(fd, path));
}

CaptureFileSink::~CaptureFileSink() {
  (void)close();
}

void CaptureFileSink::record(const capture::Event& event) {
  if (fd_ < 0 || !status_) {
    ++lost_;
    return;
  }
  frame_.clear();
  capture::appendEvent(frame_, event);
  // One write per frame: a kill between writes loses nothing complete.
  if (!writeAll(fd_, frame_)) {
    status_ = {Errc::IoError, "writing capture " + path_.string() + " failed: " + errnoText(errno)};
    ++lost_;
    return;
  }
  ++written_;
}

Status CaptureFileSink::close() {
  if (fd_ < 0) return status_;
  if (::fsync(fd_) != 0 && status_) {
    status_ = {Errc::IoError, "cannot flush capture " + path_.string() + ": " + errnoText(errno)};
  }
  ::close(fd_);
  fd_ = -1;
  return status_;
}

std::optional<capture::Capture> readCaptureFile(const std::filesystem::path& path, Status& status) {
  const bytes::Bytes data = readFile(path, status);
  if (!status) return std::nullopt;
  std::string error;
  auto capture = capture::decode(data, &error);
  if (!capture) {
    status = {Errc::InvalidArgument, path.string() + ": " + error};
    return std::nullopt;
  }
  status = Status::ok();
  return capture;
}

}  // namespace director::io
