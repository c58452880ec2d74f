// SPDX-License-Identifier: MIT
/// @file
/// @brief Byte captures on disk: a capture::Sink that writes a capture file
///        as events happen, and the reader `director capture show` uses.
///
/// The file (docs/capture-format.md) is written header first, then one
/// frame per event, each with a single write(2) straight to the file (no
/// user-space buffer), so a writer that is killed loses at most the event
/// it was writing, and the reader reports that torn tail and keeps every
/// complete event before it.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "core/capture/capture.hpp"
#include "core/status.hpp"
#include "io/file.hpp"

namespace director::io {

class CaptureFileSink final : public capture::Sink {
 public:
  /// Creates (or truncates) `path` and writes the magic line and header.
  static std::unique_ptr<CaptureFileSink> create(const std::filesystem::path& path,
                                                 const capture::Header& header, Status& status);
  ~CaptureFileSink() override;
  CaptureFileSink(const CaptureFileSink&) = delete;
  CaptureFileSink& operator=(const CaptureFileSink&) = delete;

  /// Appends one event. A failed write is remembered in status() and later
  /// events are counted as lost; recording never throws.
  void record(const capture::Event& event) override;
  /// Flushes to stable storage and closes; further events are lost.
  Status close();

  [[nodiscard]] const Status& status() const { return file_->status(); }
  [[nodiscard]] std::uint64_t eventsWritten() const { return file_->framesWritten(); }
  [[nodiscard]] std::uint64_t eventsLost() const { return file_->framesLost(); }
  [[nodiscard]] const std::filesystem::path& path() const { return file_->path(); }

 private:
  explicit CaptureFileSink(std::unique_ptr<AppendOnlyFile> file) : file_(std::move(file)) {}

  std::unique_ptr<AppendOnlyFile> file_;
  bytes::Bytes frame_;  ///< reused for each event's frame
};

/// The largest capture file readCaptureFile() reads: it holds the whole
/// capture in memory (about 4 bytes per byte of file once decoded).
inline constexpr std::uint64_t kMaxCaptureFileBytes = 128U << 20;

/// Reads a capture file. IoError when it cannot be read, InvalidArgument
/// when it is a directory, larger than kMaxCaptureFileBytes or not a
/// capture (missing magic or header). A torn or damaged tail is not a
/// failure: the capture's `problem` says where it stopped.
[[nodiscard]] std::optional<capture::Capture> readCaptureFile(const std::filesystem::path& path,
                                                              Status& status);

}  // namespace director::io
