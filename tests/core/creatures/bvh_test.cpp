// SPDX-License-Identifier: MIT
/// @file
/// @brief The BVH export read by a strict BVH reader of our own: the hierarchy is the graphical
///        body's (names, parents, offsets, end sites), every joint has its channel count (root 6,
///        the rest 3), the frame count and frame time are as stated, every frame line has exactly
///        the channels, and the channels put the figure in the recorded posture.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/creatures/bvh.hpp"
#include "core/creatures/gbody.hpp"

namespace director::creatures {
namespace {

using body::Dof;

// --- A strict BVH reader: any deviation from the grammar throws. ---------

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  std::optional<Eigen::Vector3d> endSite;
};

struct Bvh {
  std::vector<BvhJoint> joints;  ///< in file order
  std::size_t frames = 0;
  double frameTime = 0;
  std::vector<std::vector<double>> motion;
  [[nodiscard]] std::size_t channelCount() const {
    std::size_t n = 0;
    for (const auto& j : joints) n += j.channels.size();
    return n;
  }
  [[nodiscard]] int find(const std::string& name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

class StrictBvhReader {
 public:
  explicit StrictBvhReader(const std::string& text) : in_(text) {}

  Bvh read() {
    expect("HIERARCHY");
    expect("ROOT");
    joint(-1);
    expect("MOTION");
    expect("Frames:");
    const double frames = number();
    if (frames < 1 || frames != std::floor(frames)) fail("Frames: not a positive integer");
    bvh_.frames = static_cast<std::size_t>(frames);
    expect("Frame");
    expect("Time:");
    bvh_.frameTime = number();
    if (!(bvh_.frameTime > 0)) fail("Frame Time: not positive");
    std::string line;
    std::getline(in_, line);  // the rest of the Frame Time line
    if (!blank(line)) fail("junk after Frame Time");
    const std::size_t channels = bvh_.channelCount();
    while (std::getline(in_, line)) {
      if (blank(line)) continue;
      std::istringstream values(line);
      std::vector<double> row;
      std::string token;
      while (values >> token) row.push_back(toNumber(token));
      if (row.size() != channels)
        fail("frame " + std::to_string(bvh_.motion.size()) + " has " + std::to_string(row.size()) +
             " values, the hierarchy " + std::to_string(channels) + " channels");
      bvh_.motion.push_back(std::move(row));
    }
    if (bvh_.motion.size() != bvh_.frames)
      fail("Frames: says " + std::to_string(bvh_.frames) + ", the file has " +
           std::to_string(bvh_.motion.size()));
    return bvh_;
  }

 private:
  [[noreturn]] static void fail(const std::string& why) { throw std::runtime_error(why); }
  static bool blank(const std::string& s) {
    return s.find_first_not_of(" \t\r") == std::string::npos;
  }
  static double toNumber(const std::string& t) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      fail("not a number: '" + t + "'");
    }
    if (used != t.size() || !std::isfinite(v)) fail("not a number: '" + t + "'");
    return v;
  }
  std::string token() {
    std::string t;
    if (!(in_ >> t)) fail("unexpected end of file");
    return t;
  }
  void expect(const std::string& want) {
    const std::string got = token();
    if (got != want) fail("expected '" + want + "', found '" + got + "'");
  }
  double number() { return toNumber(token()); }
  Eigen::Vector3d vector3() {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = number();
    return v;
  }

  void joint(int parent) {
    BvhJoint j;
    j.name = token();
    j.parent = parent;
    if (bvh_.find(j.name) >= 0) fail("joint '" + j.name + "' twice");
    expect("{");
    expect("OFFSET");
    j.offset = vector3();
    expect("CHANNELS");
    const double n = number();
    static const std::vector<std::string> kNames = {"Xposition", "Yposition", "Zposition",
                                                    "Xrotation", "Yrotation", "Zrotation"};
    if (n != std::floor(n) || n < 0 || n > 6) fail("bad channel count");
    for (int i = 0; i < static_cast<int>(n); ++i) {
      const std::string c = token();
      if (std::find(kNames.begin(), kNames.end(), c) == kNames.end())
        fail("unknown channel '" + c + "'");
      if (std::find(j.channels.begin(), j.channels.end(), c) != j.channels.end())
        fail("channel '" + c + "' twice in " + j.name);
      j.channels.push_back(c);
    }
    const int self = static_cast<int>(bvh_.joints.size());
    bvh_.joints.push_back(j);
    bool children = false;
    for (;;) {
      const std::string t = token();
      if (t == "}") break;
      if (t == "JOINT") {
        if (bvh_.joints[static_cast<std::size_t>(self)].endSite) fail("JOINT after End Site");
        children = true;
        joint(self);
      } else if (t == "End") {
        expect("Site");
        if (children || bvh_.joints[static_cast<std::size_t>(self)].endSite)
          fail("End Site in a joint with children or twice");
        expect("{");
        expect("OFFSET");
        bvh_.joints[static_cast<std::size_t>(self)].endSite = vector3();
        expect("}");
      } else {
        fail("unexpected '" + t + "' in " + j.name);
      }
    }
    if (!children && !bvh_.joints[static_cast<std::size_t>(self)].endSite)
      fail(j.name + " has neither children nor an End Site");
  }

  std::istringstream in_;
  Bvh bvh_;
};

Eigen::Matrix3d rotation(const std::string& channel, double deg) {
  const Axis a = channel[0] == 'X' ? Axis::X : channel[0] == 'Y' ? Axis::Y : Axis::Z;
  return rotationAbout(a, deg);
}

// A joint's rotation from its rotation channels, applied in their order.
Eigen::Matrix3d jointRotation(const Bvh& bvh, std::size_t joint, const std::vector<double>& row) {
  std::size_t c = 0;
  for (std::size_t i = 0; i < joint; ++i) c += bvh.joints[i].channels.size();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (const std::string& ch : bvh.joints[joint].channels) {
    if (ch.find("rotation") != std::string::npos) r = r * rotation(ch, row[c]);
    ++c;
  }
  return r;
}

body::BodyFrame frameAt(double seconds, double phase) {
  body::BodyFrame f;
  f.updatedAt = Instant{fromSeconds(seconds)};
  f.angle(Dof::LeftShoulderElevation) = 40 + 20 * std::sin(phase);
  f.angle(Dof::LeftShoulderAbduction) = 30;
  f.angle(Dof::LeftShoulderTwist) = 15;
  f.angle(Dof::LeftElbowFlex) = 60 + 10 * std::cos(phase);
  f.angle(Dof::RightShoulderElevation) = 70;
  f.angle(Dof::RightShoulderAbduction) = 200 + 80 * std::sin(phase);  // crosses 270 → −90
  f.angle(Dof::RightWristPitch) = -20;
  f.angle(Dof::LeftThumbMcp) = 35;
  f.angle(Dof::NeckTwist) = 10 * std::sin(phase);
  f.angle(Dof::EyeAzimuth) = 8;
  f.torsoEulerDeg = {2, -3, 12};
  f.position(body::Point::TorsoCenter) = {10 + seconds, 0, 100};
  return f;
}

TEST(Bvh, AStrictReaderFindsTheGraphicalBodyAndEveryFrame) {
  std::vector<body::BodyFrame> frames;
  for (int i = 0; i <= 50; ++i) frames.push_back(frameAt(i * 0.02, i * 0.2));
  const BvhText out = formatBvh(frames, 0.01);  // resampled to 101 frames
  Bvh bvh;
  ASSERT_NO_THROW(bvh = StrictBvhReader(out.text).read()) << out.text.substr(0, 2000);
  EXPECT_EQ(bvh.frames, 101u);
  EXPECT_EQ(out.frames, 101u);
  EXPECT_DOUBLE_EQ(bvh.frameTime, 0.01);

  // The hierarchy is the graphical body's: names, parents, offsets, leaves' bones.
  const GBody g;
  const auto& segments = g.hierarchy().segments();
  ASSERT_EQ(bvh.joints.size(), segments.size());
  for (const JointSegment& s : segments) {
    const int j = bvh.find(s.name);
    ASSERT_GE(j, 0) << s.name;
    const BvhJoint& b = bvh.joints[static_cast<std::size_t>(j)];
    if (s.parent < 0) {
      EXPECT_EQ(b.parent, -1);
      EXPECT_EQ(b.channels.size(), 6u);
      EXPECT_EQ(b.channels[0], "Xposition");
    } else {
      ASSERT_GE(b.parent, 0) << s.name;
      EXPECT_EQ(bvh.joints[static_cast<std::size_t>(b.parent)].name,
                segments[static_cast<std::size_t>(s.parent)].name);
      EXPECT_EQ(b.channels.size(), 3u) << s.name;
      EXPECT_LT((b.offset - s.jointOffsetCm).norm(), 1e-9) << s.name;
    }
    if (b.endSite) {
      EXPECT_LT((*b.endSite - s.boneCm).norm(), 1e-9) << s.name;
    }
  }
  EXPECT_EQ(bvh.channelCount(), out.channels);
  EXPECT_EQ(out.channels, 6 + 3 * (segments.size() - 1));

  // Every frame's channels rebuild the joint rotations the Body Control
  // System gives the figure for the body frame in effect at that instant.
  GBody figure;
  BodyControl control;
  double worst = 0;
  for (std::size_t i = 0; i < bvh.frames; ++i) {
    control.map(frames[i / 2], figure);  // frames every 20 ms, BVH every 10 ms
    for (std::size_t s = 1; s < segments.size(); ++s) {
      const int j = bvh.find(segments[s].name);
      const Eigen::Matrix3d want = figure.hierarchy().jointRotation(static_cast<int>(s));
      const Eigen::Matrix3d got = jointRotation(bvh, static_cast<std::size_t>(j), bvh.motion[i]);
      worst = std::max(worst, (got - want).norm());
    }
    const Eigen::Isometry3d root = figure.hierarchy().worldTransforms()[0];
    const Eigen::Vector3d p(bvh.motion[i][0], bvh.motion[i][1], bvh.motion[i][2]);
    EXPECT_LT((p - root.translation()).norm(), 1e-3) << i;
    EXPECT_LT((jointRotation(bvh, 0, bvh.motion[i]) - root.linear()).norm(), 1e-3) << i;
  }
  EXPECT_LT(worst, 1e-3);  // 4-decimal degrees

  // Unwrapped: no channel jumps a quarter turn between frames.
  for (std::size_t i = 1; i < bvh.frames; ++i) {
    for (std::size_t c = 3; c < out.channels; ++c)
      ASSERT_LT(std::abs(bvh.motion[i][c] - bvh.motion[i - 1][c]), 90.0) << i << " " << c;
  }
}

TEST(Bvh, TheStrictReaderRejectsAMiscountedFile) {
  std::vector<body::BodyFrame> frames{frameAt(0, 0), frameAt(0.01, 0.1)};
  std::string text = formatBvh(frames, 0.01).text;
  const std::string lie = "Frames: 3";
  text.replace(text.find("Frames: 2"), 9, lie);
  EXPECT_THROW(StrictBvhReader(text).read(), std::runtime_error);
}

}  // namespace
}  // namespace director::creatures
