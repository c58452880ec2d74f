// SPDX-License-Identifier: MIT
/// @file
/// @brief Device events in the program's log: the level is the event's own
///        severity (decided once, by the driver's event table).
#pragma once

#include <string>

#include <spdlog/spdlog.h>

#include "core/device/vocabulary.hpp"

namespace director::app {

/// Logs `line` at the level `e.severity` asks for.
inline void logEvent(const device::Event& e, const std::string& line) {
  switch (e.severity) {
    case device::Severity::Debug: spdlog::debug("{}", line); return;
    case device::Severity::Info: spdlog::info("{}", line); return;
    case device::Severity::Warning: spdlog::warn("{}", line); return;
    case device::Severity::Error: spdlog::error("{}", line); return;
  }
}

}  // namespace director::app
