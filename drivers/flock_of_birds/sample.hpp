// SPDX-License-Identifier: MIT
/// @file
/// @brief One bird's record as the driver hands it on: typed, scaled,
///        timestamped.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "core/timing.hpp"
#include "drivers/flock_of_birds/codec.hpp"

namespace director::fob {

/// One record from one bird, in the bird's own transmitter frame (§5.5:
/// +X out of the screen, +Y left, +Z down). Converting to the thesis's
/// room frame (X toward the screen, Y left, Z up) is the body model's job.
struct Sample {
  int address = 0;             ///< FBB address (0: standalone)
  int sensorIndex = 0;         ///< 0-based among the session's birds, ascending address
  std::uint64_t sequence = 0;  ///< per bird, from 0
  Format format = Format::PositionAngles;

  std::optional<std::array<double, 3>> positionIn;  ///< inches
  std::optional<std::array<double, 3>> positionCm;  ///< the same in centimetres
  std::optional<Angles> angles;                     ///< azimuth, elevation, roll (§5.2)
  std::optional<Matrix3> matrix;                    ///< M as sent (§5.3)
  std::optional<Quaternion> quaternion;             ///< as sent (§5.4)
  QuaternionConvention convention = QuaternionConvention::MatrixQuaternion;

  std::optional<std::uint8_t> button;  ///< §4.3: 0x00, 0x10, 0x30, 0x70
  std::optional<std::uint8_t> metal;   ///< 0..127

  RecordWords words;  ///< the raw words, for logs and bit-exact checks
  SampleTiming timing;

  /// R_T_S (sensor axes in transmitter axes) from whichever orientation
  /// the format carries; the quaternion is read under `convention`.
  /// nullopt for POSITION records.
  [[nodiscard]] std::optional<Matrix3> rotation() const;
};

/// Builds a sample from a decoded record.
[[nodiscard]] Sample makeSample(const DecodedRecord& record, double positionFullScaleIn,
                                QuaternionConvention convention);

}  // namespace director::fob
