// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements scenario_file.hpp: Scenario files (docs/scenarios.md).
#include "scenario/scenario_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/body/skeleton.hpp"
#include "core/body/text.hpp"
#include "core/body/yaml_read.hpp"
#include "rig/device_adapter.hpp"

namespace director::scenario {
namespace {

namespace yaml = body::yaml;
using yaml::Reader;

constexpr std::array<std::string_view, 9> kCheckNames{
    "rate", "loss", "latency", "recovery", "angles", "segment", "command", "commands", "line-budget"};


std::vector<std::string_view> lines(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i <= text.size()) {
    const auto nl = text.find('\n', i);
    out.push_back(text.substr(i, nl == std::string_view::npos ? std::string_view::npos : nl - i));
    if (nl == std::string_view::npos) break;
    i = nl + 1;
  }
  return out;
}

// The raw text of an inline map value, dedented, preceded by blank lines so
// that a parser of the embedded text reports the scenario's own line numbers.
TextRef inlineBlock(std::string_view text, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  const auto all = lines(text);
  TextRef ref;
  ref.firstLine = mark.line + 1;
  std::string out(static_cast<std::size_t>(mark.line), '\n');
  const auto column = static_cast<std::size_t>(std::max(0, mark.column));
  for (auto l = static_cast<std::size_t>(mark.line); l < all.size(); ++l) {
    std::string_view line = all[l];
    if (l == static_cast<std::size_t>(mark.line)) {
      out += std::string(line.substr(std::min(column, line.size()))) + "\n";
      continue;
    }
    const auto firstChar = line.find_first_not_of(" \t");
    if (firstChar == std::string_view::npos || line[firstChar] == '#') {
      out += "\n";
      continue;
    }
    if (firstChar < column) break;
    out += std::string(line.substr(column)) + "\n";
  }
  ref.text = std::move(out);
  return ref;
}

bool readTextRef(Reader& r, std::string_view text, const YAML::Node& node, std::string_view field,
                 TextRef* out) {
  if (node.IsScalar()) return r.string(node, field, &out->path);
  if (node.IsMap()) {
    *out = inlineBlock(text, node);
    return true;
  }
  return r.fail(node, field, "expected a file name or an inline map");
}

bool oneOf(Reader& r, const YAML::Node& node, std::string_view field,
           std::span<const std::string_view> names, std::string* out) {
  if (!r.string(node, field, out)) return false;
  if (std::find(names.begin(), names.end(), *out) != names.end()) return true;
  std::string list;
  for (auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  const std::string hint = body::text::closest(*out, names.data(), names.size());
  return r.fail(node, field,
                "unknown '" + *out + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                    "; expected one of " + list);
}

bool window(Reader& r, const YAML::Node& node, std::string_view field, double* from, double* to) {
  body::Vec2 v;
  if (!r.vec2(node, field, &v)) return false;
  if (v.x() > v.y()) return r.fail(node, field, "the window's start is after its end");
  *from = v.x();
  *to = v.y();
  return true;
}

bool readUtterance(Reader& r, const YAML::Node& node, const std::string& field,
                   std::string* transcriptLine) {
  double start = 0.0, end = 0.0;
  std::string words;
  if (node.IsSequence()) {
    if (node.size() != 3) return r.fail(node, field, "expected [START, END, \"words\"]");
    if (!r.number(node[0], field + "[0]", &start) || !r.number(node[1], field + "[1]", &end) ||
        !r.string(node[2], field + "[2]", &words))
      return false;
  } else {
    if (!r.onlyKeys(node, field, {"at", "end", "say"})) return false;
    YAML::Node n;
    if (!r.require(node, "at", field, &n) || !r.number(n, field + ".at", &start)) return false;
    end = start;
    if (!r.optNumber(node, "end", field, &end)) return false;
    if (!r.require(node, "say", field, &n) || !r.string(n, field + ".say", &words)) return false;
  }
  if (start < 0.0 || end < start) return r.fail(node, field, "expected 0 <= START <= END");
  if (words.find_first_not_of(" \t") == std::string::npos)
    return r.fail(node, field, "no words to say");
  if (words.find_first_of("\n#") != std::string::npos)
    return r.fail(node, field, "words may not hold a newline or '#'");
  *transcriptLine = body::text::printf("%.6f %.6f %s\n", start, end, words.c_str());
  return true;
}

// A fault: its kind from the one fault table (core/device/faults.hpp plus
// every device's own rows), its parameters checked against the kind's row.
bool readFault(Reader& r, const YAML::Node& node, const std::string& field, FaultSpec* f) {
  if (!r.onlyKeys(node, field,
                  {"at", "link", "device", "kind", "direction", "count", "index", "mask", "for",
                   "bird", "code", "label"}))
    return false;
  f->line = node.Mark().line + 1;
  YAML::Node n;
  double at = 0.0;
  if (!r.require(node, "at", field, &n) || !r.numberIn(n, field + ".at", 0.0, 1e6, &at))
    return false;
  f->fault.at = fromSeconds(at);
  const auto linkNode = Reader::get(node, "link");
  const auto deviceNode = Reader::get(node, "device");
  if (linkNode.has_value() == deviceNode.has_value())
    return r.fail(node, field, "name exactly one of 'link' (a line fault) or 'device' (a device fault)");
  if (linkNode && !r.string(*linkNode, field + ".link", &f->link)) return false;
  if (deviceNode && !r.string(*deviceNode, field + ".device", &f->device)) return false;
  const device::FaultTarget target =
      linkNode ? device::FaultTarget::Line : device::FaultTarget::Device;
  const std::vector<device::FaultKindInfo> own = rig::deviceFaultKinds();
  const std::vector<std::string_view> kinds = device::faultKindNames(target, own);
  if (!r.require(node, "kind", field, &n) || !oneOf(r, n, field + ".kind", kinds, &f->fault.kind))
    return false;
  const device::FaultKindInfo* info = device::findFaultKind(f->fault.kind, target, own);
  if (const auto d = Reader::get(node, "direction")) {
    std::string dir;
    if (!r.string(*d, field + ".direction", &dir)) return false;
    if (!linkNode) return r.fail(*d, field + ".direction", "only a line fault has a direction");
    if (dir == "device-to-host")
      f->direction = link::Direction::DeviceToHost;
    else if (dir == "host-to-device")
      f->direction = link::Direction::HostToDevice;
    else
      return r.fail(*d, field + ".direction", "expected device-to-host or host-to-device");
  }
  auto whole = [&](std::string_view key, long long max, std::optional<std::uint32_t>* out) {
    const auto v = Reader::get(node, key);
    if (!v) return true;
    long long value = 0;
    const std::string k = field + "." + std::string(key);
    if (!r.integer(*v, k, &value)) return false;
    if (value < 0 || value > max) return r.fail(*v, k, "expected 0.." + std::to_string(max));
    *out = static_cast<std::uint32_t>(value);
    return true;
  };
  std::optional<std::uint32_t> mask, bird;
  if (!whole("count", 100000, &f->fault.count) || !whole("index", 100000, &f->fault.index) ||
      !whole("mask", 255, &mask) || !whole("bird", 30, &bird) ||
      !whole("code", 255, &f->fault.code))
    return false;
  if (mask) f->fault.mask = static_cast<std::uint8_t>(*mask);
  if (bird) f->fault.bird = static_cast<int>(*bird);
  if (Reader::get(node, "for")) {
    double seconds = 0.0;
    if (!r.optNumberIn(node, "for", field, 0.0, 3600.0, &seconds)) return false;
    f->fault.duration = fromSeconds(seconds);
  } else if (info->params & device::kParamFor) {
    f->fault.duration = std::chrono::seconds(1);
  }
  if (Status s = device::checkFault(f->fault, *info); !s) return r.fail(node, field, s.reason());
  if (!r.optString(node, "label", field, &f->label)) return false;
  if (f->label.empty())
    f->label = body::text::printf("%s on %s at %g s", f->fault.kind.c_str(),
                                  (f->link.empty() ? f->device : f->link).c_str(), at);
  return true;
}

bool readCheck(Reader& r, const YAML::Node& item, const std::string& field, CheckSpec* c) {
  if (!item.IsMap() || item.size() != 1)
    return r.fail(item, field, "expected one check: '- rate: {...}', '- loss: {...}', ...");
  const YAML::Node key = item.begin()->first;
  const YAML::Node body = item.begin()->second;
  std::string name;
  if (!oneOf(r, key, field, kCheckNames, &name)) return false;
  c->kind = static_cast<CheckKind>(
      std::find(kCheckNames.begin(), kCheckNames.end(), name) - kCheckNames.begin());
  c->line = item.Mark().line + 1;
  const std::string f = field + "." + name;
  const bool empty = body.IsNull();
  if (!empty && c->kind != CheckKind::Commands && !r.isMap(body, f)) return false;
  switch (c->kind) {
    case CheckKind::Rate:
      if (empty) return true;
      return r.onlyKeys(body, f, {"device", "tolerance"}) &&
             r.optString(body, "device", f, &c->device) &&
             r.optNumberIn(body, "tolerance", f, 0.0, 1.0, &c->tolerance);
    case CheckKind::Loss:
      if (empty) return true;
      return r.onlyKeys(body, f, {"device"}) && r.optString(body, "device", f, &c->device);
    case CheckKind::Recovery:
      if (empty) return true;
      return r.onlyKeys(body, f, {"device", "max_s"}) &&
             r.optString(body, "device", f, &c->device) &&
             r.optNumberIn(body, "max_s", f, 0.0, 3600.0, &c->maxSeconds);
    case CheckKind::Latency: {
      YAML::Node n;
      if (empty) return r.fail(body, f, "expected {stage, p, max_ms}");
      if (!r.onlyKeys(body, f, {"device", "stage", "p", "max_ms"}) ||
          !r.optString(body, "device", f, &c->device) ||
          !r.optString(body, "stage", f, &c->stage) ||
          !r.optNumberIn(body, "p", f, 0.0, 100.0, &c->percentile) ||
          !r.require(body, "max_ms", f, &n) ||
          !r.numberIn(n, f + ".max_ms", 0.0, 1e6, &c->maxMs))
        return false;
      static constexpr std::array<std::string_view, 7> stages{
          "wire", "decode", "model", "client", "end-to-end", "device-to-decoded", "interval"};
      if (std::find(stages.begin(), stages.end(), c->stage) == stages.end()) {
        const auto at = *Reader::get(body, "stage");
        std::string dummy;
        return oneOf(r, at, f + ".stage", stages, &dummy);
      }
      return true;
    }
    case CheckKind::Angles: {
      if (empty) return true;
      if (!r.onlyKeys(body, f, {"max_error_deg", "dofs"}) ||
          !r.optNumberIn(body, "max_error_deg", f, 0.0, 360.0, &c->maxErrorDeg))
        return false;
      if (const auto d = Reader::get(body, "dofs")) {
        if (!r.isSequence(*d, f + ".dofs")) return false;
        for (std::size_t i = 0; i < d->size(); ++i) {
          std::string dof;
          const YAML::Node n = (*d)[i];
          if (!r.string(n, yaml::at(f + ".dofs", i), &dof)) return false;
          if (!body::parseDof(dof)) return r.fail(n, yaml::at(f + ".dofs", i), "unknown DOF '" + dof + "'");
          c->dofs.push_back(dof);
        }
      }
      return true;
    }
    case CheckKind::Segment: {
      YAML::Node n;
      std::string pair;
      if (empty) return r.fail(body, f, "expected {pair, start: [FROM, TO]}");
      if (!r.onlyKeys(body, f, {"pair", "start", "min_length_s"}) ||
          !r.require(body, "pair", f, &n) || !r.string(n, f + ".pair", &pair))
        return false;
      const auto p = segment::parseJointPair(pair);
      if (!p) return r.fail(n, f + ".pair", "expected shoulder, elbow, wrist or finger");
      c->pair = *p;
      return r.require(body, "start", f, &n) &&
             window(r, n, f + ".start", &c->fromSeconds, &c->toSeconds) &&
             r.optNumberIn(body, "min_length_s", f, 0.0, 3600.0, &c->minLengthSeconds);
    }
    case CheckKind::Command: {
      YAML::Node n;
      if (empty) return r.fail(body, f, "expected {send, within: [FROM, TO]}");
      return r.onlyKeys(body, f, {"send", "within"}) && r.require(body, "send", f, &n) &&
             r.string(n, f + ".send", &c->send) && r.require(body, "within", f, &n) &&
             window(r, n, f + ".within", &c->fromSeconds, &c->toSeconds);
    }
    case CheckKind::Commands: {
      if (!r.isSequence(body, f)) return false;
      for (std::size_t i = 0; i < body.size(); ++i) {
        std::string line;
        if (!r.string(body[i], yaml::at(f, i), &line)) return false;
        c->sends.push_back(line);
      }
      return true;
    }
    case CheckKind::LineBudget: {
      YAML::Node n;
      std::string expect;
      static constexpr std::array<std::string_view, 2> values{"ok", "exceeded"};
      if (empty) return r.fail(body, f, "expected {expect: ok|exceeded}");
      if (!r.onlyKeys(body, f, {"expect"}) || !r.require(body, "expect", f, &n) ||
          !oneOf(r, n, f + ".expect", values, &expect))
        return false;
      c->budgetExceeded = expect == "exceeded";
      return true;
    }
  }
  return true;
}

std::string stem(std::string_view fileName) {
  auto slash = fileName.find_last_of('/');
  std::string_view base = slash == std::string_view::npos ? fileName : fileName.substr(slash + 1);
  const auto dot = base.rfind('.');
  return std::string(dot == std::string_view::npos ? base : base.substr(0, dot));
}

}  // namespace

std::string_view checkKindName(CheckKind kind) {
  return kCheckNames[static_cast<std::size_t>(kind)];
}

const device::FaultKindInfo* FaultSpec::kindInfo() const {
  static const std::vector<device::FaultKindInfo> own = rig::deviceFaultKinds();
  return device::findFaultKind(
      fault.kind, isLineFault() ? device::FaultTarget::Line : device::FaultTarget::Device, own);
}

Status parseScenario(std::string_view text, std::string_view fileName, Scenario* out) {
  const std::string prefix = std::string(fileName) + ": ";
  YAML::Node root;
  if (const Status s = yaml::load(text, &root); !s)
    return {Errc::InvalidArgument, prefix + s.reason()};
  Scenario sc;
  sc.fileName = std::string(fileName);
  sc.name = stem(fileName);
  Reader r;
  const auto done = [&]() -> Status {
    if (!r.ok()) return {Errc::InvalidArgument, prefix + r.error()};
    *out = std::move(sc);
    return Status::ok();
  };
  if (!r.onlyKeys(root, "",
                  {"name", "description", "rig", "subject", "motion", "utterances", "transcript", "speech",
                   "recognition_latency_ms", "bee_mode", "faults", "duration_s", "seed", "noise",
                   "assertions"}))
    return done();
  r.optString(root, "name", "name", &sc.name);
  r.optString(root, "description", "description", &sc.description);
  YAML::Node n;
  if (r.require(root, "rig", "", &n)) readTextRef(r, text, n, "rig", &sc.rig);
  if (const auto s = Reader::get(root, "subject"); s && r.onlyKeys(*s, "subject", {"stature_cm", "calibration"})) {
    double stature = 0.0;
    if (Reader::get(*s, "stature_cm") &&
        r.numberIn(*Reader::get(*s, "stature_cm"), "subject.stature_cm", 100.0, 230.0, &stature))
      sc.subject.statureCm = stature;
    if (const auto c = Reader::get(*s, "calibration"))
      r.string(*c, "subject.calibration", &sc.subject.calibration.path);
  }
  if (const auto m = Reader::get(root, "motion")) {
    if (m->IsScalar()) {
      std::string name;
      r.string(*m, "motion", &name);
      // A name with a '.' or '/' is a file; anything else a built-in.
      if (name.find_first_of("./") != std::string::npos)
        sc.motion.script.path = name;
      else
        sc.motion.builtin = name;
    } else {
      readTextRef(r, text, *m, "motion", &sc.motion.script);
    }
  }
  if (const auto t = Reader::get(root, "transcript")) r.string(*t, "transcript", &sc.transcript.path);
  if (const auto sp = Reader::get(root, "speech")) {
    if (r.onlyKeys(*sp, "speech", {"audio"})) {
      if (const auto a = Reader::get(*sp, "audio")) r.string(*a, "speech.audio", &sc.speechAudio);
      if (r.ok() && sc.speechAudio.empty()) r.fail(*sp, "speech", "needs 'audio: FILE'");
    }
  }
  if (const auto u = Reader::get(root, "utterances"); u && r.isSequence(*u, "utterances")) {
    std::string transcript;
    for (std::size_t i = 0; i < u->size() && r.ok(); ++i) {
      std::string line;
      if (readUtterance(r, (*u)[i], yaml::at("utterances", i), &line)) transcript += line;
    }
    if (r.ok()) {
      Status status;
      sc.utterances = control::parseTranscript(transcript, status);
      if (!status) r.fail(*u, "utterances", status.reason());
    }
  }
  double latencyMs = 300.0;
  if (r.optNumberIn(root, "recognition_latency_ms", "recognition_latency_ms", 0.0, 10000.0,
                    &latencyMs))
    sc.recognitionLatencySeconds = latencyMs / 1000.0;
  r.optBoolean(root, "bee_mode", "bee_mode", &sc.beeMode);
  r.optBoolean(root, "noise", "noise", &sc.noise);
  if (r.require(root, "duration_s", "", &n)) r.numberIn(n, "duration_s", 0.001, 86400.0, &sc.durationSeconds);
  if (const auto s = Reader::get(root, "seed")) {
    long long seed = 0;
    if (r.integer(*s, "seed", &seed)) {
      if (seed < 0)
        r.fail(*s, "seed", "expected a non-negative integer");
      else
        sc.seed = static_cast<std::uint64_t>(seed);
    }
  }
  if (const auto f = Reader::get(root, "faults"); f && r.isSequence(*f, "faults")) {
    for (std::size_t i = 0; i < f->size() && r.ok(); ++i) {
      FaultSpec fault;
      if (readFault(r, (*f)[i], yaml::at("faults", i), &fault)) {
        if (toSeconds(fault.fault.at) > sc.durationSeconds)
          r.fail((*f)[i], yaml::at("faults", i), "fires after the end of the run (duration_s)");
        sc.faults.push_back(std::move(fault));
      }
    }
  }
  if (const auto a = Reader::get(root, "assertions"); a && r.isSequence(*a, "assertions")) {
    for (std::size_t i = 0; i < a->size() && r.ok(); ++i) {
      CheckSpec check;
      if (readCheck(r, (*a)[i], yaml::at("assertions", i), &check)) sc.checks.push_back(check);
    }
  }
  if (r.ok() && !sc.transcript.path.empty() && !sc.utterances.empty())
    r.fail(root, "utterances", "give either 'utterances' or 'transcript', not both");
  if (r.ok() && !sc.speechAudio.empty() && (!sc.transcript.path.empty() || !sc.utterances.empty()))
    r.fail(root, "speech", "give one of 'utterances', 'transcript' and 'speech'");
  return done();
}

}  // namespace director::scenario
