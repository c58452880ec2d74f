// SPDX-License-Identifier: MIT
/// @file
/// @brief What the body model consumes from the device layer, and what the
///        forward model produces for the emulators: one plain type per
///        device, no codec or driver types.
///
/// These are the seam between the drivers (which decode bytes into them)
/// and the body model, and between the forward model (which fills them
/// from a posture) and the emulators (which encode them into bytes). They
/// carry device units in device frames, exactly what the device reports:
///
/// - a bird: position in the Flock *transmitter* frame (flock spec §5.5:
///   +X out of the screen toward the user, +Y to the user's left, +Z down),
///   in inches (the Flock's unit, §5.1) or centimetres, and the sensor's
///   orientation as the rotation R_X_S (sensor axes in transmitter
///   coordinates). The Flock's angles are R_X_S = Rz(az)·Ry(el)·Rx(roll)
///   (§5.2) and its MATRIX output is M = R_X_Sᵀ (§5.3).
/// - a glove: the 18 or 22 sensor bytes in the glove's record order
///   (cyberglove spec §5.1/§5.2), 1..255.
/// - the eye tracker: pupil and corneal-reflection offsets in eye-camera
///   pixels (eyetracker spec §2.3: the binary word / 10), with the
///   tracking flag (false for a loss-of-track record, all words zero).
///
/// Each carries the instant it was measured (SampleTiming::measured of the
/// driver sample, its first byte where the device gives none, or the
/// emulator's sample instant) and the instant its last byte reached the
/// host (SampleTiming::lastByte; the measured instant where there is no
/// line), for the latency of the records it goes into.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "core/body/geometry.hpp"
#include "core/time.hpp"

namespace director::body {

enum class Side : std::uint8_t { Left, Right };
inline constexpr std::size_t kSideCount = 2;

enum class LengthUnit : std::uint8_t { Inch, Centimetre };
inline constexpr double kCmPerInch = 2.54;

struct BirdSample {
  Vec3 position = Vec3::Zero();  ///< in the transmitter frame, in `unit`
  LengthUnit unit = LengthUnit::Inch;
  Mat3 R_X_S = Mat3::Identity();  ///< sensor axes in transmitter coordinates
  Instant measuredAt{};
  std::optional<Instant> arrivedAt;  ///< last byte at the host; nullopt: measuredAt

  [[nodiscard]] Vec3 positionCm() const {
    return unit == LengthUnit::Inch ? Vec3(position * kCmPerInch) : position;
  }
  [[nodiscard]] Vec3 positionInch() const {
    return unit == LengthUnit::Inch ? position : Vec3(position / kCmPerInch);
  }
  /// The Flock's azimuth, elevation, roll in degrees (flock spec §5.2).
  [[nodiscard]] Vec3 flockAnglesDeg() const;
  /// The Flock's MATRIX output M = R_X_Sᵀ, row i = sensor axis i (§5.3).
  [[nodiscard]] Mat3 flockMatrix() const { return R_X_S.transpose(); }

  /// From a POSITION/ANGLES record: position (in `unit`), az, el, roll (deg).
  [[nodiscard]] static BirdSample fromAngles(const Vec3& position, LengthUnit unit, double azDeg,
                                             double elDeg, double rollDeg, Instant measuredAt);
  /// From a MATRIX record: M as the Flock sends it (§5.3).
  [[nodiscard]] static BirdSample fromFlockMatrix(const Vec3& position, LengthUnit unit,
                                                  const Mat3& M, Instant measuredAt);
};

inline constexpr std::size_t kMaxGloveSensors = 22;

struct GloveSample {
  std::array<std::uint8_t, kMaxGloveSensors>
      raw{};                ///< glove record order; the first `count` are valid
  std::uint8_t count = 18;  ///< 18 or 22
  Instant measuredAt{};
  std::optional<Instant> arrivedAt;  ///< last byte at the host; nullopt: measuredAt
};

struct EyeSample {
  double pupilH = 0.0;  ///< pixels (the ISCAN word / 10)
  double pupilV = 0.0;
  double crH = 0.0;  ///< corneal reflection
  double crV = 0.0;
  bool tracking = true;  ///< false: loss of track (blink, lost pupil)
  Instant measuredAt{};
  std::optional<Instant> arrivedAt;  ///< last byte at the host; nullopt: measuredAt

  /// The pupil-minus-CR vector the calibration works in (eyetracker §5.1).
  [[nodiscard]] Vec2 pupilMinusCr() const { return {pupilH - crH, pupilV - crV}; }
};

}  // namespace director::body
