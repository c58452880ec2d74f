// SPDX-License-Identifier: MIT
/// @file
/// @brief Test helper: feed a byte stream to a decoder in fixed-size chunks.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/bytes.hpp"

namespace director::eye::testing {

/// Feeds `stream` to `decoder` `chunk` bytes at a time (the last chunk may
/// be shorter) and returns every frame it produced.
template <class Decoder, class Frame>
std::vector<Frame> feedChunked(Decoder& decoder, const bytes::Bytes& stream, std::size_t chunk) {
  std::vector<Frame> out;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - i);
    decoder.feed(bytes::ByteSpan(stream.data() + i, n), out);
  }
  return out;
}

inline bytes::Bytes concat(const std::vector<bytes::Bytes>& parts) {
  bytes::Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace director::eye::testing
