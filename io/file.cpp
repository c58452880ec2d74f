// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements file.hpp: Whole-file reads and writes with errors as values.
#include "io/file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace director::io {
namespace {
Status errnoStatus(const std::string& what, const std::filesystem::path& path) {
  return {Errc::IoError, what + " " + path.string() + ": " + std::strerror(errno)};
}
}  // namespace

bytes::Bytes readFile(const std::filesystem::path& path, Status& status) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    status = errnoStatus("cannot open", path);
    return {};
  }
  bytes::Bytes data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    status = errnoStatus("cannot read", path);
    return {};
  }
  status = Status::ok();
  return data;
}

std::string readTextFile(const std::filesystem::path& path, Status& status) {
  const bytes::Bytes data = readFile(path, status);
  return {data.begin(), data.end()};
}

Status writeFileAtomic(const std::filesystem::path& path, bytes::ByteSpan data) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return errnoStatus("cannot create", temporary);
  if (!writeAll(fd, data)) {
    Status s = errnoStatus("cannot write", temporary);
    ::close(fd);
    return s;
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) return errnoStatus("cannot flush", temporary);
  if (::rename(temporary.c_str(), path.c_str()) != 0) return errnoStatus("cannot rename to", path);
  return Status::ok();
}

bool writeAll(int fd, bytes::ByteSpan data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::unique_ptr<AppendOnlyFile> AppendOnlyFile::create(const std::filesystem::path& path,
                                                       std::string_view what,
                                                       bytes::ByteSpan header, Status& status) {
  const std::string name(what);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    status = errnoStatus("cannot create " + name, path);
    return nullptr;
  }
  if (!writeAll(fd, header)) {
    status = errnoStatus("cannot write " + name, path);
    ::close(fd);
    return nullptr;
  }
  status = Status::ok();
  return std::unique_ptr<AppendOnlyFile>(new AppendOnlyFile(fd, path, what));
}

AppendOnlyFile::~AppendOnlyFile() {
  (void)close();
}

Status AppendOnlyFile::append(bytes::ByteSpan frame) {
  if (fd_ < 0 || !status_) {
    ++lost_;
    return status_.isOk() ? Status(Errc::Closed, what_ + " " + path_.string() + " is closed")
                          : status_;
  }
  // One write per frame: a kill between writes loses nothing complete.
  if (!writeAll(fd_, frame)) {
    status_ = errnoStatus("cannot write " + what_, path_);
    ++lost_;
    return status_;
  }
  ++written_;
  return Status::ok();
}

Status AppendOnlyFile::sync() {
  if (fd_ >= 0 && status_ && ::fdatasync(fd_) != 0) {
    status_ = errnoStatus("cannot flush " + what_, path_);
  }
  return status_;
}

Status AppendOnlyFile::close() {
  if (fd_ < 0) return status_;
  (void)sync();
  ::close(fd_);
  fd_ = -1;
  return status_;
}

Status writeTextFileAtomic(const std::filesystem::path& path, const std::string& text) {
  const auto* begin = reinterpret_cast<const std::uint8_t*>(text.data());
  return writeFileAtomic(path, bytes::ByteSpan(begin, text.size()));
}

}  // namespace director::io
