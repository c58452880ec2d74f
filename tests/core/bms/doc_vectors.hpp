// SPDX-License-Identifier: MIT
/// @file
/// @brief Reads the "**Vector `name`**" hex blocks out of the protocol and
///        recording documents, so the documents' examples are the tests'
///        golden bytes.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/bytes.hpp"

namespace director::bms::testing {

/// name → bytes of every vector in the document at `path`.
inline std::map<std::string, bytes::Bytes> docVectorsAt(const std::string& path) {
  const std::string file = path;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  std::map<std::string, bytes::Bytes> vectors;
  const std::string marker = "**Vector `";
  const std::string fence = "```hex\n";
  for (std::size_t at = doc.find(marker); at != std::string::npos; at = doc.find(marker, at + 1)) {
    const std::size_t nameStart = at + marker.size();
    const std::string name = doc.substr(nameStart, doc.find('`', nameStart) - nameStart);
    const std::size_t open = doc.find(fence, nameStart);
    const std::size_t close = doc.find("```", open + fence.size());
    if (open == std::string::npos || close == std::string::npos) {
      throw std::runtime_error("vector " + name + " in " + file + " has no hex block");
    }
    auto data = bytes::fromHex(doc.substr(open + fence.size(), close - open - fence.size()));
    if (!data) throw std::runtime_error("vector " + name + " in " + file + " is not hex");
    vectors[name] = *data;
  }
  return vectors;
}

#ifdef DIRECTOR_SOURCE_DIR
/// name → bytes of every vector in `docs/<file>`.
inline std::map<std::string, bytes::Bytes> docVectors(const std::string& file) {
  return docVectorsAt(std::string(DIRECTOR_SOURCE_DIR) + "/docs/" + file);
}
#endif

}  // namespace director::bms::testing
