// SPDX-License-Identifier: MIT
/// @file
/// @brief Whole-file reads and writes with errors as values.
#pragma once

#include <filesystem>
#include <string>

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

}  // namespace director::io
