// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements script.hpp: Motion scripts.
#include "core/motion/script.hpp"

#include <algorithm>
#include <cmath>

#include "core/bms/recording.hpp"
#include "core/body/ranges.hpp"
#include "core/body/text.hpp"
#include "core/body/yaml_read.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/recorded_motion.hpp"

namespace director::motion {

using body::Dof;
using body::kDofCount;
namespace text = body::text;
namespace yaml = body::yaml;

namespace {

constexpr std::array<std::string_view, 6> kTorsoNames = {"torso.x",    "torso.y",     "torso.z",
                                                         "torso.roll", "torso.pitch", "torso.yaw"};
constexpr std::array<std::string_view, 4> kInterpolationNames = {"step", "linear", "smooth",
                                                                 "cubic"};
constexpr double kMaxFrequencyHz = 50.0;  // half the birds' 100 Hz rate

double raisedCosine(double x) {
  return 0.5 - 0.5 * std::cos(body::kPi * std::clamp(x, 0.0, 1.0));
}

// The range a channel's scripted (rest, key, hold) values must lie in.
body::Range channelRange(std::size_t c) {
  if (c < kDofCount) {
    const auto dof = static_cast<Dof>(c);
    body::Range r = body::dofRange(dof);
    if (dof == Dof::LeftShoulderElevation || dof == Dof::RightShoulderElevation) r.min = -60.0;
    return r;
  }
  if (c < kTorsoX + 3) return {-200.0, 200.0};
  return body::torsoEulerRange(c - kTorsoX - 3);
}

}  // namespace

std::string_view channelName(std::size_t c) {
  return c < kDofCount ? body::dofName(static_cast<Dof>(c)) : kTorsoNames[c - kDofCount];
}

std::optional<std::size_t> parseChannel(std::string_view name) {
  if (const auto d = body::parseDof(name)) return body::index(*d);
  for (std::size_t i = 0; i < kTorsoNames.size(); ++i) {
    if (kTorsoNames[i] == name) return kDofCount + i;
  }
  return std::nullopt;
}

std::string_view interpolationName(Interpolation i) {
  return kInterpolationNames[static_cast<std::size_t>(i)];
}

double Window::weight(double t) const {
  if (t < start || t > stop) return 0.0;
  double w = 1.0;
  if (rampIn > 0.0) w = std::min(w, raisedCosine((t - start) / rampIn));
  if (rampOut > 0.0 && std::isfinite(stop)) w = std::min(w, raisedCosine((stop - t) / rampOut));
  return w;
}

double KeyframeTrack::valueAt(double t) const {
  const auto& p = points;
  if (p.size() == 1) return p[0].second;
  const double t0 = p.front().first;
  const double tn = p.back().first;
  if (repeat && t > tn) t = t0 + std::fmod(t - t0, tn - t0);
  if (t <= t0) return p.front().second;
  if (t >= tn) return p.back().second;
  const auto next =
      std::upper_bound(p.begin(), p.end(), t, [](double v, const auto& k) { return v < k.first; });
  const std::size_t i = static_cast<std::size_t>(next - p.begin()) - 1;
  const double ta = p[i].first, tb = p[i + 1].first;
  const double va = p[i].second, vb = p[i + 1].second;
  const double h = tb - ta;
  const double s = (t - ta) / h;
  switch (interpolation) {
    case Interpolation::Step:
      return va;
    case Interpolation::Linear:
      return va + (vb - va) * s;
    case Interpolation::Smooth:
      return va + (vb - va) * s * s * (3.0 - 2.0 * s);
    case Interpolation::Cubic: {
      // Catmull-Rom on uneven spacing: tangents by central differences,
      // one-sided at the ends.
      auto tangent = [&](std::size_t k) {
        if (k == 0) return (p[1].second - p[0].second) / (p[1].first - p[0].first);
        if (k == p.size() - 1)
          return (p[k].second - p[k - 1].second) / (p[k].first - p[k - 1].first);
        return (p[k + 1].second - p[k - 1].second) / (p[k + 1].first - p[k - 1].first);
      };
      const double ma = tangent(i) * h, mb = tangent(i + 1) * h;
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * va + (s3 - 2 * s2 + s) * ma + (-2 * s3 + 3 * s2) * vb +
             (s3 - s2) * mb;
    }
  }
  return va;
}

double MotionScript::localTime(double seconds) const {
  if (loop) {
    if (const auto d = duration(); d && *d > 0) return std::fmod(std::max(seconds, 0.0), *d);
  }
  return seconds;
}

std::array<double, kChannelCount> MotionScript::channelsAt(double seconds) const {
  const double t = localTime(seconds);
  std::array<double, kChannelCount> v = rest;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (trackOf_[c] >= 0) v[c] = keyframes[static_cast<std::size_t>(trackOf_[c])].valueAt(t);
  }
  for (const Hold& h : holds) {
    const double w = h.window.weight(t);
    if (w <= 0.0) continue;
    for (const auto& [c, value] : h.values) v[c] += w * (value - v[c]);
  }
  for (const PeriodicTerm& p : periodic) {
    const double w = p.window.weight(t);
    if (w <= 0.0) continue;
    const double phase =
        2.0 * body::kPi * p.frequencyHz * (t - p.window.start) + body::degToRad(p.phaseDeg);
    v[p.channel] += w * p.amplitude * std::sin(phase);
  }
  return v;
}

Posture MotionScript::at(double seconds) const {
  const auto v = channelsAt(seconds);
  Posture p;
  std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(kDofCount), p.angleDeg.begin());
  p.torsoPositionCm = body::Vec3(v[kTorsoX], v[kTorsoX + 1], v[kTorsoX + 2]);
  p.torsoEulerDeg = body::Vec3(v[kTorsoX + 3], v[kTorsoX + 4], v[kTorsoX + 5]);
  return p;
}

bool MotionScript::eyeOpen(double seconds) const {
  const double t = localTime(seconds);
  for (const auto& [start, length] : blinks) {
    if (t >= start && t < start + length) return false;
  }
  return true;
}

void MotionScript::setKeyframes(KeyframeTrack track) {
  const std::size_t channel = track.channel;
  if (trackOf_[channel] >= 0) {
    keyframes[static_cast<std::size_t>(trackOf_[channel])] = std::move(track);
    return;
  }
  trackOf_[channel] = static_cast<int>(keyframes.size());
  keyframes.push_back(std::move(track));
}

std::optional<double> MotionScript::duration() const {
  if (explicitDuration) return explicitDuration;
  double end = 0.0;
  bool any = false;
  for (const KeyframeTrack& k : keyframes) {
    if (k.repeat) return std::nullopt;
    end = std::max(end, k.points.back().first);
    any = true;
  }
  for (const Hold& h : holds) {
    if (!std::isfinite(h.window.stop)) return std::nullopt;
    end = std::max(end, h.window.stop);
    any = true;
  }
  for (const PeriodicTerm& p : periodic) {
    if (!std::isfinite(p.window.stop)) return std::nullopt;
    end = std::max(end, p.window.stop);
    any = true;
  }
  for (const auto& [start, length] : blinks) end = std::max(end, start + length);
  if (!any) return std::nullopt;
  return end;
}

// --- Parsing -----------------------------------------------------------

class ScriptParser {
 public:
  explicit ScriptParser(int depth) : depth_(depth) {}

  Status parse(std::string_view source, MotionScript* out) {
    YAML::Node root;
    if (Status s = yaml::load(source, &root); !s) return s;
    if (!root.IsDefined() || root.IsNull())
      return {Errc::InvalidArgument, "motion script: the text is empty"};
    MotionScript m;
    m.trackOf_.fill(-1);
    read(root, m);
    if (!r_.ok()) return {Errc::InvalidArgument, "motion script: " + r_.error()};
    *out = std::move(m);
    return Status::ok();
  }

 private:
  void read(const YAML::Node& root, MotionScript& m) {
    if (!r_.onlyKeys(root, "",
                     {"name", "description", "duration", "loop", "subject", "rest", "keyframes",
                      "periodic", "holds", "gestures", "blinks", "noise", "check_ranges"})) {
      return;
    }
    r_.optString(root, "name", "", &m.name);
    r_.optString(root, "description", "", &m.description);
    r_.optBoolean(root, "check_ranges", "", &checkRanges_);
    if (const auto d = yaml::Reader::get(root, "duration")) {
      double v = 0;
      if (r_.numberIn(*d, "duration", 0.0, 1e7, &v)) m.explicitDuration = v;
    }
    r_.optBoolean(root, "loop", "", &m.loop);
    if (const auto s = yaml::Reader::get(root, "subject");
        s && r_.onlyKeys(*s, "subject", {"stature_cm"})) {
      if (const auto h = yaml::Reader::get(*s, "stature_cm")) {
        double v = 0;
        if (r_.numberIn(*h, "subject.stature_cm", 100.0, 230.0, &v)) m.statureCm = v;
      }
    }
    if (const auto n = yaml::Reader::get(root, "rest"); n && r_.ok()) readPose(*n, "rest", m.rest);
    if (const auto n = yaml::Reader::get(root, "keyframes"); n && r_.ok()) readKeyframes(*n, m);
    // A gesture imported into another script brings only its own terms, not
    // the gestures it imports itself (every built-in imports idle, which
    // would otherwise breathe twice).
    if (const auto n = yaml::Reader::get(root, "gestures"); n && r_.ok() && depth_ == 0)
      readGestures(*n, m);
    if (const auto n = yaml::Reader::get(root, "holds"); n && r_.ok()) readHolds(*n, m);
    if (const auto n = yaml::Reader::get(root, "periodic"); n && r_.ok()) readPeriodic(*n, m);
    if (const auto n = yaml::Reader::get(root, "blinks"); n && r_.ok()) readBlinks(*n, m);
    if (const auto n = yaml::Reader::get(root, "noise"); n && r_.ok()) readNoise(*n, m);
    if (r_.ok() && m.loop && !m.duration()) {
      r_.fail(root, "loop", "a script that never ends cannot loop: give it a duration");
    }
  }

  bool channel(const YAML::Node& node, const std::string& field, std::size_t* out) {
    std::string name;
    if (!r_.string(node, field, &name)) return false;
    const auto c = parseChannel(name);
    if (!c) {
      return r_.fail(node, field,
                     "unknown channel '" + name +
                         "' (a DOF such as left.elbow.flex, or torso.x/y/z/roll/pitch/yaw)");
    }
    *out = *c;
    return true;
  }

  bool value(const YAML::Node& node, const std::string& field, std::size_t c, double* out) {
    if (!r_.number(node, field, out)) return false;
    const body::Range range = channelRange(c);
    if (checkRanges_ && !range.contains(*out)) {
      return r_.fail(
          node, field,
          text::printf("%s is outside the range of %s, %s..%s (check_ranges: false allows it)",
                       text::number(*out).c_str(), std::string(channelName(c)).c_str(),
                       text::number(range.min).c_str(), text::number(range.max).c_str()));
    }
    return true;
  }

  void readPose(const YAML::Node& node, const std::string& field,
                std::array<double, kChannelCount>& pose) {
    if (!r_.isMap(node, field)) return;
    for (auto it = node.begin(); it != node.end() && r_.ok(); ++it) {
      std::size_t c = 0;
      if (!channel(it->first, field, &c)) return;
      value(it->second, field + "." + it->first.Scalar(), c, &pose[c]);
    }
  }

  bool window(const YAML::Node& node, const std::string& field, Window* w) {
    if (!r_.optNumberIn(node, "start", field, 0.0, 1e7, &w->start)) return false;
    if (const auto s = yaml::Reader::get(node, "stop")) {
      if (!r_.numberIn(*s, field + ".stop", 0.0, 1e7, &w->stop)) return false;
      if (w->stop <= w->start) return r_.fail(*s, field + ".stop", "must be after start");
    }
    if (!r_.optNumberIn(node, "ramp_in", field, 0.0, 1e7, &w->rampIn)) return false;
    if (!r_.optNumberIn(node, "ramp_out", field, 0.0, 1e7, &w->rampOut)) return false;
    if (std::isfinite(w->stop) && w->rampIn + w->rampOut > w->stop - w->start + 1e-9) {
      return r_.fail(node, field, "ramp_in + ramp_out is longer than stop - start");
    }
    return true;
  }

  void readKeyframes(const YAML::Node& node, MotionScript& m) {
    if (!r_.isSequence(node, "keyframes")) return;
    for (std::size_t i = 0; i < node.size() && r_.ok(); ++i) {
      const YAML::Node k = node[i];
      const std::string field = yaml::at("keyframes", i);
      if (!r_.onlyKeys(k, field, {"channel", "interpolation", "repeat", "points"})) return;
      KeyframeTrack track;
      YAML::Node n;
      if (!r_.require(k, "channel", field, &n) || !channel(n, field + ".channel", &track.channel))
        return;
      if (m.trackOf_[track.channel] >= 0) {
        r_.fail(n, field + ".channel", "this channel already has keyframes");
        return;
      }
      if (const auto interp = yaml::Reader::get(k, "interpolation")) {
        std::string name;
        if (!r_.string(*interp, field + ".interpolation", &name)) return;
        const auto it = std::find(kInterpolationNames.begin(), kInterpolationNames.end(), name);
        if (it == kInterpolationNames.end()) {
          r_.fail(*interp, field + ".interpolation", "expected step, linear, smooth or cubic");
          return;
        }
        track.interpolation = static_cast<Interpolation>(it - kInterpolationNames.begin());
      }
      if (!r_.optBoolean(k, "repeat", field, &track.repeat)) return;
      if (!r_.require(k, "points", field, &n) || !r_.isSequence(n, field + ".points")) return;
      if (n.size() == 0) {
        r_.fail(n, field + ".points", "expected at least one [t, value] point");
        return;
      }
      for (std::size_t j = 0; j < n.size(); ++j) {
        const YAML::Node p = n[j];
        const std::string pf = yaml::at(field + ".points", j);
        if (!p.IsSequence() || p.size() != 2) {
          r_.fail(p, pf, "expected [t, value]");
          return;
        }
        double t = 0, v = 0;
        if (!r_.numberIn(p[0], pf + "[0]", 0.0, 1e7, &t) ||
            !value(p[1], pf + "[1]", track.channel, &v))
          return;
        if (!track.points.empty() && t <= track.points.back().first) {
          r_.fail(p[0], pf + "[0]", "times must increase");
          return;
        }
        track.points.emplace_back(t, v);
      }
      if (track.repeat && track.points.size() < 2) {
        r_.fail(k, field + ".repeat", "a repeating track needs at least two points");
        return;
      }
      m.trackOf_[track.channel] = static_cast<int>(m.keyframes.size());
      m.keyframes.push_back(std::move(track));
    }
  }

  void readHolds(const YAML::Node& node, MotionScript& m) {
    if (!r_.isSequence(node, "holds")) return;
    for (std::size_t i = 0; i < node.size() && r_.ok(); ++i) {
      const YAML::Node h = node[i];
      const std::string field = yaml::at("holds", i);
      if (!r_.onlyKeys(h, field, {"start", "stop", "ramp_in", "ramp_out", "pose"})) return;
      Hold hold;
      if (!window(h, field, &hold.window)) return;
      YAML::Node pose;
      if (!r_.require(h, "pose", field, &pose) || !r_.isMap(pose, field + ".pose")) return;
      for (auto it = pose.begin(); it != pose.end() && r_.ok(); ++it) {
        std::size_t c = 0;
        double v = 0;
        if (!channel(it->first, field + ".pose", &c)) return;
        if (!value(it->second, field + ".pose." + it->first.Scalar(), c, &v)) return;
        hold.values.emplace_back(c, v);
      }
      m.holds.push_back(std::move(hold));
    }
  }

  void readPeriodic(const YAML::Node& node, MotionScript& m) {
    if (!r_.isSequence(node, "periodic")) return;
    for (std::size_t i = 0; i < node.size() && r_.ok(); ++i) {
      const YAML::Node p = node[i];
      const std::string field = yaml::at("periodic", i);
      if (!r_.onlyKeys(p, field,
                       {"channel", "frequency_hz", "amplitude", "phase_deg", "start", "stop",
                        "ramp_in", "ramp_out"})) {
        return;
      }
      PeriodicTerm term;
      YAML::Node n;
      if (!r_.require(p, "channel", field, &n) || !channel(n, field + ".channel", &term.channel))
        return;
      if (!r_.require(p, "frequency_hz", field, &n)) return;
      if (!r_.numberIn(n, field + ".frequency_hz", 1e-6, kMaxFrequencyHz, &term.frequencyHz))
        return;
      if (!r_.require(p, "amplitude", field, &n) ||
          !r_.numberIn(n, field + ".amplitude", -360.0, 360.0, &term.amplitude)) {
        return;
      }
      if (!r_.optNumber(p, "phase_deg", field, &term.phaseDeg)) return;
      if (!window(p, field, &term.window)) return;
      m.periodic.push_back(term);
    }
  }

  void readGestures(const YAML::Node& node, MotionScript& m) {
    if (!r_.isSequence(node, "gestures")) return;
    for (std::size_t i = 0; i < node.size() && r_.ok(); ++i) {
      const YAML::Node g = node[i];
      const std::string field = yaml::at("gestures", i);
      if (!r_.onlyKeys(g, field, {"name", "start", "duration", "speed", "amplitude", "ramp"}))
        return;
      YAML::Node n;
      std::string name;
      if (!r_.require(g, "name", field, &n) || !r_.string(n, field + ".name", &name)) return;
      const auto source = builtinScriptText(name);
      if (!source) {
        r_.fail(n, field + ".name",
                "no built-in gesture '" + name + "' (" + builtinScriptList() + ")");
        return;
      }
      MotionScript gesture;
      if (Status s = ScriptParser(depth_ + 1).parse(*source, &gesture); !s) {
        r_.fail(n, field + ".name", "built-in gesture does not parse: " + s.reason());
        return;
      }
      double start = 0, length = kForever, speed = 1, amplitude = 1, ramp = 0.3;
      if (!r_.optNumberIn(g, "start", field, 0.0, 1e7, &start)) return;
      if (const auto d = yaml::Reader::get(g, "duration")) {
        if (!r_.numberIn(*d, field + ".duration", 1e-3, 1e7, &length)) return;
      }
      if (!r_.optNumberIn(g, "speed", field, 0.05, 20.0, &speed)) return;
      if (!r_.optNumberIn(g, "amplitude", field, 0.0, 5.0, &amplitude)) return;
      if (!r_.optNumberIn(g, "ramp", field, 0.0, 1e7, &ramp)) return;
      const double end = start + length;
      // A window of the gesture (relative to its own start) placed at
      // [start, end]: ramps in with the gesture if it starts with it, ramps
      // out with the gesture if the gesture's end cuts it short.
      auto shifted = [&](const Window& w) {
        Window o;
        o.start = start + w.start;
        const double naturalStop = start + w.stop;
        o.stop = std::min(naturalStop, end);
        o.rampIn = w.start == 0.0 ? std::max(w.rampIn, ramp) : w.rampIn;
        o.rampOut = naturalStop > end ? ramp : w.rampOut;
        if (std::isfinite(o.stop)) {
          const double span = o.stop - o.start;
          const double total = o.rampIn + o.rampOut;
          if (total > span && total > 0) {
            o.rampIn *= span / total;
            o.rampOut *= span / total;
          }
        }
        return o;
      };
      // Its rest values (those it sets) become a hold over the whole gesture.
      Hold restHold;
      restHold.window = shifted(Window{});
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        if (gesture.rest[c] != 0.0) restHold.values.emplace_back(c, gesture.rest[c]);
      }
      if (!restHold.values.empty() && restHold.window.stop > restHold.window.start)
        m.holds.push_back(restHold);
      for (Hold h : gesture.holds) {
        h.window = shifted(h.window);
        if (h.window.stop > h.window.start) m.holds.push_back(std::move(h));
      }
      for (PeriodicTerm p : gesture.periodic) {
        p.window = shifted(p.window);
        p.frequencyHz *= speed;
        p.amplitude *= amplitude;
        if (p.window.stop > p.window.start) m.periodic.push_back(p);
      }
      if (!m.hasNoise && gesture.hasNoise) {
        m.noise = gesture.noise;
        m.hasNoise = true;
      }
    }
  }

  void readBlinks(const YAML::Node& node, MotionScript& m) {
    if (!r_.isSequence(node, "blinks")) return;
    for (std::size_t i = 0; i < node.size() && r_.ok(); ++i) {
      body::Vec2 b;
      if (!r_.vec2(node[i], yaml::at("blinks", i), &b)) return;
      if (b.x() < 0 || b.y() <= 0) {
        r_.fail(node[i], yaml::at("blinks", i), "expected [start >= 0, duration > 0]");
        return;
      }
      m.blinks.emplace_back(b.x(), b.y());
    }
  }

  void readNoise(const YAML::Node& node, MotionScript& m) {
    if (!r_.onlyKeys(node, "noise", {"seed", "bird", "glove", "eye"})) return;
    m.hasNoise = true;
    m.noise = NoiseSpec{};
    if (const auto s = yaml::Reader::get(node, "seed")) {
      long long seed = 0;
      if (!r_.integer(*s, "noise.seed", &seed)) return;
      m.noise.seed = static_cast<std::uint64_t>(seed);
    }
    if (const auto b = yaml::Reader::get(node, "bird");
        b &&
        r_.onlyKeys(*b, "noise.bird",
                    {"position_sigma_cm", "angle_sigma_deg", "spike_probability", "spike_cm"})) {
      r_.optNumberIn(*b, "position_sigma_cm", "noise.bird", 0.0, 100.0,
                     &m.noise.bird.positionSigmaCm);
      r_.optNumberIn(*b, "angle_sigma_deg", "noise.bird", 0.0, 90.0, &m.noise.bird.angleSigmaDeg);
      r_.optNumberIn(*b, "spike_probability", "noise.bird", 0.0, 1.0,
                     &m.noise.bird.spikeProbability);
      r_.optNumberIn(*b, "spike_cm", "noise.bird", 0.0, 500.0, &m.noise.bird.spikeCm);
    }
    if (const auto g = yaml::Reader::get(node, "glove");
        g && r_.ok() &&
        r_.onlyKeys(*g, "noise.glove", {"sigma_raw", "spike_probability", "spike_raw"})) {
      r_.optNumberIn(*g, "sigma_raw", "noise.glove", 0.0, 100.0, &m.noise.glove.sigmaRaw);
      r_.optNumberIn(*g, "spike_probability", "noise.glove", 0.0, 1.0,
                     &m.noise.glove.spikeProbability);
      r_.optNumberIn(*g, "spike_raw", "noise.glove", 0.0, 254.0, &m.noise.glove.spikeRaw);
    }
    if (const auto e = yaml::Reader::get(node, "eye");
        e && r_.ok() &&
        r_.onlyKeys(*e, "noise.eye", {"sigma_px", "blink_rate_hz", "blink_seconds"})) {
      r_.optNumberIn(*e, "sigma_px", "noise.eye", 0.0, 100.0, &m.noise.eye.sigmaPx);
      r_.optNumberIn(*e, "blink_rate_hz", "noise.eye", 0.0, 10.0, &m.noise.eye.blinkRateHz);
      r_.optNumberIn(*e, "blink_seconds", "noise.eye", 0.01, 5.0, &m.noise.eye.blinkSeconds);
    }
  }

  int depth_;
  bool checkRanges_ = true;
  yaml::Reader r_;
};

Status MotionScript::parse(std::string_view text, MotionScript* out) {
  if (text.starts_with(bms::kRecordingMagic)) {
    return scriptFromRecording(
        bytes::ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), out);
  }
  return ScriptParser(0).parse(text, out);
}

MotionScript idleMotion() {
  MotionScript m;
  // The built-in text is tested to parse (tests/core/motion).
  (void)MotionScript::parse(*builtinScriptText("idle"), &m);
  return m;
}

}  // namespace director::motion
