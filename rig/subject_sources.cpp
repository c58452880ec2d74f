// SPDX-License-Identifier: MIT
#include "rig/subject_sources.hpp"

#include "core/motion/gestures.hpp"
#include "drivers/cyberglove/protocol.hpp"

namespace director::rig {

fob::emu::BirdReading SubjectBirdSource::read(int fbbAddress, Instant t) {
  fob::emu::BirdReading r;
  const auto s = subject_->bird(fbbAddress, t);
  if (!s) {
    // A bird the rig does not bind (a spare unit): lying still 30 in out
    // along the transmitter's -X, where the subject stands (AFT).
    r.positionIn = {-30.0, 0.0, 0.0};
    return r;
  }
  const body::Vec3 p = s->positionInch();
  r.positionIn = {p.x(), p.y(), p.z()};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      r.orientation[static_cast<std::size_t>(row * 3 + col)] = s->R_X_S(row, col);
  }
  return r;
}

glove::SensorFrame SubjectGloveSource::read(Instant t) {
  glove::SensorFrame f;
  f.raw.fill(128);
  const auto s = subject_->glove(side_, t);
  if (!s) return f;
  // §5: record order is the ascending bits of the glove's hardware mask.
  const auto mask = glove::hardwareMaskFor(s->count);
  if (!mask) return f;
  std::array<glove::Sensor, glove::kMaskBits> order{};
  const std::size_t n = glove::recordOrder(*mask, s->count, order);
  for (std::size_t k = 0; k < n; ++k) f.raw[static_cast<std::size_t>(order[k])] = s->raw[k];
  return f;
}

eye::EyeReading SubjectEyeSource::readingAt(Instant t) {
  eye::EyeReading r;
  const auto s = subject_->eye(t);
  if (!s) {
    r.tracking = false;
    return r;
  }
  r.pupilH = s->pupilH;
  r.pupilV = s->pupilV;
  r.crH = s->crH;
  r.crV = s->crV;
  r.pupilDiameter = 40.0;  // not modelled; only sent when the layout has the channel
  r.tracking = s->tracking;
  return r;
}

Status builtinMotion(std::string_view name, motion::MotionScript* out) {
  const auto text = motion::builtinScriptText(name);
  if (!text) {
    return {Errc::InvalidArgument, "no built-in motion '" + std::string(name) +
                                       "' (built-in: " + motion::builtinScriptList() + ")"};
  }
  return motion::MotionScript::parse(*text, out);
}

}  // namespace director::rig
