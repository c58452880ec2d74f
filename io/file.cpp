// SPDX-License-Identifier: MIT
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

Status writeTextFileAtomic(const std::filesystem::path& path, const std::string& text) {
  const auto* begin = reinterpret_cast<const std::uint8_t*>(text.data());
  return writeFileAtomic(path, bytes::ByteSpan(begin, text.size()));
}

}  // namespace director::io
