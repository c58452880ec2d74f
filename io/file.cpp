// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements file.hpp: Whole-file reads and writes with errors as values.
#include "io/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace director::io {
namespace {
Status errnoStatus(const std::string& what, const std::filesystem::path& path) {
  return {Errc::IoError, what + " " + path.string() + ": " + std::strerror(errno)};
}
}  // namespace

namespace {
std::string sizeText(std::uint64_t bytes) {
  if (bytes >= (1U << 20) && bytes % (1U << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (1U << 10) && bytes % (1U << 10) == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}
}  // namespace

int openForReading(const std::filesystem::path& path, std::string_view what, Status& status) {
  const std::string name = what.empty() ? std::string() : std::string(what) + " ";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    status = errnoStatus(what.empty() ? "cannot open" : "cannot open " + std::string(what), path);
    return -1;
  }
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd);
    status = {Errc::InvalidArgument, name + path.string() + " is a directory, not a file"};
    return -1;
  }
  status = Status::ok();
  return fd;
}

bytes::Bytes readFile(const std::filesystem::path& path, Status& status, std::uint64_t maxBytes) {
  const int fd = openForReading(path, "", status);
  if (fd < 0) return {};
  const auto tooLarge = [&](const std::string& what) {
    return Status(Errc::InvalidArgument,
                  path.string() + what + " the " + sizeText(maxBytes) + " this file may have");
  };
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) &&
      static_cast<std::uint64_t>(info.st_size) > maxBytes) {
    ::close(fd);
    status = tooLarge(" is " + std::to_string(info.st_size) + " bytes: larger than");
    return {};
  }
  // Read to the limit and one byte beyond: a device or pipe has no size.
  bytes::Bytes data;
  std::array<std::uint8_t, 64 * 1024> chunk;
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      status = errnoStatus("cannot read", path);
      ::close(fd);
      return {};
    }
    if (n == 0) break;
    data.insert(data.end(), chunk.begin(), chunk.begin() + n);
    if (data.size() > maxBytes) {
      ::close(fd);
      status = tooLarge(" holds more than");
      return {};
    }
  }
  ::close(fd);
  status = Status::ok();
  return data;
}

std::string readTextFile(const std::filesystem::path& path, Status& status,
                         std::uint64_t maxBytes) {
  const bytes::Bytes data = readFile(path, status, maxBytes);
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
