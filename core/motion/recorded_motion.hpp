// SPDX-License-Identifier: MIT
/// @file
/// @brief A body-data recording as a motion script: every recorded model
///        update becomes a key of each channel's linear keyframe track, so a
///        recorded person drives the scripted subject (and through the
///        forward model, the emulated devices) exactly where a script would
///        (docs/motion-scripts.md § Recordings as motion).
///
/// MotionScript::parse calls this when its text is a recording (it starts
/// with the "DIRECTOR-BODYDATA 1" magic), so every place that accepts a
/// motion script accepts a recording, through the same type.
///
/// What is done with what a recording holds:
/// - angles are unwrapped along time (the body model reports abductions in
///   (−90, 270] and twists in (−180, 180]: a step across the cut becomes the
///   short way round, so interpolation never swings through a full turn);
/// - a value that is NaN or whose part is stale is skipped: the track
///   interpolates across the gap (and holds its first / last value outside);
/// - the torso's position is the recorded one, in the world frame
///   (MotionScript::torsoAbsolute), not an offset from the replaying rig's
///   standing position;
/// - eye updates that are stale or NaN (the tracker lost the pupil) become
///   `blinks:`, so the emulated tracker loses track there too;
/// - a channel the recording never carried keeps its rest value (0).
#pragma once

#include <span>
#include <string>

#include "core/body/skeleton.hpp"
#include "core/bytes.hpp"
#include "core/motion/script.hpp"
#include "core/status.hpp"

namespace director::motion {

/// The script of recorded frames (in time order; at least one). Time 0 is
/// the first frame's update. InvalidArgument if `frames` is empty.
[[nodiscard]] Status scriptFromFrames(std::span<const body::BodyFrame> frames, std::string name,
                                      MotionScript* out);

/// The script of a whole recording file's bytes (bms::framesFromRecording).
[[nodiscard]] Status scriptFromRecording(bytes::ByteSpan file, MotionScript* out);

}  // namespace director::motion
