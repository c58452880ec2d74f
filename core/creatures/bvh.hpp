// SPDX-License-Identifier: MIT
/// @file
/// @brief Body frames as Biovision Hierarchy (BVH) motion: the graphical body's joint-segment
///        tree (gbody.hpp) as the HIERARCHY, each frame mapped onto it by the Body Control
///        System (direct mapping) as the MOTION (docs/bodydata-format.md § BVH export).
///
/// Channels: the root (trunk) has 6 — Xposition Yposition Zposition (cm, on the stage) then
/// Zrotation Xrotation Yrotation of its orientation on the stage — and every other joint 3,
/// Zrotation Xrotation Yrotation of its joint rotation (the product of its DOF rotations, in
/// their order), in degrees, unwrapped along time. Axes are the thesis's: X forward, Y left,
/// Z up (in Blender's importer: Forward X, Up Z). A leaf ends with an End Site at the end of
/// its bone. Frames are sampled every `frameSeconds` from the first frame on, each taking the
/// last body frame at or before its instant; a value a frame lacks (NaN) counts as 0°, a
/// missing torso position as the last known one.
#pragma once

#include <span>
#include <string>

#include "core/body/skeleton.hpp"

namespace director::creatures {

struct BvhText {
  std::string text;
  std::size_t frames = 0;
  std::size_t channels = 0;  ///< per frame
};

/// `frames` in time order, at least one; frameSeconds > 0.
[[nodiscard]] BvhText formatBvh(std::span<const body::BodyFrame> frames, double frameSeconds);

/// The median interval between consecutive frames (0.01 s if fewer than two).
[[nodiscard]] double medianFrameInterval(std::span<const body::BodyFrame> frames);

}  // namespace director::creatures
