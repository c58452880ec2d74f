// SPDX-License-Identifier: MIT
/// @file
/// @brief Recorded motion (Table 4.1 "record motion", "playback motion",
///        "interact with partner"): body frames kept in order, and their
///        text form for saving to and loading from a file (the file itself
///        is opened by apps/, not here).
///
/// Text form, one frame per line after a header line:
///   # director motion v1
///   T SEQ STALE a0 … a48 p0x p0y p0z … p10x p10y p10z roll pitch yaw
/// T is seconds since the recording's first frame, STALE the part mask,
/// angles in degrees (Dof order), positions in cm (Point order), the
/// torso's euler angles in degrees. Numbers are written so they read back
/// exactly.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/body/skeleton.hpp"
#include "core/status.hpp"

namespace director::control {

struct Recording {
  std::vector<body::BodyFrame> frames;
  [[nodiscard]] Duration length() const {
    return frames.empty() ? Duration::zero() : frames.back().updatedAt - frames.front().updatedAt;
  }
  /// The frame in effect `offset` after the first (the last one at or
  /// before it); frames must be non-empty.
  [[nodiscard]] const body::BodyFrame& at(Duration offset) const;
};

[[nodiscard]] std::string formatRecording(const Recording& recording);
/// Frames come back with updatedAt = `origin` + T. `text` may also be a
/// whole body-data recording (`director record`; it starts with the
/// "DIRECTOR-BODYDATA 1" magic): its model updates, NaN where a part was
/// not recorded, time 0 at the first update.
[[nodiscard]] Recording parseRecording(std::string_view text, Status& status,
                                       Instant origin = kTimeZero);

}  // namespace director::control
