// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements rig.hpp: The rig as data.
#include "core/body/rig.hpp"

#include <array>

#include "core/body/text.hpp"
#include "core/body/yaml_read.hpp"

namespace director::body {
namespace {

constexpr std::array<std::string_view, kSiteCount> kSiteNames = {"left.cuff", "right.cuff",
                                                                 "neck.base", "head.band"};
constexpr std::array<std::string_view, 6> kHemisphereNames = {"forward", "aft",  "upper",
                                                              "lower",   "left", "right"};

bool readMount(yaml::Reader& r, const YAML::Node& node, const std::string& field, Mount* mount) {
  if (!r.optVec3(node, "offset_cm", field, &mount->offsetCm)) return false;
  Vec3 rotation = toZyxDeg(mount->R_Seg_S);
  if (!r.optVec3(node, "rotation_deg", field, &rotation)) return false;
  mount->R_Seg_S = fromZyxDeg(rotation[0], rotation[1], rotation[2]);
  return true;
}

}  // namespace

std::string_view siteName(Site site) {
  return kSiteNames[index(site)];
}

std::optional<Site> parseSite(std::string_view name) {
  for (std::size_t i = 0; i < kSiteCount; ++i) {
    if (kSiteNames[i] == name) return static_cast<Site>(i);
  }
  return std::nullopt;
}

Segment siteSegment(Site site) {
  switch (site) {
    case Site::LeftCuff:
      return Segment::LeftForearm;
    case Site::RightCuff:
      return Segment::RightForearm;
    case Site::NeckBase:
      return Segment::Torso;
    case Site::HeadBand:
      return Segment::Head;
  }
  return Segment::Torso;
}

Vec3 siteAnchor(Site site, const BodyDimensions& d) {
  switch (site) {
    case Site::LeftCuff:
    case Site::RightCuff:
      return {0.0, 0.0, d.forearmCm};  // the wrist, in the forearm frame
    case Site::NeckBase:
      return {0.0, 0.0, d.neckBaseHeightCm};
    case Site::HeadBand:
      return {0.0, 0.0, d.headCm};  // the crown
  }
  return Vec3::Zero();
}

Pose3 mountPose(Site site, const Mount& mount, const BodyDimensions& dims) {
  return makePose(mount.R_Seg_S, siteAnchor(site, dims) + mount.offsetCm);
}

std::string_view hemisphereName(Hemisphere h) {
  return kHemisphereNames[static_cast<std::size_t>(h)];
}

std::optional<Hemisphere> parseHemisphere(std::string_view name) {
  for (std::size_t i = 0; i < kHemisphereNames.size(); ++i) {
    if (kHemisphereNames[i] == name) return static_cast<Hemisphere>(i);
  }
  return std::nullopt;
}

Mat3 Transmitter::standardAxes() {
  return Vec3(-1.0, 1.0, -1.0).asDiagonal();
}

Pose3 Transmitter::T_W_X() const {
  return makePose(fromZyxDeg(rotationDeg[0], rotationDeg[1], rotationDeg[2]) * standardAxes(),
                  positionCm);
}

const BirdBinding* Rig::birdAt(Site site) const {
  for (const BirdBinding& b : birds) {
    if (b.site == site) return &b;
  }
  return nullptr;
}

const BirdBinding* Rig::birdUnit(int unit) const {
  for (const BirdBinding& b : birds) {
    if (b.unit == unit) return &b;
  }
  return nullptr;
}

const GloveBinding* Rig::glove(Side side) const {
  for (const GloveBinding& g : gloves) {
    if (g.side == side) return &g;
  }
  return nullptr;
}

Rig defaultRig() {
  Rig rig;
  rig.name = "bers-1995";
  // Offsets are model estimates of where the sensors sit (Figure 3.3): the
  // cuff bird 3 cm out on the back of the wrist and 4 cm up the forearm; the
  // trunk bird 8 cm behind the spine, 3 cm below the base of the neck; the
  // head bird on the back of the headband, 8 cm behind and 5 cm below the crown.
  rig.birds = {
      {1, Site::NeckBase, {Vec3(-8.0, 0.0, -3.0), Mat3::Identity()}},
      {2, Site::LeftCuff, {Vec3(3.0, 0.0, -4.0), Mat3::Identity()}},
      {3, Site::RightCuff, {Vec3(3.0, 0.0, -4.0), Mat3::Identity()}},
      {4, Site::HeadBand, {Vec3(-8.0, 0.0, -5.0), Mat3::Identity()}},
  };
  rig.gloves = {{Side::Left, 18}, {Side::Right, 18}};
  return rig;
}

Status parseRig(std::string_view source, Rig* out) {
  YAML::Node root;
  if (Status s = yaml::load(source, &root); !s) return s;
  return parseRig(root, out);
}

Status parseRig(const YAML::Node& root, Rig* out) {
  yaml::Reader r;
  Rig rig = defaultRig();
  if (!r.onlyKeys(root, "",
                  {"rig", "transmitter", "standing_cm", "birds", "gloves", "eye_tracker"})) {
    return r.status();
  }
  r.optString(root, "rig", "", &rig.name);
  if (const auto t = yaml::Reader::get(root, "transmitter")) {
    if (r.onlyKeys(*t, "transmitter",
                   {"position_cm", "rotation_deg", "full_scale_inch", "hemisphere"})) {
      r.optVec3(*t, "position_cm", "transmitter", &rig.transmitter.positionCm);
      r.optVec3(*t, "rotation_deg", "transmitter", &rig.transmitter.rotationDeg);
      if (const auto fs = yaml::Reader::get(*t, "full_scale_inch")) {
        double v = 0;
        if (r.number(*fs, "transmitter.full_scale_inch", &v)) {
          if (v != 36.0 && v != 72.0 && v != 144.0) {
            r.fail(*fs, "transmitter.full_scale_inch", "must be 36, 72 or 144 (flock spec §5.1)");
          }
          rig.transmitter.fullScaleInch = v;
        }
      }
      if (const auto h = yaml::Reader::get(*t, "hemisphere")) {
        std::string name;
        if (r.string(*h, "transmitter.hemisphere", &name)) {
          const auto hemi = parseHemisphere(name);
          if (!hemi)
            r.fail(*h, "transmitter.hemisphere",
                   "expected forward, aft, upper, lower, left or right");
          else
            rig.transmitter.hemisphere = *hemi;
        }
      }
    }
  }
  r.optVec3(root, "standing_cm", "", &rig.standingCm);
  if (const auto birds = yaml::Reader::get(root, "birds"); birds && r.isSequence(*birds, "birds")) {
    rig.birds.clear();
    for (std::size_t i = 0; i < birds->size() && r.ok(); ++i) {
      const YAML::Node b = (*birds)[i];
      const std::string field = yaml::at("birds", i);
      if (!r.onlyKeys(b, field, {"unit", "site", "offset_cm", "rotation_deg"})) break;
      BirdBinding binding;
      YAML::Node n;
      long long unit = 0;
      if (r.require(b, "unit", field, &n) && r.integer(n, field + ".unit", &unit)) {
        if (unit < 0 || unit > 126) r.fail(n, field + ".unit", "expected 0..126");
        if (rig.birdUnit(static_cast<int>(unit))) r.fail(n, field + ".unit", "unit used twice");
        binding.unit = static_cast<int>(unit);
      }
      std::string site;
      if (r.require(b, "site", field, &n) && r.string(n, field + ".site", &site)) {
        const auto s = parseSite(site);
        if (!s)
          r.fail(n, field + ".site", "expected left.cuff, right.cuff, neck.base or head.band");
        else if (rig.birdAt(*s))
          r.fail(n, field + ".site", "site used twice");
        else
          binding.site = *s;
      }
      readMount(r, b, field, &binding.mount);
      rig.birds.push_back(binding);
    }
  }
  if (const auto gloves = yaml::Reader::get(root, "gloves");
      gloves && r.isSequence(*gloves, "gloves")) {
    rig.gloves.clear();
    for (std::size_t i = 0; i < gloves->size() && r.ok(); ++i) {
      const YAML::Node g = (*gloves)[i];
      const std::string field = yaml::at("gloves", i);
      if (!r.onlyKeys(g, field, {"side", "sensors"})) break;
      GloveBinding binding;
      YAML::Node n;
      std::string side;
      if (r.require(g, "side", field, &n) && r.string(n, field + ".side", &side)) {
        if (side != "left" && side != "right") r.fail(n, field + ".side", "expected left or right");
        binding.side = side == "left" ? Side::Left : Side::Right;
        if (rig.glove(binding.side)) r.fail(n, field + ".side", "side used twice");
      }
      if (const auto s = yaml::Reader::get(g, "sensors")) {
        long long count = 0;
        if (r.integer(*s, field + ".sensors", &count) && count != 18 && count != 22) {
          r.fail(*s, field + ".sensors", "expected 18 or 22");
        }
        binding.sensors = static_cast<int>(count);
      }
      rig.gloves.push_back(binding);
    }
  }
  r.optBoolean(root, "eye_tracker", "", &rig.eyeTracker);
  if (!r.ok()) return r.status();
  *out = std::move(rig);
  return Status::ok();
}

std::string formatRig(const Rig& rig) {
  std::string s;
  s += "# Director rig: the transmitter's placement in the world frame (X toward the screen,\n";
  s += "# Y to the user's left, Z up, cm) and which bird sits where (docs/body-model.md).\n";
  s += "rig: " + rig.name + "\n";
  s += "transmitter:\n";
  s += "  position_cm: " + text::list(rig.transmitter.positionCm) + "\n";
  s += "  rotation_deg: " + text::list(rig.transmitter.rotationDeg) +
       "   # rz, ry, rx beyond the standard mounting\n";
  s += "  full_scale_inch: " + text::number(rig.transmitter.fullScaleInch) + "\n";
  s += "  hemisphere: " + std::string(hemisphereName(rig.transmitter.hemisphere)) + "\n";
  s += "standing_cm: " + text::list(rig.standingCm) + "   # torso centre in the standing pose\n";
  s += rig.birds.empty() ? "birds: []\n" : "birds:\n";
  for (const BirdBinding& b : rig.birds) {
    s += "  - unit: " + std::to_string(b.unit) + "\n";
    s += "    site: " + std::string(siteName(b.site)) + "\n";
    s += "    offset_cm: " + text::list(b.mount.offsetCm) + "\n";
    s += "    rotation_deg: " + text::list(toZyxDeg(b.mount.R_Seg_S)) + "\n";
  }
  s += rig.gloves.empty() ? "gloves: []\n" : "gloves:\n";
  for (const GloveBinding& g : rig.gloves) {
    s += std::string("  - side: ") + (g.side == Side::Left ? "left" : "right") +
         "\n    sensors: " + std::to_string(g.sensors) + "\n";
  }
  s += std::string("eye_tracker: ") + (rig.eyeTracker ? "true" : "false") + "\n";
  return s;
}

}  // namespace director::body
