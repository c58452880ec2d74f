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

/// The most a text input file (rig, scenario, motion script, calibration,
/// transcript, raw device script) may hold. yaml-cpp needs about 50 bytes of
/// memory per byte of YAML, so this bounds a loader at about 200 MiB; the
/// largest file in scenarios/ is under 4 KiB (docs/limits.md).
inline constexpr std::uint64_t kMaxTextFileBytes = 4U << 20;

/// The most a body-data recording read whole may hold (docs/bodydata-format.md;
/// motion from a recording, `convert --format bvh`): 128 MiB, hours of
/// every part at 100 Hz. Readers that stream a recording (play, convert to
/// CSV) have no such limit.
inline constexpr std::uint64_t kMaxRecordingFileBytes = 128U << 20;

/// Reads a whole file of at most `maxBytes`. On failure returns nothing and
/// says why in `status`, naming the path: it cannot be opened (the OS's
/// reason), it is a directory, it is larger than `maxBytes` (also for a
/// device or pipe that never ends, e.g. /dev/zero), or reading failed.
/// Errc::InvalidArgument for a directory or an oversized file (a wrong
/// path given), Errc::IoError otherwise.
[[nodiscard]] bytes::Bytes readFile(const std::filesystem::path& path, Status& status,
                                    std::uint64_t maxBytes);
[[nodiscard]] std::string readTextFile(const std::filesystem::path& path, Status& status,
                                       std::uint64_t maxBytes = kMaxTextFileBytes);

/// Opens `path` for reading (O_RDONLY | O_CLOEXEC) and checks that it is not
/// a directory. The descriptor, or -1 with the reason in `status` (naming
/// `what` and the path: "cannot open recording /tmp/x: No such file").
[[nodiscard]] int openForReading(const std::filesystem::path& path, std::string_view what,
                                 Status& status);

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
