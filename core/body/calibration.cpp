// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements calibration.hpp: A subject's calibration.
#include "core/body/calibration.hpp"

#include <cmath>

#include "core/body/text.hpp"
#include "core/body/yaml_read.hpp"

namespace director::body {
namespace {

constexpr std::string_view kFormatTag = "director-calibration 1";

struct DimensionField {
  std::string_view name;
  double BodyDimensions::*member;
};

// One table drives writing and reading the body section.
constexpr std::array<DimensionField, 12> kDimensionFields = {{
    {"stature_cm", &BodyDimensions::statureCm},
    {"shoulder_half_width_cm", &BodyDimensions::shoulderHalfWidthCm},
    {"shoulder_height_cm", &BodyDimensions::shoulderHeightCm},
    {"neck_base_height_cm", &BodyDimensions::neckBaseHeightCm},
    {"head_cm", &BodyDimensions::headCm},
    {"upper_arm_cm", &BodyDimensions::upperArmCm},
    {"forearm_cm", &BodyDimensions::forearmCm},
    {"hand_cm", &BodyDimensions::handCm},
    {"palm_centre_cm", &BodyDimensions::palmCentreCm},
    {"eye_forward_cm", &BodyDimensions::eyeForwardCm},
    {"eye_right_cm", &BodyDimensions::eyeRightCm},
    {"eye_up_cm", &BodyDimensions::eyeUpCm},
}};

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

bool readBody(yaml::Reader& r, const YAML::Node& node, BodyDimensions* body) {
  if (!r.isMap(node, "body")) return false;
  for (auto it = node.begin(); it != node.end(); ++it) {
    bool known = false;
    for (const DimensionField& f : kDimensionFields) known = known || it->first.Scalar() == f.name;
    if (!known) {
      std::array<std::string_view, kDimensionFields.size()> names{};
      for (std::size_t i = 0; i < names.size(); ++i) names[i] = kDimensionFields[i].name;
      const std::string hint = text::closest(it->first.Scalar(), names.data(), names.size());
      return r.fail(it->first, "body",
                    "unknown field '" + it->first.Scalar() + "'" +
                        (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  // A stature alone scales every length; explicit lengths override it.
  if (const auto h = yaml::Reader::get(node, "stature_cm")) {
    double H = 0;
    if (!r.numberIn(*h, "body.stature_cm", 50.0, 250.0, &H)) return false;
    *body = BodyDimensions::fromStature(H);
  }
  for (const DimensionField& f : kDimensionFields) {
    if (!r.optNumberIn(node, f.name, "body", -100.0, 250.0, &(body->*f.member))) return false;
  }
  return true;
}

bool readGlove(yaml::Reader& r, const YAML::Node& node, const std::string& field,
               GloveCalibration* glove) {
  if (!r.onlyKeys(node, field, {"sensors", "calibration"})) return false;
  if (const auto n = yaml::Reader::get(node, "sensors")) {
    long long count = 0;
    if (!r.integer(*n, field + ".sensors", &count)) return false;
    if (count != 18 && count != 22) return r.fail(*n, field + ".sensors", "expected 18 or 22");
    glove->sensors = static_cast<int>(count);
  }
  const auto cal = yaml::Reader::get(node, "calibration");
  if (!cal) return true;
  const auto sensors = gloveSensors(glove->sensors);
  if (!r.isMap(*cal, field + ".calibration")) return false;
  for (auto it = cal->begin(); it != cal->end(); ++it) {
    const std::string name = it->first.Scalar();
    std::size_t i = 0;
    while (i < sensors.size() && sensors[i].name != name) ++i;
    if (i == sensors.size()) {
      return r.fail(
          it->first, field + ".calibration",
          "no sensor '" + name + "' on a " + std::to_string(glove->sensors) + "-sensor glove");
    }
    const std::string sfield = field + ".calibration." + name;
    if (!r.onlyKeys(it->second, sfield, {"offset", "gain_deg_per_count"})) return false;
    SensorCalibration& c = glove->sensor[i];
    if (!r.optNumber(it->second, "offset", sfield, &c.offset)) return false;
    if (!r.optNumber(it->second, "gain_deg_per_count", sfield, &c.gainDegPerCount)) return false;
    if (c.gainDegPerCount == 0.0) {
      return r.fail(it->second, sfield + ".gain_deg_per_count", "must not be 0");
    }
  }
  return true;
}

bool readEye(yaml::Reader& r, const YAML::Node& node, EyeCalibration* eye) {
  if (!r.onlyKeys(node, "eye", {"points"})) return false;
  YAML::Node points;
  if (!r.require(node, "points", "eye", &points) || !r.isSequence(points, "eye.points"))
    return false;
  if (points.size() != 9)
    return r.fail(points, "eye.points", "expected the nine calibration points");
  for (std::size_t j = 0; j < 9; ++j) {
    const YAML::Node p = points[j];
    const std::string field = yaml::at("eye.points", j);
    if (!r.onlyKeys(p, field, {"target_deg", "raw_px"})) return false;
    YAML::Node n;
    if (!r.require(p, "target_deg", field, &n) ||
        !r.vec2(n, field + ".target_deg", &eye->targetDeg[j]))
      return false;
    if (!r.require(p, "raw_px", field, &n) || !r.vec2(n, field + ".raw_px", &eye->rawPx[j]))
      return false;
  }
  return true;
}

}  // namespace

GloveCalibration nominalGlove(Side side, int sensors) {
  GloveCalibration g;
  g.sensors = sensors;
  const auto table = gloveSensors(sensors);
  for (std::size_t i = 0; i < table.size(); ++i) {
    const double shift = side == Side::Right ? 3.0 : 0.0;
    double low = 45.0 + 7.0 * static_cast<double>(i % 5) + shift;
    double high = 205.0 - 9.0 * static_cast<double>(i % 4) - shift;
    if (i % 3 == 2) std::swap(low, high);  // a sensor that reads downwards
    g.sensor[i] = sensorFromRange(low, high, sensorRange(table[i]));
  }
  return g;
}

EyeCalibration nominalEye() {
  EyeCalibration e;
  e.targetDeg = EyeCalibration::grid(kDefaultEyeGridAzimuthDeg, kDefaultEyeGridElevationDeg);
  for (std::size_t j = 0; j < 9; ++j) {
    const double az = degToRad(e.targetDeg[j].x());
    const double el = degToRad(e.targetDeg[j].y());
    // A pupil–CR offset grows roughly with the sine of the rotation; the
    // camera image's h grows to the subject's right and v downwards.
    e.rawPx[j] =
        Vec2(-75.0 * std::sin(az) + 4.0 * std::sin(el) + 0.6,
             -68.0 * std::sin(el) + 3.0 * std::sin(az) + 1.5 + 6.0 * std::sin(az) * std::sin(az));
  }
  return e;
}

SubjectCalibration SubjectCalibration::nominal(const Rig& rig, double statureCm) {
  SubjectCalibration c;
  c.body = BodyDimensions::fromStature(statureCm);
  for (const BirdBinding& b : rig.birds) c.mount(b.site) = b.mount;
  for (Side side : {Side::Left, Side::Right}) {
    const GloveBinding* g = rig.glove(side);
    c.glove(side) = nominalGlove(side, g ? g->sensors : 18);
  }
  c.eye = nominalEye();
  return c;
}

std::string formatCalibration(const SubjectCalibration& c) {
  std::string s;
  s += "# Director subject calibration (docs/body-model.md § Calibration file).\n";
  s += "# Lengths in cm; mount rotations as [rz, ry, rx] degrees of the sensor axes in the\n";
  s += "# segment frame; glove: angle = (raw - offset) * gain (thesis Equation C1);\n";
  s +=
      "# eye: the nine-point table (thesis C.4), target [azimuth, elevation] deg -> pupil-CR px.\n";
  s += "format: " + std::string(kFormatTag) + "\n";
  s += "subject: " + quoted(c.subject) + "\n";
  s += "body:\n";
  for (const DimensionField& f : kDimensionFields) {
    s += "  " + std::string(f.name) + ": " + text::number(c.body.*f.member) + "\n";
  }
  s += "mounts:\n";
  for (std::size_t i = 0; i < kSiteCount; ++i) {
    const Mount& m = c.mounts[i];
    s += "  " + std::string(siteName(static_cast<Site>(i))) +
         ": {offset_cm: " + text::list(m.offsetCm) +
         ", rotation_deg: " + text::list(toZyxDeg(m.R_Seg_S)) + "}\n";
  }
  s += "gloves:\n";
  for (Side side : {Side::Left, Side::Right}) {
    const GloveCalibration& g = c.glove(side);
    s += std::string("  ") + (side == Side::Left ? "left" : "right") + ":\n";
    s += "    sensors: " + std::to_string(g.sensors) + "\n";
    s += "    calibration:\n";
    const auto table = gloveSensors(g.sensors);
    for (std::size_t i = 0; i < table.size(); ++i) {
      s += "      " + std::string(table[i].name) +
           ": {offset: " + text::number(g.sensor[i].offset) +
           ", gain_deg_per_count: " + text::number(g.sensor[i].gainDegPerCount) + "}\n";
    }
  }
  s += "eye:\n  points:\n";
  for (std::size_t j = 0; j < 9; ++j) {
    s += "    - {target_deg: " + text::list(c.eye.targetDeg[j]) +
         ", raw_px: " + text::list(c.eye.rawPx[j]) + "}\n";
  }
  return s;
}

Status parseCalibration(std::string_view source, const SubjectCalibration& base,
                        SubjectCalibration* out) {
  YAML::Node root;
  if (Status s = yaml::load(source, &root); !s) return s;
  yaml::Reader r;
  SubjectCalibration c = base;
  if (!r.onlyKeys(root, "", {"format", "subject", "body", "mounts", "gloves", "eye"}))
    return r.status();
  if (const auto f = yaml::Reader::get(root, "format")) {
    std::string tag;
    if (r.string(*f, "format", &tag) && tag != kFormatTag) {
      r.fail(*f, "format", "expected '" + std::string(kFormatTag) + "', found '" + tag + "'");
    }
  }
  r.optString(root, "subject", "", &c.subject);
  if (const auto b = yaml::Reader::get(root, "body"); b && r.ok()) readBody(r, *b, &c.body);
  if (const auto m = yaml::Reader::get(root, "mounts"); m && r.ok() && r.isMap(*m, "mounts")) {
    for (auto it = m->begin(); it != m->end() && r.ok(); ++it) {
      const auto site = parseSite(it->first.Scalar());
      if (!site) {
        r.fail(it->first, "mounts", "unknown site '" + it->first.Scalar() + "'");
        break;
      }
      const std::string field = "mounts." + it->first.Scalar();
      if (!r.onlyKeys(it->second, field, {"offset_cm", "rotation_deg"})) break;
      Mount& mount = c.mount(*site);
      r.optVec3(it->second, "offset_cm", field, &mount.offsetCm);
      Vec3 rotation = toZyxDeg(mount.R_Seg_S);
      if (r.optVec3(it->second, "rotation_deg", field, &rotation)) {
        mount.R_Seg_S = fromZyxDeg(rotation[0], rotation[1], rotation[2]);
      }
    }
  }
  if (const auto g = yaml::Reader::get(root, "gloves");
      g && r.ok() && r.onlyKeys(*g, "gloves", {"left", "right"})) {
    for (Side side : {Side::Left, Side::Right}) {
      const std::string name = side == Side::Left ? "left" : "right";
      if (const auto node = yaml::Reader::get(*g, name); node && r.ok()) {
        readGlove(r, *node, "gloves." + name, &c.glove(side));
      }
    }
  }
  if (const auto e = yaml::Reader::get(root, "eye"); e && r.ok()) readEye(r, *e, &c.eye);
  if (!r.ok()) return r.status();
  // A table that cannot be tiled is refused here, with the points to re-take.
  EyeMap map;
  if (Status s = EyeMap::build(c.eye, &map); !s) return s;
  *out = std::move(c);
  return Status::ok();
}

}  // namespace director::body
