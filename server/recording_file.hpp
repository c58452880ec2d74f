// SPDX-License-Identifier: MIT
/// @file
/// @brief Body-data recordings on disk (docs/bodydata-format.md): an
///        append-only writer and a streaming reader.
///
/// The writer appends each entry with one write(2) of the whole frame to a
/// file opened with O_APPEND and no user-space buffer, so a recorder killed
/// at any instant loses at most the entry it was writing. The reader reads
/// in chunks (a long recording is never held in memory whole), returns
/// every complete entry and then says how the file ended.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/bms/recording.hpp"
#include "core/status.hpp"
#include "io/file.hpp"

namespace director::server {

class RecordingWriter {
 public:
  /// Creates (or truncates) `path` and writes the magic line and header.
  static std::unique_ptr<RecordingWriter> create(const std::filesystem::path& path,
                                                 const framing::TextHeader& header, Status& status);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Appends one entry: `message` is one whole encoded server message.
  /// After a failed write, later entries are counted as lost.
  Status append(Instant receivedAt, bytes::ByteSpan message);
  /// Forces written entries to stable storage (fdatasync).
  Status sync();
  /// Syncs and closes; later appends are lost.
  Status close();

  [[nodiscard]] std::uint64_t entries() const { return file_->framesWritten(); }
  [[nodiscard]] std::uint64_t lost() const { return file_->framesLost(); }
  [[nodiscard]] const std::filesystem::path& path() const { return file_->path(); }

 private:
  explicit RecordingWriter(std::unique_ptr<io::AppendOnlyFile> file) : file_(std::move(file)) {}

  std::unique_ptr<io::AppendOnlyFile> file_;
  bytes::Bytes frame_;  ///< reused for each entry's frame
};

class RecordingReader {
 public:
  /// Opens `path` and reads through its header. IoError if it cannot be
  /// read, InvalidArgument if it is a directory or not a recording.
  static std::unique_ptr<RecordingReader> open(const std::filesystem::path& path, Status& status);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  [[nodiscard]] const framing::TextHeader& header() const { return header_; }
  /// The next entry; false at the end of the recording. problem() then says
  /// whether it ended cleanly, at a torn tail, or at damage.
  bool next(bms::RecordingEntry& entry);
  /// Back to the first entry (for looping playback).
  Status rewind();

  [[nodiscard]] const std::optional<std::string>& problem() const { return problem_; }
  [[nodiscard]] bool tornTail() const { return torn_; }
  [[nodiscard]] bool damaged() const { return damaged_; }
  [[nodiscard]] std::uint64_t entriesRead() const { return entriesRead_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  RecordingReader(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  /// Reads until the decoder yields an entry or stops; Status for I/O errors.
  bms::RecordingDecoder::Step step(bms::RecordingEntry& entry, Status& status);

  int fd_;
  std::filesystem::path path_;
  bms::RecordingDecoder decoder_;
  framing::TextHeader header_;
  std::optional<bms::RecordingEntry> pending_;  ///< the first entry, read with the header
  std::optional<std::string> problem_;
  bool torn_ = false;
  bool damaged_ = false;
  bool ended_ = false;
  std::uint64_t entriesRead_ = 0;
};

}  // namespace director::server
