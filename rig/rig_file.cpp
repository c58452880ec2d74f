// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements rig_file.hpp: A device rig file.
#include "rig/rig_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <yaml-cpp/yaml.h>

#include "core/body/yaml_read.hpp"
#include "emulators/eyetracker/device.hpp"

namespace director::rig {
namespace {

namespace yaml = body::yaml;

// "line N, column M: field: reason" → "<file>:N: <prefix>field: reason".
// The column is dropped: the contract is file:line:field.
std::string locate(std::string_view fileName, const std::string& error, std::string_view prefix) {
  std::string rest = error;
  std::string where(fileName);
  int line = 0;
  int column = 0;
  int consumed = 0;
  if (std::sscanf(error.c_str(), "line %d, column %d: %n", &line, &column, &consumed) == 2 &&
      consumed > 0) {
    where += ":" + std::to_string(line);
    rest = error.substr(static_cast<std::size_t>(consumed));
  }
  if (!prefix.empty()) {
    const auto colon = rest.find(": ");
    const bool hasField = colon != std::string::npos && rest.find(' ') == colon + 1 &&
                          rest.substr(0, colon).find(' ') == std::string::npos;
    rest = hasField ? std::string(prefix) + "." + rest : std::string(prefix) + ": " + rest;
  }
  return where + ": " + rest;
}

bool readLink(yaml::Reader& r, const YAML::Node& node, const std::string& field,
              std::string* out) {
  std::string s;
  if (!r.string(node, field, &s)) return false;
  if (s.empty()) return r.fail(node, field, "empty link");
  // Any io::LinkSpec is accepted here; whether it opens is the live rig's
  // business (a serial path may not exist on this machine yet). "pty" is
  // the emulator side of a link, never the driver's.
  if (s == "pty" || s.rfind("pty:", 0) == 0) {
    return r.fail(node, field,
                  "'" + s +
                      "' is the emulator side of a link; write 'emulator' for a built-in "
                      "emulator, or the slave path `director emulate` printed");
  }
  *out = s;
  return true;
}

bool readBaud(yaml::Reader& r, const YAML::Node& map, const std::string& field, int* out) {
  const auto n = yaml::Reader::get(map, "baud");
  if (!n) return true;
  long long v = 0;
  if (!r.integer(*n, field + ".baud", &v)) return false;
  static constexpr int kBauds[] = {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200};
  for (int b : kBauds) {
    if (v == b) {
      *out = b;
      return true;
    }
  }
  return r.fail(*n, field + ".baud", "expected 1200, 2400, 4800, 9600, 19200, 38400, 57600 or 115200");
}

void readFlock(yaml::Reader& r, const YAML::Node& n, FlockSpec* f) {
  if (!r.onlyKeys(n, "flock",
                  {"link", "links", "baud", "erc", "birds", "rate_hz", "report_rate", "format"}))
    return;
  const auto link = yaml::Reader::get(n, "link");
  const auto links = yaml::Reader::get(n, "links");
  if (link && links) {
    r.fail(*links, "flock.links", "give either link (one port) or links (one per unit)");
    return;
  }
  if (link) {
    std::string s;
    if (readLink(r, *link, "flock.link", &s)) f->links = {s};
  }
  if (links && r.isSequence(*links, "flock.links")) {
    f->links.clear();
    for (std::size_t i = 0; i < links->size(); ++i) {
      std::string s;
      if (!readLink(r, (*links)[i], yaml::at("flock.links", i), &s)) return;
      f->links.push_back(s);
    }
    if (f->links.empty()) r.fail(*links, "flock.links", "expected at least one link");
  }
  readBaud(r, n, "flock", &f->baud);
  r.optBoolean(n, "erc", "flock", &f->erc);
  if (const auto b = yaml::Reader::get(n, "birds")) {
    long long v = 0;
    if (r.integer(*b, "flock.birds", &v)) {
      if (v < 1 || v > 13) r.fail(*b, "flock.birds", "expected 1..13 (normal addressing, §1.3)");
      f->birds = static_cast<int>(v);
    }
  }
  r.optNumberIn(n, "rate_hz", "flock", 20.0, 144.0, &f->measurementRateHz);
  if (const auto b = yaml::Reader::get(n, "report_rate")) {
    long long v = 0;
    if (r.integer(*b, "flock.report_rate", &v)) {
      if (v < 1 || v > 127) r.fail(*b, "flock.report_rate", "expected 1..127 (§3 REPORT RATE)");
      f->reportRate = static_cast<int>(v);
    }
  }
  if (const auto fm = yaml::Reader::get(n, "format")) {
    std::string s;
    if (r.string(*fm, "flock.format", &s)) {
      const auto format = fob::parseFormat(s);
      if (!format || !fob::layoutOf(*format).hasPosition ||
          fob::layoutOf(*format).orientation == fob::OrientationKind::None) {
        r.fail(*fm, "flock.format",
               "expected position-angles, position-matrix or position-quaternion (the body "
               "model needs position and orientation)");
      } else {
        f->format = *format;
      }
    }
  }
  if (!r.ok()) return;
  const std::size_t units = static_cast<std::size_t>(f->birds + (f->erc ? 1 : 0));
  if (f->links.size() != 1 && f->links.size() != units) {
    r.fail(links ? *links : n, "flock.links",
           "expected 1 link (all units through the master) or " + std::to_string(units) +
               " (one per unit" + (f->erc ? ", the ERC's first" : "") + "), got " +
               std::to_string(f->links.size()));
  }
}

void readGloves(yaml::Reader& r, const YAML::Node& n, std::vector<GloveSpec>* out) {
  if (!r.isSequence(n, "gloves")) return;
  out->clear();
  for (std::size_t i = 0; i < n.size() && r.ok(); ++i) {
    const YAML::Node g = n[i];
    const std::string field = yaml::at("gloves", i);
    if (!r.onlyKeys(g, field, {"side", "link", "baud", "sensors", "rate_hz"})) return;
    GloveSpec spec;
    YAML::Node v;
    std::string side;
    if (r.require(g, "side", field, &v) && r.string(v, field + ".side", &side)) {
      if (side != "left" && side != "right") {
        r.fail(v, field + ".side", "expected left or right");
        return;
      }
      spec.side = side == "left" ? body::Side::Left : body::Side::Right;
      for (const GloveSpec& other : *out) {
        if (other.side == spec.side) {
          r.fail(v, field + ".side", "side used twice");
          return;
        }
      }
    }
    if (const auto l = yaml::Reader::get(g, "link")) readLink(r, *l, field + ".link", &spec.link);
    readBaud(r, g, field, &spec.baud);
    if (const auto s = yaml::Reader::get(g, "sensors")) {
      long long count = 0;
      if (r.integer(*s, field + ".sensors", &count) && count != 18 && count != 22)
        r.fail(*s, field + ".sensors", "expected 18 or 22");
      spec.sensors = static_cast<int>(count);
    }
    r.optNumberIn(g, "rate_hz", field, 1.0, 150.0, &spec.rateHz);
    out->push_back(spec);
  }
}

void readEye(yaml::Reader& r, const YAML::Node& n, EyeSpec* e) {
  if (!r.onlyKeys(n, "eye", {"link", "protocol", "rate_hz", "baud"})) return;
  if (const auto l = yaml::Reader::get(n, "link")) readLink(r, *l, "eye.link", &e->link);
  if (const auto p = yaml::Reader::get(n, "protocol")) {
    std::string s;
    if (r.string(*p, "eye.protocol", &s)) {
      const auto protocol = eye::parseEyeProtocol(s);
      if (!protocol)
        r.fail(*p, "eye.protocol", "expected iscan or asl");
      else
        e->protocol = *protocol;
    }
  }
  if (const auto h = yaml::Reader::get(n, "rate_hz")) {
    double hz = 0;
    if (r.number(*h, "eye.rate_hz", &hz)) {
      bool known = false;
      for (double k : eye::kEyeRatesHz) known = known || std::abs(k - hz) < 1e-9;
      if (!known)
        r.fail(*h, "eye.rate_hz", "expected 59.94, 60, 120 or 240 (eyetracker spec §4)");
      e->rateHz = hz;
    }
  }
  readBaud(r, n, "eye", &e->baud);
}

void readModelUpdate(yaml::Reader& r, const YAML::Node& n, ModelUpdate* out) {
  if (!r.isMap(n, "model_update") || !r.onlyKeys(n, "model_update", {"mode", "hz"})) return;
  std::string mode = "on_sample";
  if (!r.optString(n, "mode", "model_update.mode", &mode)) return;
  if (mode == "on_sample") {
    out->mode = UpdateMode::OnSample;
    if (const auto hz = yaml::Reader::get(n, "hz"))
      r.fail(*hz, "model_update.hz",
             "only with mode: fixed (on sample the model updates at each device's own rate)");
  } else if (mode == "fixed") {
    out->mode = UpdateMode::Fixed;
    r.optNumberIn(n, "hz", "model_update.hz", 1.0, 1000.0, &out->hz);
  } else {
    r.fail(*yaml::Reader::get(n, "mode"), "model_update.mode", "expected on_sample or fixed");
  }
}

// `mode`: the model's update mode, read before (the defaults and what is
// allowed depend on it).
void readFilters(yaml::Reader& r, const YAML::Node& n, UpdateMode mode,
                 body::BodyModelConfig* out) {
  if (!r.onlyKeys(n, "filters", {"birds", "gloves", "eye"})) return;
  auto one = [&](std::string_view key, body::FilterMode* filter) {
    const auto v = yaml::Reader::get(n, key);
    if (!v) return;
    const std::string field = "filters." + std::string(key);
    std::string s;
    if (!r.string(*v, field, &s)) return;
    const auto m = body::parseFilterMode(s);
    if (!m) {
      r.fail(*v, field, "expected latest, average, median3 or median3+average");
    } else if (mode == UpdateMode::OnSample &&
               (*m == body::FilterMode::Average || *m == body::FilterMode::Median3ThenAverage)) {
      r.fail(*v, field,
             s + " averages the samples between two update cycles (thesis 3.2.1); on sample "
                 "every update takes one new sample, so there is nothing to average: use latest "
                 "or median3, or set model_update: {mode: fixed, hz: 100}");
    } else {
      *filter = *m;
    }
  };
  one("birds", &out->birdFilter);
  one("gloves", &out->gloveFilter);
  one("eye", &out->eyeFilter);
}

}  // namespace

std::string_view updateModeName(UpdateMode mode) {
  return mode == UpdateMode::Fixed ? "fixed" : "on_sample";
}

body::BodyModelConfig defaultFilters(UpdateMode mode) {
  const body::FilterMode f =
      mode == UpdateMode::Fixed ? body::FilterMode::Average : body::FilterMode::Latest;
  return body::BodyModelConfig{f, f, f};
}

double RigFile::frameRateHz() const {
  if (modelUpdate.mode == UpdateMode::Fixed) return modelUpdate.hz;
  double hz = 0;
  if (flock) hz += flock->measurementRateHz / std::max(1, flock->reportRate);
  for (const GloveSpec& g : gloves) hz += g.rateHz;
  if (eye) hz += eye->rateHz;
  return hz;
}

double RigFile::everyFrameClientHz() const {
  return modelUpdate.mode == UpdateMode::Fixed ? modelUpdate.hz : 1000.0;
}

int EyeSpec::effectiveBaud() const {
  return baud != 0 ? baud : static_cast<int>(eye::defaultLineSettings(protocol).baud);
}

const GloveSpec* RigFile::glove(body::Side side) const {
  for (const GloveSpec& g : gloves) {
    if (g.side == side) return &g;
  }
  return nullptr;
}

int RigFile::birdAddress(int i) const {
  return (flock && flock->erc ? 2 : 1) + i;
}

std::vector<std::pair<std::string, std::string>> RigFile::links() const {
  std::vector<std::pair<std::string, std::string>> out;
  if (flock) {
    if (flock->links.size() == 1) {
      out.emplace_back("flock", flock->links.front());
    } else {
      for (std::size_t i = 0; i < flock->links.size(); ++i)
        out.emplace_back("flock-" + std::to_string(i + 1), flock->links[i]);
    }
  }
  for (const GloveSpec& g : gloves) out.emplace_back("glove-" + std::string(body::sideName(g.side)), g.link);
  if (eye) out.emplace_back("eye", eye->link);
  return out;
}

void RigFile::forceEmulators() {
  if (flock) {
    for (std::string& l : flock->links) l = std::string(kEmulatorLink);
  }
  for (GloveSpec& g : gloves) g.link = std::string(kEmulatorLink);
  if (eye) eye->link = std::string(kEmulatorLink);
}

Status parseRigFile(std::string_view yamlText, std::string_view fileName, RigFile* out) {
  YAML::Node root;
  if (Status s = yaml::load(yamlText, &root); !s)
    return {Errc::InvalidArgument, locate(fileName, s.reason(), "")};
  yaml::Reader r;
  RigFile rig;
  rig.flock.reset();
  auto fail = [&]() -> Status {
    return {Errc::InvalidArgument, locate(fileName, r.error(), "")};
  };
  if (const auto old = yaml::Reader::get(root, "model_update_hz")) {
    r.fail(*old, "model_update_hz",
           "replaced by model_update: {mode: fixed, hz: N} for the thesis's fixed update cycle; "
           "without it the model updates on each sample (docs/rig.md)");
    return fail();
  }
  if (!r.onlyKeys(root, "",
                  {"name", "body", "flock", "gloves", "eye", "calibration", "model_update",
                   "filters", "stale_after_ms", "watchdog_ms"}))
    return fail();
  r.optString(root, "name", "", &rig.name);
  if (const auto b = yaml::Reader::get(root, "body")) {
    if (!r.isMap(*b, "body")) return fail();
    for (std::string_view key : {"gloves", "eye_tracker"}) {
      if (const auto k = yaml::Reader::get(*b, key)) {
        (void)k;
        for (auto it = b->begin(); it != b->end(); ++it) {
          if (it->first.Scalar() == key) {
            r.fail(it->first, "body." + std::string(key),
                   "not here: the gloves and the eye tracker worn are the rig file's `gloves:` "
                   "and `eye:` sections");
          }
        }
        return fail();
      }
    }
    if (Status s = body::parseRig(*b, &rig.body); !s)
      return {Errc::InvalidArgument, locate(fileName, s.reason(), "body")};
  }
  if (const auto f = yaml::Reader::get(root, "flock")) {
    FlockSpec spec;
    readFlock(r, *f, &spec);
    if (!r.ok()) return fail();
    rig.flock = spec;
  }
  if (const auto g = yaml::Reader::get(root, "gloves")) {
    readGloves(r, *g, &rig.gloves);
    if (!r.ok()) return fail();
  }
  if (const auto e = yaml::Reader::get(root, "eye")) {
    EyeSpec spec;
    readEye(r, *e, &spec);
    if (!r.ok()) return fail();
    rig.eye = spec;
  }
  if (const auto c = yaml::Reader::get(root, "calibration")) {
    std::string s;
    if (!r.string(*c, "calibration", &s)) return fail();
    if (s.empty()) {
      r.fail(*c, "calibration", "empty path");
      return fail();
    }
    rig.calibrationFile = s;
  }
  if (const auto mu = yaml::Reader::get(root, "model_update")) {
    readModelUpdate(r, *mu, &rig.modelUpdate);
    if (!r.ok()) return fail();
  }
  rig.filters = defaultFilters(rig.modelUpdate.mode);
  if (const auto fl = yaml::Reader::get(root, "filters"))
    readFilters(r, *fl, rig.modelUpdate.mode, &rig.filters);
  for (auto [key, target] : {std::pair{"stale_after_ms", &rig.staleAfter},
                          std::pair{"watchdog_ms", &rig.watchdog}}) {
    double ms = 0;
    if (yaml::Reader::get(root, key) && r.optNumberIn(root, key, "", 10.0, 60000.0, &ms))
      *target = fromSeconds(ms / 1000.0);
  }
  if (!r.ok()) return fail();

  // Cross-checks between the body rig and the devices.
  if (rig.flock) {
    const auto f = yaml::Reader::get(root, "flock");
    const double fs = rig.body.transmitter.fullScaleInch;
    if (rig.flock->erc && fs != 144.0) {
      r.fail(*f, "flock.erc",
             "an extended-range transmitter has a 144 in full scale; set "
             "body.transmitter.full_scale_inch: 144 (flock spec §5.1)");
    } else if (!rig.flock->erc && fs == 144.0) {
      r.fail(*f, "flock", "full scale 144 in needs an extended-range controller (erc: true)");
    }
    for (const body::BirdBinding& b : rig.body.birds) {
      const int first = rig.birdAddress(0);
      if (b.unit < first || b.unit >= first + rig.flock->birds) {
        const auto bodyNode = yaml::Reader::get(root, "body");
        r.fail(bodyNode ? *bodyNode : root, "body.birds",
               "unit " + std::to_string(b.unit) + " is not a bird of the flock (FBB addresses " +
                   std::to_string(first) + ".." + std::to_string(first + rig.flock->birds - 1) +
                   ")");
        break;
      }
    }
  } else if (!rig.body.birds.empty() && yaml::Reader::get(root, "body")) {
    // Bindings without a flock are allowed (a rig of gloves only keeps the
    // default bindings harmlessly stale); nothing to check.
  }
  if (!r.ok()) return fail();
  rig.body.name = rig.name;
  rig.body.gloves.clear();
  for (const GloveSpec& g : rig.gloves) rig.body.gloves.push_back({g.side, g.sensors});
  rig.body.eyeTracker = rig.eye.has_value();
  if (!rig.flock) rig.body.birds.clear();
  *out = std::move(rig);
  return Status::ok();
}

RigFile thesisRig() {
  RigFile rig;
  rig.name = "thesis";
  rig.body = body::defaultRig();
  rig.body.name = rig.name;
  rig.flock = FlockSpec{};
  rig.gloves = {GloveSpec{body::Side::Left}, GloveSpec{body::Side::Right}};
  rig.eye = EyeSpec{};
  return rig;
}

}  // namespace director::rig
