// SPDX-License-Identifier: MIT
/// @file
/// @brief readSegmenterFile: io::readTextFile, then segment::parseSegmenterFile.
#include "apps/director/segmenter_input.hpp"

#include "core/segment/segmenter_file.hpp"
#include "io/file.hpp"

namespace director::app {

Status readSegmenterFile(const std::string& path, segment::SegmenterConfig* out) {
  Status status;
  const std::string text = io::readTextFile(path, status);
  if (!status) return status;
  return segment::parseSegmenterFile(text, path, out);
}

}  // namespace director::app
