// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recorded_motion.hpp: a body-data recording as a motion script.
#include "core/motion/recorded_motion.hpp"

#include <cmath>

#include "core/bms/recording.hpp"

namespace director::motion {
namespace {

using body::Part;

// The part whose staleness hides a channel's value.
Part channelPart(std::size_t channel) {
  if (channel < body::kDofCount) return body::partOf(static_cast<body::Dof>(channel));
  return Part::Torso;
}

// The channel's value in a frame (torso position absolute, cm).
double channelValue(const body::BodyFrame& f, std::size_t channel) {
  if (channel < body::kDofCount) return f.angleDeg[channel];
  const std::size_t k = channel - kTorsoX;
  if (k < 3) return f.position(body::Point::TorsoCenter)[static_cast<Eigen::Index>(k)];
  return f.torsoEulerDeg[static_cast<Eigen::Index>(k - 3)];
}

bool isAngle(std::size_t channel) { return channel < kTorsoX || channel >= kTorsoX + 3; }

bool hidden(const body::BodyFrame& f, Part part) {
  return (f.stale & body::maskOf(part)) != 0;
}

}  // namespace

Status scriptFromFrames(std::span<const body::BodyFrame> frames, std::string name,
                        MotionScript* out) {
  if (frames.empty()) return {Errc::InvalidArgument, "a recording with no body data is no motion"};
  MotionScript m;
  m.name = std::move(name);
  m.description = "recorded motion (" + std::to_string(frames.size()) + " model updates)";
  m.torsoAbsolute = true;
  const Instant t0 = frames.front().updatedAt;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    KeyframeTrack track;
    track.channel = c;
    track.interpolation = Interpolation::Linear;
    const Part part = channelPart(c);
    for (const body::BodyFrame& f : frames) {
      double v = channelValue(f, c);
      if (!std::isfinite(v) || hidden(f, part)) continue;
      if (isAngle(c) && !track.points.empty()) {
        const double previous = track.points.back().second;
        v = previous + std::remainder(v - previous, 360.0);
      }
      track.points.emplace_back(toSeconds(f.updatedAt - t0), v);
    }
    if (!track.points.empty()) m.setKeyframes(std::move(track));
  }
  // The tracker lost the eye where the recorded eye is stale or NaN.
  bool losing = false;
  double lostFrom = 0.0;
  for (const body::BodyFrame& f : frames) {
    const double t = toSeconds(f.updatedAt - t0);
    const bool lost = hidden(f, Part::Eye) ||
                      !std::isfinite(f.angle(body::Dof::EyeElevation)) ||
                      !std::isfinite(f.angle(body::Dof::EyeAzimuth));
    if (lost && !losing) lostFrom = t;
    if (!lost && losing) m.blinks.emplace_back(lostFrom, t - lostFrom);
    losing = lost;
  }
  const double end = toSeconds(frames.back().updatedAt - t0);
  if (losing && end > lostFrom) m.blinks.emplace_back(lostFrom, end - lostFrom);
  m.explicitDuration = end;
  *out = std::move(m);
  return Status::ok();
}

Status scriptFromRecording(bytes::ByteSpan file, MotionScript* out) {
  Status status;
  const bms::RecordedFrames recorded = bms::framesFromRecording(file, status);
  if (!status) return {status.code(), "recording: " + status.reason()};
  return scriptFromFrames(recorded.frames, "recording", out);
}

}  // namespace director::motion
