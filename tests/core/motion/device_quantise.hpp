// SPDX-License-Identifier: MIT
// What the devices' wire formats do to a reading, for the round-trip tests.
//
// NOTE for the integrator: the Flock of Birds and eye-tracker codecs are
// written in parallel with this issue and were not on main when these tests
// were written, so the quantisation rules are restated here from the specs.
// When drivers/flock_of_birds and drivers/eyetracker land, replace these
// helpers with an encode → decode through the real codecs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/body/inputs.hpp"

namespace director::motion::testing {

// flock spec §4.1: a 16-bit two's-complement word of which only bits 15..2
// are transmitted; the host decodes it with the low two bits cleared.
inline double flockWord(double scaled) {
  const long rounded = std::clamp(std::lround(scaled), -32768L, 32767L);
  const auto bits = static_cast<std::uint16_t>(static_cast<std::int16_t>(rounded));
  return static_cast<double>(static_cast<std::int16_t>(static_cast<std::uint16_t>(bits & 0xFFFC)));
}
// §5.1 position: inches = word · FS / 32768.
inline double flockPosition(double inch, double fullScale) {
  return flockWord(inch * 32768.0 / fullScale) * fullScale / 32768.0;
}
// §5.2 angles: deg = word · 180 / 32768.
inline double flockAngle(double deg) {
  return flockWord(deg * 32768.0 / 180.0) * 180.0 / 32768.0;
}
// §5.3 matrix elements: value = word / 32768 (+1.0 saturates to 0x7FFF).
inline double flockElement(double v) {
  return flockWord(v * 32768.0) / 32768.0;
}

enum class FlockFormat { PositionAngles, PositionMatrix };

// A bird sample as the host would decode it from a record of `format`.
inline body::BirdSample throughFlock(const body::BirdSample& s, FlockFormat format,
                                     double fullScale) {
  body::Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = flockPosition(s.positionInch()[i], fullScale);
  if (format == FlockFormat::PositionAngles) {
    const body::Vec3 a = s.flockAnglesDeg();
    return body::BirdSample::fromAngles(p, body::LengthUnit::Inch, flockAngle(a[0]),
                                        flockAngle(a[1]), flockAngle(a[2]), s.measuredAt);
  }
  body::Mat3 M = s.flockMatrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = flockElement(M(r, c));
  }
  return body::BirdSample::fromFlockMatrix(p, body::LengthUnit::Inch, M, s.measuredAt);
}

// eyetracker spec §4: each channel is sent as round(value · 10), 0..0x43FF.
inline double iscanWord(double px) {
  return std::clamp(std::round(px * 10.0), 0.0, 17407.0) / 10.0;
}
inline body::EyeSample throughIscan(const body::EyeSample& s) {
  body::EyeSample q = s;
  q.pupilH = iscanWord(s.pupilH);
  q.pupilV = iscanWord(s.pupilV);
  q.crH = iscanWord(s.crH);
  q.crV = iscanWord(s.crV);
  // A record of all zeros means loss of track (§2.6).
  if (!s.tracking) q = body::EyeSample{0, 0, 0, 0, false, s.measuredAt};
  return q;
}

}  // namespace director::motion::testing
