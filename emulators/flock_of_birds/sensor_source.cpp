// SPDX-License-Identifier: MIT
#include "emulators/flock_of_birds/sensor_source.hpp"

#include <cmath>
#include <numbers>

namespace director::fob::emu {
namespace {

struct RestPose {
  std::array<double, 3> positionIn;  // transmitter frame (+X toward the user, +Y left, +Z down)
  Angles angles;
};

// The transmitter sits in front of the user, between user and screen
// (§5.5), about table height; the user stands 30 in behind it. Heights are
// negative Z because +Z points down.
RestPose restPose(int fbbAddress) {
  switch ((fbbAddress - 1) % 4) {
    case 0:
      return {{22.0, 9.0, -2.0}, {10.0, 5.0, 80.0}};  // left glove cuff
    case 1:
      return {{22.0, -9.0, -2.0}, {-10.0, 5.0, -80.0}};  // right glove cuff
    case 2:
      return {{32.0, 0.0, -22.0}, {180.0, 0.0, 0.0}};  // base of the neck
    default:
      return {{30.0, 0.0, -32.0}, {180.0, -5.0, 0.0}};  // head (eye-tracker band)
  }
}

}  // namespace

BirdReading PlaceholderSwaySource::read(int fbbAddress, Instant t) {
  const RestPose rest = restPose(fbbAddress <= 0 ? 1 : fbbAddress);
  const double s = toSeconds(t);
  const double phase = 0.7 * fbbAddress;
  constexpr double kTwoPi = 2 * std::numbers::pi;
  const double breathe = std::sin(kTwoPi * 0.25 * s + phase);  // 15 breaths a minute
  const double sway = std::sin(kTwoPi * 0.2 * s + 2 * phase);
  BirdReading r;
  r.positionIn = {rest.positionIn[0] + 0.5 * breathe, rest.positionIn[1] + 1.0 * sway,
                  rest.positionIn[2] - 0.4 * breathe};
  r.orientation = rotationFromAngles({rest.angles.azimuthDeg + 3.0 * sway,
                                      rest.angles.elevationDeg + 2.0 * breathe,
                                      rest.angles.rollDeg + 1.5 * sway});
  return r;
}

}  // namespace director::fob::emu
