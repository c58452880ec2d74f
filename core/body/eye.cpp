// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements eye.hpp: The eye's elevation and azimuth from the tracker's pupil offset by
///        the nine-point calibration table and its eight triangular tiles of linear interpolation
///        (thesis C.4, after Koons & Thórisson.
#include "core/body/eye.hpp"

#include "core/body/text.hpp"

#include <cmath>

#include <Eigen/LU>

namespace director::body {
namespace {

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

int ringAt(int k) {
  return kEyeRing[static_cast<std::size_t>(((k % 8) + 8) % 8)];
}

// [A | c] with q = A·p + c through three point pairs.
Eigen::Matrix<double, 2, 3> affineThrough(const std::array<Vec2, 3>& p,
                                          const std::array<Vec2, 3>& q) {
  Mat3 P;
  P << p[0].x(), p[1].x(), p[2].x(), p[0].y(), p[1].y(), p[2].y(), 1, 1, 1;
  Eigen::Matrix<double, 2, 3> Q;
  Q << q[0].x(), q[1].x(), q[2].x(), q[0].y(), q[1].y(), q[2].y();
  return Q * P.inverse();
}

std::array<Vec2, 3> tileVertices(const std::array<Vec2, 9>& points, int k) {
  return {points[4], points[static_cast<std::size_t>(ringAt(k))],
          points[static_cast<std::size_t>(ringAt(k + 1))]};
}

// Checks that the eight tiles over `points` have one orientation, enough
// area and wind once around point 4; returns the orientation (±1).
Status checkTiles(const std::array<Vec2, 9>& points, const char* what, const char* unit,
                  double* orientation) {
  std::array<double, 8> area{};
  double meanAbs = 0.0;
  double winding = 0.0;
  for (int k = 0; k < 8; ++k) {
    const auto v = tileVertices(points, k);
    const Vec2 a = v[1] - v[0];
    const Vec2 b = v[2] - v[0];
    area[static_cast<std::size_t>(k)] = cross2(a, b) / 2.0;
    meanAbs += std::abs(area[static_cast<std::size_t>(k)]) / 8.0;
    winding += std::atan2(cross2(a, b), a.dot(b));
  }
  if (!(meanAbs > 0.0)) {
    return {Errc::InvalidArgument, text::printf("eye calibration: the nine %s coincide", what)};
  }
  for (int k = 0; k < 8; ++k) {
    const double ak = area[static_cast<std::size_t>(k)];
    if (std::abs(ak) < EyeMap::kMinRelativeArea * meanAbs) {
      return {
          Errc::InvalidArgument,
          text::printf("eye calibration: tile %d (points 4, %d, %d) of the %s has almost no area "
                       "(%.3g %s against a mean of %.3g): re-take point %d or %d",
                       k, ringAt(k), ringAt(k + 1), what, std::abs(ak), unit, meanAbs, ringAt(k),
                       ringAt(k + 1))};
    }
  }
  const double sign = area[0] > 0 ? 1.0 : -1.0;
  for (int k = 1; k < 8; ++k) {
    if (area[static_cast<std::size_t>(k)] * sign < 0) {
      return {Errc::InvalidArgument,
              text::printf(
                  "eye calibration: the %s are not arranged around point 4 (tile %d, points 4, %d, "
                  "%d, is folded over): re-take points %d and %d",
                  what, k, ringAt(k), ringAt(k + 1), ringAt(k), ringAt(k + 1))};
    }
  }
  if (std::abs(std::abs(winding) - 2.0 * kPi) > 1e-6) {
    return {Errc::InvalidArgument,
            text::printf(
                "eye calibration: the ring of %s winds %.2f times around point 4 instead of once",
                what, std::abs(winding) / (2.0 * kPi))};
  }
  *orientation = sign;
  return Status::ok();
}

}  // namespace

std::array<Vec2, 9> EyeCalibration::grid(double az, double el) {
  std::array<Vec2, 9> g{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      g[static_cast<std::size_t>(3 * row + col)] = Vec2((col - 1) * az, (1 - row) * el);
    }
  }
  return g;
}

Status EyeMap::build(const EyeCalibration& cal, EyeMap* out, double offScaleMargin) {
  EyeMap map;
  map.calibration_ = cal;
  map.margin_ = offScaleMargin;
  if (Status s = checkTiles(cal.rawPx, "measured points", "px²", &map.orientation_); !s) return s;
  if (Status s = checkTiles(cal.targetDeg, "targets", "deg²", &map.targetOrientation_); !s)
    return s;
  for (int k = 0; k < 8; ++k) {
    const auto raw = tileVertices(cal.rawPx, k);
    const auto ang = tileVertices(cal.targetDeg, k);
    map.tiles_[static_cast<std::size_t>(k)].rawToAngle = affineThrough(raw, ang);
    map.tiles_[static_cast<std::size_t>(k)].angleToRaw = affineThrough(ang, raw);
  }
  map.valid_ = true;
  *out = std::move(map);
  return Status::ok();
}

int EyeMap::sector(const std::array<Vec2, 9>& points, double o, const Vec2& p) {
  const Vec2 d = p - points[4];
  int best = 0;
  double bestScore = -1e300;
  for (int k = 0; k < 8; ++k) {
    const auto v = tileVertices(points, k);
    const Vec2 s0 = v[1] - v[0];
    const Vec2 s1 = v[2] - v[0];
    // How far inside the wedge d is: the smaller of its (normalised)
    // signed distances from the two spokes.
    const double c0 = o * cross2(s0, d) / s0.norm();
    const double c1 = o * cross2(d, s1) / s1.norm();
    const double score = std::min(c0, c1);
    if (score >= 0) return k;
    if (score > bestScore) {
      bestScore = score;
      best = k;
    }
  }
  return best;  // on a spoke, within rounding
}

double EyeMap::centreWeight(const std::array<Vec2, 9>& points, int tile, const Vec2& p) {
  const auto v = tileVertices(points, tile);
  Eigen::Matrix2d M;
  M << v[1].x() - v[0].x(), v[2].x() - v[0].x(), v[1].y() - v[0].y(), v[2].y() - v[0].y();
  const Eigen::Vector2d w = M.inverse() * (p - v[0]);
  return 1.0 - w.x() - w.y();
}

EyeAngles EyeMap::lookup(const Vec2& raw) const {
  EyeAngles out;
  if (!valid_) {
    out.region = EyeRegion::OffScale;
    return out;
  }
  const int k = sector(calibration_.rawPx, orientation_, raw);
  const Eigen::Vector2d angle =
      tiles_[static_cast<std::size_t>(k)].rawToAngle * Eigen::Vector3d(raw.x(), raw.y(), 1.0);
  out.azimuthDeg = angle.x();
  out.elevationDeg = angle.y();
  out.tile = k;
  const double lambda = centreWeight(calibration_.rawPx, k, raw);
  out.region = lambda >= -1e-9      ? EyeRegion::Inside
               : lambda >= -margin_ ? EyeRegion::Extrapolated
                                    : EyeRegion::OffScale;
  return out;
}

Vec2 EyeMap::inverse(double az, double el) const {
  if (!valid_) return Vec2::Zero();
  const Vec2 angle(az, el);
  const int k = sector(calibration_.targetDeg, targetOrientation_, angle);
  return tiles_[static_cast<std::size_t>(k)].angleToRaw * Eigen::Vector3d(az, el, 1.0);
}

}  // namespace director::body
