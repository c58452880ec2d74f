// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recording_file.hpp: Body-data recordings on disk (docs/bodydata-format.md).
#include "server/recording_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>

#include "io/file.hpp"
#include "io/termios.hpp"

namespace director::server {
namespace {

using io::errnoText;

constexpr std::size_t kChunk = 64 * 1024;

}  // namespace

std::unique_ptr<RecordingWriter> RecordingWriter::create(const std::filesystem::path& path,
                                                         const framing::TextHeader& header,
                                                         Status& status) {
  auto file =
      io::AppendOnlyFile::create(path, "recording", bms::encodeRecordingStart(header), status);
  if (!file) return nullptr;
  return std::unique_ptr<RecordingWriter>(new RecordingWriter(std::move(file)));
}

RecordingWriter::~RecordingWriter() = default;

Status RecordingWriter::append(Instant receivedAt, bytes::ByteSpan message) {
  frame_.clear();
  bms::appendEntry(frame_, receivedAt, message);
  return file_->append(frame_);
}

Status RecordingWriter::sync() {
  return file_->sync();
}

Status RecordingWriter::close() {
  return file_->close();
}

std::unique_ptr<RecordingReader> RecordingReader::open(const std::filesystem::path& path,
                                                       Status& status) {
  const int fd = io::openForReading(path, "recording", status);
  if (fd < 0) return nullptr;
  std::unique_ptr<RecordingReader> reader(new RecordingReader(fd, path));
  bms::RecordingEntry first;
  const auto step = reader->step(first, status);
  if (!status) return nullptr;
  if (!reader->decoder_.header()) {
    status = {
        Errc::InvalidArgument,
        path.string() + ": " + reader->decoder_.problem().value_or("not a body-data recording")};
    return nullptr;
  }
  reader->header_ = *reader->decoder_.header();
  if (step == bms::RecordingDecoder::Step::Entry) reader->pending_ = std::move(first);
  status = Status::ok();
  return reader;
}

RecordingReader::~RecordingReader() {
  if (fd_ >= 0) ::close(fd_);
}

bms::RecordingDecoder::Step RecordingReader::step(bms::RecordingEntry& entry, Status& status) {
  std::array<std::uint8_t, kChunk> chunk;
  for (;;) {
    const auto s = decoder_.next(entry);
    if (s != bms::RecordingDecoder::Step::NeedMore) return s;
    const ssize_t n = ::read(fd_, chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      status = {Errc::IoError,
                "reading recording " + path_.string() + " failed: " + errnoText(errno)};
      return bms::RecordingDecoder::Step::Error;
    }
    if (n == 0) {
      decoder_.finish();
    } else {
      decoder_.feed(bytes::ByteSpan(chunk.data(), static_cast<std::size_t>(n)));
    }
  }
}

bool RecordingReader::next(bms::RecordingEntry& entry) {
  if (pending_) {
    entry = std::move(*pending_);
    pending_.reset();
    ++entriesRead_;
    return true;
  }
  if (ended_) return false;
  Status status;
  const auto s = step(entry, status);
  if (s == bms::RecordingDecoder::Step::Entry) {
    ++entriesRead_;
    return true;
  }
  ended_ = true;
  if (!status) {
    problem_ = status.reason();
    damaged_ = true;
  } else {
    problem_ = decoder_.problem();
    torn_ = decoder_.tornTail();
    damaged_ = s == bms::RecordingDecoder::Step::Error;
  }
  return false;
}

Status RecordingReader::rewind() {
  if (::lseek(fd_, 0, SEEK_SET) < 0) {
    return {Errc::IoError, "cannot rewind recording " + path_.string() + ": " + errnoText(errno)};
  }
  decoder_ = bms::RecordingDecoder{};
  pending_.reset();
  problem_.reset();
  torn_ = damaged_ = ended_ = false;
  entriesRead_ = 0;
  bms::RecordingEntry first;
  Status status;
  const auto s = step(first, status);
  if (!status) return status;
  if (s == bms::RecordingDecoder::Step::Entry) pending_ = std::move(first);
  return Status::ok();
}

}  // namespace director::server
