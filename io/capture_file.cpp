// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements capture_file.hpp: Byte captures on disk.
#include "io/capture_file.hpp"

namespace director::io {

std::unique_ptr<CaptureFileSink> CaptureFileSink::create(const std::filesystem::path& path,
                                                         const capture::Header& header,
                                                         Status& status) {
  auto file = AppendOnlyFile::create(path, "capture", capture::encodeHeader(header), status);
  if (!file) return nullptr;
  return std::unique_ptr<CaptureFileSink>(new CaptureFileSink(std::move(file)));
}

CaptureFileSink::~CaptureFileSink() = default;

void CaptureFileSink::record(const capture::Event& event) {
  frame_.clear();
  capture::appendEvent(frame_, event);
  (void)file_->append(frame_);  // a failure stays in status(); the event is counted lost
}

Status CaptureFileSink::close() {
  return file_->close();
}

std::optional<capture::Capture> readCaptureFile(const std::filesystem::path& path, Status& status) {
  const bytes::Bytes data = readFile(path, status, kMaxCaptureFileBytes);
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
