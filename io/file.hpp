// SPDX-License-Identifier: MIT
/// @file
/// @brief Whole-file reads and writes with errors as values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "core/bytes.hpp"
#include "core/status.hpp"

namespace director::io {

/// Reads a whole file. On failure returns the reason in `status`.
[[nodiscard]] bytes::Bytes readFile(const std::filesystem::path& path, Status& status);
[[nodiscard]] std::string readTextFile(const std::filesystem::path& path, Status& status);

/// Writes a file atomically: a temporary beside it, fsync, then rename, so
/// a reader never sees half a file.
Status writeFileAtomic(const std::filesystem::path& path, bytes::ByteSpan data);
Status writeTextFileAtomic(const std::filesystem::path& path, const std::string& text);

/// Writes all of `data` to `fd`, retrying short writes and EINTR: one
/// write(2) for a frame that fits the pipe or file, so an append-only file
/// loses at most the frame being written when its writer is killed.
/// False on failure, with errno set.
[[nodiscard]] bool writeAll(int fd, bytes::ByteSpan data);

/// An append-only file of self-contained frames (byte captures, body-data
/// recordings): created or truncated with its header, then one write(2) per
/// frame to a file opened with O_APPEND and no user-space buffer, so a
/// writer killed at any instant loses at most the frame it was writing and
/// a reader keeps every complete frame before it. Errors are values: after
/// a failed write, status() holds the reason and every later frame is
/// refused and counted as lost.
class AppendOnlyFile {
 public:
  /// Creates (or truncates) `path` and writes `header`. `what` names the
  /// file in messages ("capture", "recording"). Null on failure, with the
  /// reason in `status`.
  static std::unique_ptr<AppendOnlyFile> create(const std::filesystem::path& path,
                                                std::string_view what, bytes::ByteSpan header,
                                                Status& status);
  /// Closes (with sync) if still open.
  ~AppendOnlyFile();
  AppendOnlyFile(const AppendOnlyFile&) = delete;
  AppendOnlyFile& operator=(const AppendOnlyFile&) = delete;

  /// Appends one whole frame with one write. Closed when the file is
  /// closed; the earlier failure once one happened.
  Status append(bytes::ByteSpan frame);
  /// Forces written frames to stable storage (fdatasync: the data and the
  /// file's length).
  Status sync();
  /// Syncs and closes; later frames are lost. Returns the file's status.
  Status close();

  [[nodiscard]] const Status& status() const { return status_; }
  [[nodiscard]] std::uint64_t framesWritten() const { return written_; }
  [[nodiscard]] std::uint64_t framesLost() const { return lost_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  AppendOnlyFile(int fd, std::filesystem::path path, std::string_view what)
      : fd_(fd), path_(std::move(path)), what_(what) {}

  int fd_;
  std::filesystem::path path_;
  std::string what_;
  Status status_;
  std::uint64_t written_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace director::io
