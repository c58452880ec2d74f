// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bvh.hpp: body frames as Biovision Hierarchy motion on the graphical body.
#include "core/creatures/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/creatures/gbody.hpp"

namespace director::creatures {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// R = Rz(z)·Rx(x)·Ry(y), degrees (BVH "Zrotation Xrotation Yrotation").
Eigen::Vector3d zxyEuler(const Eigen::Matrix3d& r) {
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  const double y = std::atan2(-r(2, 0), r(2, 2));
  const double z = std::atan2(-r(0, 1), r(1, 1));
  return Eigen::Vector3d(z, x, y) * kDegPerRad;
}

void appendNumber(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  out += buf;
}

void appendVector(std::string& out, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    appendNumber(out, v[k]);
  }
}

// The hierarchy, depth first from `index`.
void appendJoint(std::string& out, const Hierarchy& h, const std::vector<std::vector<int>>& children,
                 int index, int depth) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const JointSegment& s = h.segment(index);
  out += pad + (s.parent < 0 ? "ROOT " : "JOINT ") + s.name + "\n" + pad + "{\n";
  out += pad + "  OFFSET";
  const Eigen::Vector3d offset =
      s.parent < 0 ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : s.jointOffsetCm;
  appendVector(out, offset);
  out += "\n" + pad + "  CHANNELS " +
         (s.parent < 0 ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                       : "3 Zrotation Xrotation Yrotation\n");
  const auto& kids = children[static_cast<std::size_t>(index)];
  for (int child : kids) appendJoint(out, h, children, child, depth + 1);
  if (kids.empty()) {
    out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET";
    appendVector(out, s.boneCm);
    out += "\n" + pad + "  }\n";
  }
  out += pad + "}\n";
}

// A frame with every value a figure can take: NaN angles 0, a NaN torso
// position the last known one.
body::BodyFrame usable(const body::BodyFrame& f, Eigen::Vector3d& lastTorso) {
  body::BodyFrame u = f;
  for (double& a : u.angleDeg)
    if (!std::isfinite(a)) a = 0.0;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(u.torsoEulerDeg[k])) u.torsoEulerDeg[k] = 0.0;
  Eigen::Vector3d& torso = u.position(body::Point::TorsoCenter);
  if (torso.allFinite()) {
    lastTorso = torso;
  } else {
    torso = lastTorso;
  }
  return u;
}

}  // namespace

double medianFrameInterval(std::span<const body::BodyFrame> frames) {
  if (frames.size() < 2) return 0.01;
  std::vector<double> d;
  d.reserve(frames.size() - 1);
  for (std::size_t i = 1; i < frames.size(); ++i)
    d.push_back(toSeconds(frames[i].updatedAt - frames[i - 1].updatedAt));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double m = d[d.size() / 2];
  return m > 0 ? m : 0.01;
}

BvhText formatBvh(std::span<const body::BodyFrame> frames, double frameSeconds) {
  GBody figure;
  BodyControl control;
  const Hierarchy& h = figure.hierarchy();
  const auto& segments = h.segments();
  std::vector<std::vector<int>> children(segments.size());
  int root = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].parent < 0) {
      root = static_cast<int>(i);
    } else {
      children[static_cast<std::size_t>(segments[i].parent)].push_back(static_cast<int>(i));
    }
  }
  BvhText out;
  out.text = "HIERARCHY\n";
  appendJoint(out.text, h, children, root, 0);
  // Channel order in a frame line: the joints in the hierarchy's order.
  std::vector<int> order;
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const auto& kids = children[static_cast<std::size_t>(j)];
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  out.channels = 6 + 3 * (order.size() - 1);

  const Instant t0 = frames.front().updatedAt;
  const double length = toSeconds(frames.back().updatedAt - t0);
  out.frames = static_cast<std::size_t>(std::floor(length / frameSeconds + 1e-9)) + 1;
  out.text += "MOTION\nFrames: " + std::to_string(out.frames) + "\nFrame Time: ";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f\n", frameSeconds);
  out.text += buf;

  std::vector<double> previous(out.channels, 0.0);
  Eigen::Vector3d lastTorso = Eigen::Vector3d::Zero();
  std::size_t next = 0;  // the first body frame after the sample's instant
  std::vector<double> line(out.channels);
  for (std::size_t i = 0; i < out.frames; ++i) {
    const Instant at = t0 + fromSeconds(static_cast<double>(i) * frameSeconds);
    while (next < frames.size() && frames[next].updatedAt <= at) ++next;
    const body::BodyFrame f = usable(frames[std::max<std::size_t>(next, 1) - 1], lastTorso);
    control.map(f, figure);
    const auto world = h.worldTransforms();
    std::size_t c = 0;
    for (int j : order) {
      if (j == root) {
        const Eigen::Vector3d p = world[static_cast<std::size_t>(j)].translation();
        for (int k = 0; k < 3; ++k) line[c++] = p[k];
      }
      Eigen::Matrix3d r = h.jointRotation(j);
      if (j == root) r = world[static_cast<std::size_t>(j)].linear();
      const Eigen::Vector3d e = zxyEuler(r);
      for (int k = 0; k < 3; ++k) {
        double v = e[k];
        if (i > 0) v = previous[c] + std::remainder(v - previous[c], 360.0);
        line[c++] = v;
      }
    }
    for (std::size_t k = 0; k < line.size(); ++k) {
      if (k > 0) out.text += ' ';
      appendNumber(out.text, line[k]);
      previous[k] = line[k];
    }
    out.text += '\n';
  }
  return out;
}

}  // namespace director::creatures
