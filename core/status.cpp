// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements status.hpp: Errors as values.
#include "core/status.hpp"

namespace director {

std::string_view errcName(Errc code) {
  switch (code) {
    case Errc::Ok: return "ok";
    case Errc::Unsupported: return "unsupported";
    case Errc::InvalidArgument: return "invalid argument";
    case Errc::IoError: return "i/o error";
    case Errc::Closed: return "closed";
    case Errc::Timeout: return "timeout";
    case Errc::Protocol: return "protocol error";
    case Errc::Busy: return "busy";
  }
  return "unknown";
}

std::string Status::toString() const {
  if (isOk()) return "ok";
  std::string text{errcName(code_)};
  if (!reason_.empty()) {
    text += ": ";
    text += reason_;
  }
  return text;
}

}  // namespace director
