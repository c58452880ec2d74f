// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements animation.hpp: The animation engine.
#include "core/creatures/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace director::creatures {

const CreatureState* AnimationFrame::creature(std::string_view name) const {
  for (const auto& c : creatures) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Animator::Animator(double rateHz) : rateHz_(rateHz), periodSeconds_(1.0 / rateHz) {}

void Animator::add(Creature& creature) {
  if (std::find(creatures_.begin(), creatures_.end(), &creature) == creatures_.end()) {
    creatures_.push_back(&creature);
  }
}

void Animator::remove(const Creature& creature) {
  std::erase(creatures_, &creature);
}

void Animator::start(Executor& executor, Instant first) {
  timer_ = std::make_unique<PeriodicTimer>(executor);
  timer_->startHz(first, rateHz_, [this](std::int64_t, Instant scheduled) { cycle(scheduled); });
}

void Animator::stop() {
  if (timer_) timer_->stop();
}

const AnimationFrame& Animator::cycle(Instant at) {
  const std::int64_t k = next_++;
  if (hook_) hook_(k, at);
  if (camera_.orbiting) {
    camera_.azimuthDeg =
        std::fmod(camera_.azimuthDeg + camera_.orbitDegPerS * periodSeconds_, 360.0);
  }
  frame_.cycle = k;
  frame_.at = at;
  frame_.camera = camera_;
  frame_.creatures.clear();
  for (Creature* c : creatures_) {
    c->cycle(k, periodSeconds_);
    frame_.creatures.push_back(c->state());
  }
  if (sink_) sink_(frame_);
  return frame_;
}

namespace {

void num(std::string& out, double v) {
  char buf[32];
  if (std::abs(v) < 5e-5) v = 0.0;  // no "-0.0000"
  std::snprintf(buf, sizeof buf, "%.4f", v);
  out += buf;
}

void vec(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  num(out, v.x());
  out += ',';
  num(out, v.y());
  out += ',';
  num(out, v.z());
  out += ']';
}

void quat(std::string& out, const Eigen::Quaterniond& q) {
  out += '[';
  num(out, q.w());
  out += ',';
  num(out, q.x());
  out += ',';
  num(out, q.y());
  out += ',';
  num(out, q.z());
  out += ']';
}

void str(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string frameToJson(const AnimationFrame& f) {
  std::string out;
  out.reserve(4096);
  out += "{\"cycle\":" + std::to_string(f.cycle) + ",\"t\":";
  char t[40];
  std::snprintf(t, sizeof t, "%.6f", toSeconds(f.at));
  out += t;
  out += ",\"camera\":{\"orbiting\":";
  out += f.camera.orbiting ? "true" : "false";
  out += ",\"azimuth\":";
  num(out, f.camera.azimuthDeg);
  out += ",\"elevation\":";
  num(out, f.camera.elevationDeg);
  out += ",\"distance\":";
  num(out, f.camera.distanceCm);
  out += ",\"target\":";
  vec(out, f.camera.targetCm);
  out += "},\"creatures\":[";
  for (std::size_t i = 0; i < f.creatures.size(); ++i) {
    const auto& c = f.creatures[i];
    if (i) out += ',';
    out += "{\"name\":";
    str(out, c.name);
    out += ",\"kind\":";
    str(out, c.kind);
    out += ",\"visible\":";
    out += c.visible ? "true" : "false";
    out += ",\"root\":{\"p\":";
    vec(out, c.rootCm);
    out += ",\"q\":";
    quat(out, c.rootOrientation);
    out += "},\"activity\":[";
    for (std::size_t a = 0; a < c.activity.size(); ++a) {
      if (a) out += ',';
      str(out, c.activity[a]);
    }
    out += "],\"segments\":[";
    for (std::size_t s = 0; s < c.segments.size(); ++s) {
      const auto& seg = c.segments[s];
      if (s) out += ',';
      out += "{\"name\":";
      str(out, seg.name);
      out += ",\"parent\":" + std::to_string(seg.parent) + ",\"joint\":";
      vec(out, seg.jointCm);
      out += ",\"end\":";
      vec(out, seg.endCm);
      out += ",\"q\":";
      quat(out, seg.orientation);
      out += ",\"scale\":";
      vec(out, seg.scale);
      out += ",\"color\":";
      num(out, seg.color);
      out += ",\"dofs\":{";
      for (std::size_t d = 0; d < seg.dofs.size(); ++d) {
        if (d) out += ',';
        str(out, seg.dofs[d].first);
        out += ':';
        num(out, seg.dofs[d].second);
      }
      out += "}}";
    }
    out += "]}";
  }
  out += "]}";
  return out;
}

}  // namespace director::creatures
