// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements segmenter_file.hpp: segmenter files as YAML, read with
///        the line/field errors of core/body/yaml_read.hpp.
#include "core/segment/segmenter_file.hpp"

#include <charconv>
#include <cmath>

#include "core/body/text.hpp"
#include "core/body/yaml_read.hpp"

namespace director::segment {
namespace {

namespace yaml = body::yaml;
using yaml::Reader;

// Bounds a user may set; outside them a run would be meaningless (a
// cut-off above the Nyquist rate of every device, a negative weight).
constexpr double kMaxCutoffHz = 30.0;
constexpr double kMaxWeight = 1e3;
constexpr double kMaxLengthS = 3600.0;

// The shortest exact decimal; plain digits where they read better than an
// exponent (100000, not 1e+05).
std::string number(double v) {
  char buf[400];
  const double a = std::fabs(v);
  const auto r = (a >= 1e-6 && a < 1e15)
                     ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                     : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool readPairs(Reader& r, const YAML::Node& root, std::string_view key,
               std::array<double, kJointPairCount>* out) {
  const auto node = Reader::get(root, key);
  if (!node) return true;
  if (!r.isMap(*node, key) ||
      !r.onlyKeys(*node, key, {"shoulder", "elbow", "wrist", "finger"}))
    return false;
  std::array<double, kJointPairCount> v = *out;
  for (std::size_t p = 0; p < kJointPairCount; ++p) {
    const std::string_view name = jointPairName(static_cast<JointPair>(p));
    if (!r.optNumberIn(*node, name, key, 0.0, kMaxWeight, &v[p])) return false;
  }
  *out = v;
  return true;
}

}  // namespace

Status parseSegmenterFile(std::string_view text, std::string_view fileName, SegmenterConfig* out) {
  const auto prefixed = [&](const Status& s) {
    return Status(s.code(), std::string(fileName) + ": " + s.reason());
  };
  YAML::Node root;
  if (Status s = yaml::load(text, &root); !s) return prefixed(s);
  Reader r;
  SegmenterConfig c = *out;
  if (!root.IsMap()) {
    r.fail(root, "", "expected a map of segmenter settings (docs/segmenter-file.md)");
    return prefixed(r.status());
  }
  r.onlyKeys(root, "",
             {"segmenter", "model", "threshold", "cutoff_hz", "min_length_s", "max_length_s",
              "weights", "masses", "velocity_span_ms"});
  if (r.ok()) {
    YAML::Node n;
    long long version = 0;
    if (r.require(root, "segmenter", "segmenter", &n) && r.integer(n, "segmenter", &version) &&
        version != kSegmenterFileVersion)
      r.fail(n, "segmenter",
             "format version " + std::to_string(version) + " is not known (this program reads " +
                 std::to_string(kSegmenterFileVersion) + ")");
  }
  if (r.ok()) {
    if (const auto m = Reader::get(root, "model")) {
      std::string name;
      if (r.string(*m, "model", &name)) {
        if (const auto model = parseAttentionModel(name)) {
          c.model = *model;
        } else {
          static const std::string_view names[] = {"kinetic-energy", "momentum", "power",
                                                   "position-kinetic-energy"};
          const std::string hint = body::text::closest(name, names, 4);
          r.fail(*m, "model",
                 "unknown attention model '" + name + "'" +
                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                     "; expected kinetic-energy, momentum, power or position-kinetic-energy");
        }
      }
    }
  }
  double v = 0.0;
  if (r.ok() && Reader::get(root, "threshold")) {
    if (r.optNumberIn(root, "threshold", "", 1e-9, 1e9, &v)) c.threshold = v;
  }
  if (r.ok()) r.optNumberIn(root, "cutoff_hz", "", 1e-3, kMaxCutoffHz, &c.cutoffHz);
  if (r.ok() && Reader::get(root, "min_length_s")) {
    if (r.optNumberIn(root, "min_length_s", "", 0.0, kMaxLengthS, &v))
      c.minSegment = fromSeconds(v);
  }
  if (r.ok() && Reader::get(root, "max_length_s")) {
    if (r.optNumberIn(root, "max_length_s", "", 0.1, kMaxLengthS, &v))
      c.maxSegment = fromSeconds(v);
  }
  if (r.ok() && Reader::get(root, "velocity_span_ms")) {
    if (r.optNumberIn(root, "velocity_span_ms", "", 1.0, 5000.0, &v))
      c.velocitySpan = fromSeconds(v / 1000.0);
  }
  if (r.ok()) readPairs(r, root, "weights", &c.inertia);
  if (r.ok()) readPairs(r, root, "masses", &c.mass);
  if (r.ok() && c.minSegment && *c.minSegment >= c.maxSegment)
    r.fail(Reader::get(root, "min_length_s").value_or(root), "min_length_s",
           "must be shorter than max_length_s (" + number(fileSeconds(c.maxSegment)) + " s)");
  if (!r.ok()) return prefixed(r.status());
  *out = c;
  return Status::ok();
}

std::string formatSegmenterFile(const SegmenterConfig& c, std::string_view note) {
  std::string out =
      "# Director segmenter settings (docs/segmenter-file.md): director live|direct --segmenter,\n"
      "# scenario 'segmenter:', director analyze.\n";
  if (!note.empty()) out += "# " + std::string(note) + "\n";
  const auto line = [&](std::string_view key, const std::string& value, std::string_view comment) {
    out += std::string(key) + ": " + value;
    if (!comment.empty()) out += "  # " + std::string(comment);
    out += "\n";
  };
  const auto pairs = [&](const std::array<double, kJointPairCount>& v) {
    std::string s = "{";
    for (std::size_t p = 0; p < kJointPairCount; ++p)
      s += std::string(p ? ", " : "") + std::string(jointPairName(static_cast<JointPair>(p))) +
           ": " + number(v[p]);
    return s + "}";
  };
  line("segmenter", std::to_string(kSegmenterFileVersion), "format version");
  line("model", std::string(attentionModelName(c.model)),
       "kinetic-energy, momentum, power, position-kinetic-energy");
  if (c.threshold) line("threshold", number(*c.threshold), "in the model's units");
  line("cutoff_hz", number(c.cutoffHz), "the low-pass filter's -3 dB point");
  if (c.minSegment)
    line("min_length_s", number(fileSeconds(*c.minSegment)), "shorter segments are discarded");
  line("max_length_s", number(fileSeconds(c.maxSegment)), "longer ones are closed and reopened");
  line("velocity_span_ms", number(fileSeconds(c.velocitySpan) * 1000.0),
       "angular velocity over this span");
  line("weights", pairs(c.inertia), "m*d^2 of each distal segment, upper arm = 1");
  line("masses", pairs(c.mass), "m of each distal segment (momentum, position models)");
  return out;
}

double fileSeconds(Duration d) {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count()) / 1e9;
}

bool sameSettings(const SegmenterConfig& a, const SegmenterConfig& b) {
  return a.model == b.model && a.inertia == b.inertia && a.mass == b.mass &&
         a.velocityUnitDegPerS == b.velocityUnitDegPerS &&
         a.velocityUnitCmPerS == b.velocityUnitCmPerS && a.fingerLengthCm == b.fingerLengthCm &&
         a.velocitySpan == b.velocitySpan && a.cutoffHz == b.cutoffHz &&
         a.threshold == b.threshold && a.minSegment == b.minSegment &&
         a.maxSegment == b.maxSegment;
}

}  // namespace director::segment
