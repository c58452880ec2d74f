// SPDX-License-Identifier: MIT
/// @file
/// @brief A subject's calibration: body dimensions, each bird's mounting,
///        each glove's per-sensor offset and gain (Equation C1), the eye
///        tracker's nine-point table (C.4); saved as readable YAML text.
///
/// The same record describes a real subject (as measured by the procedures
/// in calibration_procedures.hpp) and the emulated one (the forward model
/// runs it backwards: glove raw values through the inverse of C1, eye
/// offsets through the inverse tiles). A calibration run against the
/// emulator therefore has a ground truth to be compared with.
///
/// File I/O belongs to the caller: formatCalibration returns the text,
/// parseCalibration reads it (docs/body-model.md § Calibration file).
#pragma once

#include <array>
#include <string>

#include "core/body/dimensions.hpp"
#include "core/body/eye.hpp"
#include "core/body/glove.hpp"
#include "core/body/rig.hpp"

namespace director::body {

struct SubjectCalibration {
  std::string subject = "default";
  BodyDimensions body = BodyDimensions::fromStature(175.0);
  std::array<Mount, kSiteCount> mounts{};             ///< by Site
  std::array<GloveCalibration, kSideCount> gloves{};  ///< by Side
  EyeCalibration eye{};

  [[nodiscard]] const Mount& mount(Site s) const { return mounts[static_cast<std::size_t>(s)]; }
  Mount& mount(Site s) { return mounts[static_cast<std::size_t>(s)]; }
  [[nodiscard]] const GloveCalibration& glove(Side s) const {
    return gloves[static_cast<std::size_t>(s)];
  }
  GloveCalibration& glove(Side s) { return gloves[static_cast<std::size_t>(s)]; }

  /// An average subject of the given stature on this rig: the rig's nominal
  /// mountings, nominalGlove for each glove and nominalEye.
  [[nodiscard]] static SubjectCalibration nominal(const Rig& rig, double statureCm = 175.0);
};

/// A plausible uncalibrated glove: every sensor spans about 45..205 counts
/// over its joint's range, a third of them reading downwards (negative
/// gain), varying from sensor to sensor so that a mix-up shows.
[[nodiscard]] GloveCalibration nominalGlove(Side side, int sensors);
/// The default nine-point grid (azimuth ±20°, elevation ±15°) with the
/// offsets of a typical pupil–CR tracker: about 75 px per radian,
/// image v pointing down, a little cross-talk.
[[nodiscard]] EyeCalibration nominalEye();
inline constexpr double kDefaultEyeGridAzimuthDeg = 20.0;
inline constexpr double kDefaultEyeGridElevationDeg = 15.0;

/// The calibration as YAML text (lossless: numbers in shortest round-trip form).
[[nodiscard]] std::string formatCalibration(const SubjectCalibration& calibration);
/// Reads calibration text. Fields the text leaves out keep `base`'s values
/// (so a hand-written file may give only a stature); errors name the line
/// and field.
[[nodiscard]] Status parseCalibration(std::string_view text, const SubjectCalibration& base,
                                      SubjectCalibration* out);

}  // namespace director::body
