// SPDX-License-Identifier: MIT
/// @file
/// @brief The eye's elevation and azimuth from the tracker's pupil offset by
///        the nine-point calibration table and its eight triangular tiles
///        of linear interpolation (thesis C.4, after Koons & Thórisson;
///        the reconstruction in eyetracker spec §5).
///
/// The table holds, for each of nine targets on a 3×3 grid of known
/// eye-in-head directions (index j = 3·row + col, row 0 at the top), the
/// pupil-minus-CR offset the
/// tracker measured while the subject fixated it. The eight triangles fan
/// around the centre point 4 over the ring 0, 1, 2, 5, 8, 7, 6, 3 (spec
/// §5.4) and live in raw (h, v) space. Each tile's plane is an affine map
/// raw → (azimuth, elevation) through its three vertices; neighbouring
/// tiles agree along their shared spoke, so the map is continuous.
///
/// Outside the hull of the nine points (spec §5.7, a proposal there, our
/// choice here): the sample's direction from point 4 picks the sector
/// between two spokes and that tile's planes extrapolate linearly. How far
/// out the sample lies is measured by its barycentric weight on the centre
/// vertex, λ₄ (1 at the centre, 0 on the outer edge, negative beyond): a
/// sample with λ₄ < −offScaleMargin is off scale. The measure is affine
/// invariant, so the inverse map (angles → raw, for the forward model)
/// draws exactly the same boundary.
#pragma once

#include <array>
#include <string>

#include "core/body/geometry.hpp"
#include "core/status.hpp"

namespace director::body {

/// Ring order around the centre point (spec §5.4): tile k = (4, ring[k], ring[k+1]).
inline constexpr std::array<int, 8> kEyeRing = {0, 1, 2, 5, 8, 7, 6, 3};

struct EyeCalibration {
  /// (azimuth, elevation) of each target in degrees, eye-in-head. The
  /// default grid follows spec §5.2: column 0 at azimuth −α (the subject's
  /// right: Appendix B's azimuth is + to the left), row 0 at elevation +β.
  std::array<Vec2, 9> targetDeg{};
  /// The pupil-minus-CR offset (h, v) in pixels measured at each target.
  std::array<Vec2, 9> rawPx{};

  /// The 3×3 grid of ±azimuthDeg × ±elevationDeg.
  [[nodiscard]] static std::array<Vec2, 9> grid(double azimuthDeg, double elevationDeg);
  friend bool operator==(const EyeCalibration&, const EyeCalibration&) = default;
};

enum class EyeRegion : std::uint8_t {
  Inside,        ///< within the hull of the nine points: interpolated
  Extrapolated,  ///< outside, within the margin: extrapolated by the sector's tile
  OffScale,      ///< further out than the margin: not a usable sample
};

struct EyeAngles {
  double azimuthDeg = 0.0;
  double elevationDeg = 0.0;
  EyeRegion region = EyeRegion::Inside;
  int tile = 0;  ///< 0..7
};

/// The tiles built from a calibration table.
class EyeMap {
 public:
  /// Default margin: half a tile beyond the grid's edge.
  static constexpr double kDefaultOffScaleMargin = 0.5;
  /// Relative area below which a tile is degenerate: 2 % of the mean.
  static constexpr double kMinRelativeArea = 0.02;

  EyeMap() = default;

  /// Builds and checks the tiles. Fails (and names the points to re-take)
  /// if a tile is degenerate, if the tiles' orientations differ (the ring is
  /// not star-shaped around point 4), or if the ring winds more than once;
  /// the same checks apply to the targets.
  [[nodiscard]] static Status build(const EyeCalibration& calibration, EyeMap* out,
                                    double offScaleMargin = kDefaultOffScaleMargin);

  /// C.4: find the tile the sample falls under and evaluate its planes.
  [[nodiscard]] EyeAngles lookup(const Vec2& rawPx) const;
  /// The raw offset a tracker with this calibration reads at the given
  /// angles: the exact inverse of lookup (the forward model's direction).
  [[nodiscard]] Vec2 inverse(double azimuthDeg, double elevationDeg) const;

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] const EyeCalibration& calibration() const { return calibration_; }

 private:
  struct Tile {
    Eigen::Matrix<double, 2, 3> rawToAngle;  ///< [A | c]: angle = A · raw + c
    Eigen::Matrix<double, 2, 3> angleToRaw;
  };
  // The tile whose sector (between the spokes from point 4 to ring[k] and
  // ring[k+1]) contains p.
  // `orientation` is the sign of the tiles' areas over `points`.
  [[nodiscard]] static int sector(const std::array<Vec2, 9>& points, double orientation,
                                  const Vec2& p);
  // λ₄, the barycentric weight of the centre vertex of `tile` at p.
  [[nodiscard]] static double centreWeight(const std::array<Vec2, 9>& points, int tile,
                                           const Vec2& p);

  EyeCalibration calibration_{};
  std::array<Tile, 8> tiles_{};
  double orientation_ = 1.0;  ///< sign of the raw-space tile areas
  double targetOrientation_ = 1.0;
  double margin_ = kDefaultOffScaleMargin;
  bool valid_ = false;
};

}  // namespace director::body
