// SPDX-License-Identifier: MIT
/// @file
/// @brief The minimum and maximum of every value the model serves: the
///        "calibration values" the server sends a client at the start of a
///        session (3.2.3), and the angular ranges the glove calibration maps
///        each sensor onto (C.1).
///
/// Sources (docs/body-model.md § Joint ranges has the table):
/// - thesis 3.2.3: elbow flex 0..138, elbow twist −65..107 (Houy 1983);
///   Appendix B: finger joints 0..90, abductions 0..30.
/// - AAOS, *Joint Motion: Method of Measuring and Recording* (1965), mean
///   adult values as tabulated in C. C. Norkin & D. J. White, *Measurement
///   of Joint Motion: A Guide to Goniometry*, F. A. Davis, Table A.1:
///   shoulder flexion 180, extension 60, abduction 180, medial rotation 70,
///   lateral rotation 90, horizontal adduction 135 (from 90° abduction);
///   wrist flexion 80, extension 70, radial deviation 20, ulnar 30;
///   cervical flexion 45, extension 45, lateral bending 45, rotation 60;
///   thoracolumbar flexion 80, extension 25, lateral bending 35.
/// - eye: S. M. LaValle, *Virtual Reality*, Cambridge University Press,
///   §5.3 (Fig. 5.21): yaw ±35°, pitch 20° up and 25° down — the range of
///   ordinary eye movements, not the larger extreme ductions.
#pragma once

#include "core/body/dimensions.hpp"
#include "core/body/layout.hpp"

namespace director::body {

struct Range {
  double min = 0.0;
  double max = 0.0;
  [[nodiscard]] bool contains(double v, double slack = 0.0) const {
    return v >= min - slack && v <= max + slack;
  }
  [[nodiscard]] double span() const { return max - min; }
  friend bool operator==(const Range&, const Range&) = default;
};

/// The range of a joint angle, degrees, in the sign convention of Appendix B.
[[nodiscard]] Range dofRange(Dof dof);
/// Torso roll, pitch, yaw (index 0..2). Yaw is the full circle: a standing
/// subject can turn around.
[[nodiscard]] Range torsoEulerRange(std::size_t index);

/// The box a point can reach, per world axis, for a subject of these
/// dimensions standing with the torso centre at `standingCm` (segment
/// lengths from the nearest fixed joint; the torso itself may lean by its
/// roll/pitch range and the subject step 50 cm).
struct PositionRange {
  Vec3 minCm = Vec3::Zero();
  Vec3 maxCm = Vec3::Zero();
};
[[nodiscard]] PositionRange pointRange(Point point, const BodyDimensions& dims,
                                       const Vec3& standingCm);

/// The range of any Appendix B field: angles from dofRange/torsoEulerRange,
/// positions from pointRange, unit-vector components −1..1.
[[nodiscard]] Range fieldRange(const Field& field, const BodyDimensions& dims,
                               const Vec3& standingCm);

}  // namespace director::body
