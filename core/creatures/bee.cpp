// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bee.hpp: The bee of 4.2.2.
#include "core/creatures/bee.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace director::creatures {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double lerp(double lo, double hi, double u) {
  return lo + u * (hi - lo);
}
unsigned bit(Bee::Channel c) {
  return 1u << c;
}

}  // namespace

Bee::Bee(BeeConfig config, std::string name) : config_(std::move(config)), name_(std::move(name)) {
  // Body along +X (tail to thorax); the body's DOFs are the attitude that
  // turn and shake add to the flight heading.
  body_ =
      h_.attach(makeSegment("body", -1, {0, 0, 0}, {6, 0, 0},
                            {{"yaw", Axis::Z, 1}, {"pitch", Axis::Y, -1}, {"roll", Axis::X, 1}}));
  head_ = h_.attach(makeSegment("head", body_, {6, 0, 0}, {3, 0, 0},
                                {{"pitch", Axis::Y, -1}, {"yaw", Axis::Z, 1}}));
  // Wings hinge on the thorax and flap about the body's long axis; a
  // positive flap raises either wing.
  wing_[0] =
      h_.attach(makeSegment("left.wing", body_, {3, 1.5, 1}, {0, 10, 0}, {{"flap", Axis::X, 1}}));
  wing_[1] = h_.attach(
      makeSegment("right.wing", body_, {3, -1.5, 1}, {0, -10, 0}, {{"flap", Axis::X, -1}}));
  apply();
}

Status Bee::execute(std::string_view line) {
  auto parsed = parseBeeCommand(line);
  if (!parsed.status) return parsed.status;
  if (!parsed.command) return Status::ok();
  return execute(*parsed.command);
}

void Bee::loadData(const std::string& channel, double rateHz, std::vector<double> samples) {
  if (samples.size() > config_.maxDataSamples) samples.resize(config_.maxDataSamples);
  data_[channel] = std::make_shared<const Track>(Track{rateHz, std::move(samples)});
}

void Bee::loadSegment(const segment::Segment& seg) {
  for (std::size_t d = 0; d < body::kDofCount; ++d) {
    const auto dof = static_cast<body::Dof>(d);
    auto u = seg.uniform(seg.seriesDeg(dof));
    if (u.samples.empty()) return;
    loadData(std::string(body::dofName(dof)), u.rateHz, std::move(u.samples));
  }
  for (const auto side : {segment::Side::Left, segment::Side::Right}) {
    auto u = seg.uniform(seg.seriesDeg(segment::JointPair::Finger, side));
    loadData(std::string(segment::pairChannelName(segment::JointPair::Finger, side)), u.rateHz,
             std::move(u.samples));
  }
}

Status Bee::execute(const BeeCommand& c) {
  const auto& v = c.values;
  const double n = static_cast<double>(c.repeat);
  const double holdS = toSeconds(config_.holdCycle);
  Program p;
  p.command = c;
  switch (c.verb) {
    case BeeVerb::Fly:
      p.duration = n / lerp(config_.minFlapHz, config_.maxFlapHz, v[1]);
      p.primary = bit(LeftWing) | bit(RightWing) | bit(Bounce) | bit(Forward);
      break;
    case BeeVerb::Bounce:
      p.duration = n / lerp(config_.minBounceHz, config_.maxBounceHz, v[0]);
      p.primary = bit(Bounce) | bit(Forward);
      p.fallback = bit(LeftWing) | bit(RightWing);
      break;
    case BeeVerb::Flap:
      p.duration = std::max(n / lerp(config_.minFlapHz, config_.maxFlapHz, v[1]),
                            n / lerp(config_.minFlapHz, config_.maxFlapHz, v[3]));
      p.primary = bit(LeftWing) | bit(RightWing);
      break;
    case BeeVerb::Hold:
      p.duration = n * holdS;
      if (c.target == "head") p.primary = bit(HeadPitch) | bit(HeadYaw);
      if (c.target == "wings") p.primary = bit(LeftWing) | bit(RightWing);
      if (c.target == "left-wing") p.primary = bit(LeftWing);
      if (c.target == "right-wing") p.primary = bit(RightWing);
      break;
    case BeeVerb::Puff:
      p.duration = n * holdS;
      p.primary = bit(Puff);
      break;
    case BeeVerb::Turn:
      p.duration = n * holdS;
      p.primary = bit(Attitude);
      break;
    case BeeVerb::Shake:
      p.duration = n / lerp(config_.minShakeHz, config_.maxShakeHz, v[0]);
      p.primary = bit(Shake);
      break;
    case BeeVerb::Control: {
      // Resolve the recorded channels for each driven bee channel.
      std::vector<Channel> targets;
      if (c.target == "wings") targets = {LeftWing, RightWing};
      if (c.target == "left-wing") targets = {LeftWing};
      if (c.target == "right-wing") targets = {RightWing};
      if (c.target == "head") targets = {HeadPitch};
      if (c.target == "bounce") targets = {Bounce};
      std::vector<std::string> left, right;
      if (const auto pair = segment::parseJointPair(c.source)) {
        left = {std::string(segment::pairChannelName(*pair, segment::Side::Left))};
        right = {std::string(segment::pairChannelName(*pair, segment::Side::Right))};
      } else {
        left = right = {c.source};
      }
      const auto present = [&](const std::vector<std::string>& names) {
        std::vector<std::string> out;
        for (const auto& name : names) {
          if (hasData(name)) out.push_back(name);
        }
        return out;
      };
      auto l = present(left), r = present(right);
      if (l.empty() && r.empty()) {
        std::string names = left[0] + (right[0] != left[0] ? " or " + right[0] : "");
        return {Errc::InvalidArgument,
                "control: no recorded data for " + names + " (send data lines first)"};
      }
      if (l.empty()) l = r;
      if (r.empty()) r = l;
      double longest = 0.0;
      for (const Channel t : targets) {
        std::vector<std::string> names = t == LeftWing ? l : t == RightWing ? r : l;
        if (t != LeftWing && t != RightWing && r != l)
          names.insert(names.end(), r.begin(), r.end());
        for (const auto& name : names) {
          const auto& track = data_.at(name);
          p.tracks[t].push_back(track);
          longest = std::max(longest, static_cast<double>(track->samples.size()) / track->rateHz);
        }
        p.sourceRange[t] = config_.ranges.channel(names.front()).value_or(JointRange{});
        p.primary |= bit(t);
      }
      p.duration = n * longest;
      break;
    }
    case BeeVerb::Stop:
    case BeeVerb::Quit:
      programs_.clear();
      attitudeBase_.setZero();
      if (c.verb == BeeVerb::Quit) quit_ = true;
      return Status::ok();
    case BeeVerb::Data:
      loadData(c.target, c.rateHz, c.values);
      return Status::ok();
    case BeeVerb::Frames:
      return {Errc::Unsupported, "frames: a server command (the in-process bee has no stream)"};
  }
  return start(std::move(p));
}

Status Bee::start(Program p) {
  p.id = nextId_++;
  p.startCycle = nextCycle_;
  // Replace programs whose every primary channel a newer program now owns.
  unsigned taken = p.primary;
  for (auto it = programs_.rbegin(); it != programs_.rend(); ++it) {
    const unsigned mine = it->primary;
    if ((mine & ~taken) == 0) it->primary = 0;  // marked for removal
    taken |= mine;
  }
  std::erase_if(programs_, [](const Program& q) { return q.primary == 0; });
  programs_.push_back(std::move(p));
  return Status::ok();
}

double Bee::controlValue(const Program& p, Channel c, double t) const {
  const auto& tracks = p.tracks[c];
  double sum = 0.0;
  for (const auto& track : tracks) {
    const auto& s = track->samples;
    if (s.empty()) continue;
    const double pass = static_cast<double>(s.size()) / track->rateHz;
    const double x = std::fmod(t, pass) * track->rateHz;
    const auto i = std::min(static_cast<std::size_t>(x), s.size() - 1);
    const std::size_t j = std::min(i + 1, s.size() - 1);
    const double frac = x - static_cast<double>(i);
    sum += p.sourceRange[c].normalise(s[i] + frac * (s[j] - s[i]));
  }
  const double u = tracks.empty() ? 0.5 : sum / static_cast<double>(tracks.size());
  switch (c) {
    case LeftWing:
    case RightWing:
      return lerp(-config_.wingMaxDeg, config_.wingMaxDeg, u);
    case HeadPitch:
      return lerp(-config_.headPitchDeg, config_.headPitchDeg, u);
    case Bounce:
      return u * config_.maxBounceCm;
    default:
      return 0.0;
  }
}

void Bee::sample(const Program& p, double t, BeePose& o) const {
  const auto& v = p.command.values;
  const double holdS = toSeconds(config_.holdCycle);
  switch (p.command.verb) {
    case BeeVerb::Fly: {
      // 3.3.2: bounce_ht, freq, flap_range (+ speed): one bounce per beat.
      const double f = lerp(config_.minFlapHz, config_.maxFlapHz, v[1]);
      const double phase = kTwoPi * f * t;
      o.wingDeg[0] = o.wingDeg[1] = v[2] * config_.wingMaxDeg * std::sin(phase);
      o.bounceCm = v[0] * config_.maxBounceCm * (1.0 - std::cos(phase)) / 2.0;
      o.forwardDegPerS = v[3] * config_.maxForwardDegPerS;
      break;
    }
    case BeeVerb::Bounce: {
      const double f = lerp(config_.minBounceHz, config_.maxBounceHz, v[0]);
      const double phase = kTwoPi * f * t;
      o.bounceCm = v[1] * config_.maxBounceCm * (1.0 - std::cos(phase)) / 2.0;
      o.forwardDegPerS = v[2] * config_.maxForwardDegPerS;
      o.wingDeg[0] = o.wingDeg[1] = v[3] * config_.wingMaxDeg * std::sin(phase);
      break;
    }
    case BeeVerb::Flap:
      for (int w = 0; w < 2; ++w) {
        const double f = lerp(config_.minFlapHz, config_.maxFlapHz, v[2 * w + 1]);
        const bool running = t < static_cast<double>(p.command.repeat) / f;
        o.wingDeg[w] = running ? v[2 * w] * config_.wingMaxDeg * std::sin(kTwoPi * f * t) : 0.0;
      }
      break;
    case BeeVerb::Hold:
      if (p.command.target == "head") {
        o.headPitchDeg = lerp(-config_.headPitchDeg, config_.headPitchDeg, v[0]);
        o.headYawDeg = lerp(-config_.headYawDeg, config_.headYawDeg, v[1]);
      } else {
        o.wingDeg[0] = o.wingDeg[1] = lerp(-config_.wingMaxDeg, config_.wingMaxDeg, v[0]);
      }
      break;
    case BeeVerb::Puff: {
      const double s = std::pow(std::sin(std::numbers::pi * t / holdS), 2);
      o.puff = {v[0] * config_.maxPuff * s, v[1] * config_.maxPuff * s};
      break;
    }
    case BeeVerb::Turn: {
      const double deg = v[0] * t / holdS;  // degrees per repeat (second)
      o.attitudeDeg.setZero();
      const int axis = p.command.target == "roll" ? 0 : p.command.target == "pitch" ? 1 : 2;
      o.attitudeDeg[axis] = deg;
      break;
    }
    case BeeVerb::Shake: {
      const double s = std::sin(kTwoPi * lerp(config_.minShakeHz, config_.maxShakeHz, v[0]) * t);
      o.attitudeDeg.x() = (1.0 - v[1]) * config_.shakeRollDeg * s;
      o.liftCm = v[1] * config_.shakeLiftCm * s;
      break;
    }
    case BeeVerb::Control:
      for (unsigned c = 0; c < kChannels; ++c) {
        if (p.tracks[c].empty()) continue;
        const double value = controlValue(p, static_cast<Channel>(c), t);
        if (c == LeftWing) o.wingDeg[0] = value;
        if (c == RightWing) o.wingDeg[1] = value;
        if (c == HeadPitch) o.headPitchDeg = value;
        if (c == Bounce) o.bounceCm = value;
      }
      break;
    default:
      break;
  }
}

void Bee::cycle(std::int64_t k, double dt) {
  nextCycle_ = k + 1;
  // Programs whose repeat count is done end before this cycle.
  std::erase_if(programs_, [&](const Program& p) {
    const double t = static_cast<double>(k - p.startCycle) * dt;
    if (t < p.duration - 1e-9) return false;
    if (p.command.verb == BeeVerb::Turn) {
      const int axis = p.command.target == "roll" ? 0 : p.command.target == "pitch" ? 1 : 2;
      attitudeBase_[axis] =
          std::fmod(attitudeBase_[axis] + p.command.values[0] * p.command.repeat, 360.0);
    }
    return true;
  });
  BeePose next;
  next.circleDeg = pose_.circleDeg;
  for (unsigned c = 0; c < kChannels; ++c) {
    const Program* owner = nullptr;
    for (auto it = programs_.rbegin(); it != programs_.rend() && !owner; ++it) {
      if (it->primary & (1u << c)) owner = &*it;
    }
    for (auto it = programs_.rbegin(); it != programs_.rend() && !owner; ++it) {
      if (it->fallback & (1u << c)) owner = &*it;
    }
    if (!owner) continue;  // rest
    BeePose o;
    sample(*owner, static_cast<double>(k - owner->startCycle) * dt, o);
    switch (static_cast<Channel>(c)) {
      case LeftWing:
        next.wingDeg[0] = o.wingDeg[0];
        break;
      case RightWing:
        next.wingDeg[1] = o.wingDeg[1];
        break;
      case Bounce:
        next.bounceCm = o.bounceCm;
        break;
      case Forward:
        next.forwardDegPerS = o.forwardDegPerS;
        break;
      case HeadPitch:
        next.headPitchDeg = o.headPitchDeg;
        break;
      case HeadYaw:
        next.headYawDeg = o.headYawDeg;
        break;
      case Attitude:
        next.attitudeDeg.y() = o.attitudeDeg.y();
        next.attitudeDeg.z() = o.attitudeDeg.z();
        next.attitudeDeg.x() += o.attitudeDeg.x();
        break;
      case Puff:
        next.puff = o.puff;
        break;
      case Shake:
        next.attitudeDeg.x() += o.attitudeDeg.x();
        next.liftCm = o.liftCm;
        break;
      case kChannels:
        break;
    }
  }
  next.circleDeg = std::fmod(next.circleDeg + next.forwardDegPerS * dt, 360.0);
  pose_ = next;
  apply();
}

void Bee::apply() {
  const Eigen::Vector3d att = attitudeBase_ + pose_.attitudeDeg;
  h_.updateJointAngles(body_, {att.z(), att.y(), att.x()});
  h_.segment(body_).scale = {1.0 + pose_.puff.y(), 1.0 + pose_.puff.y(), 1.0 + pose_.puff.x()};
  h_.updateJointAngles(head_, {pose_.headPitchDeg, pose_.headYawDeg});
  h_.updateJointAngles(wing_[0], {pose_.wingDeg[0]});
  h_.updateJointAngles(wing_[1], {pose_.wingDeg[1]});
  const double phi = pose_.circleDeg * std::numbers::pi / 180.0;
  h_.rootPose = Eigen::Isometry3d::Identity();
  h_.rootPose.translation() =
      config_.stageCenterCm + Eigen::Vector3d(config_.circleRadiusCm * std::cos(phi),
                                              config_.circleRadiusCm * std::sin(phi),
                                              config_.altitudeCm + pose_.bounceCm + pose_.liftCm);
  // Counter-clockwise around the circle: heading is the tangent.
  h_.rootPose.linear() = rotationAbout(Axis::Z, pose_.circleDeg + 90.0);
}

std::vector<ProgramInfo> Bee::programs() const {
  std::vector<ProgramInfo> out;
  for (const auto& p : programs_) out.push_back({p.id, p.command, p.startCycle, p.duration});
  return out;
}

CreatureState Bee::state() const {
  CreatureState s = describe(name_, "bee", h_);
  for (const auto& p : programs_) {
    s.activity.push_back(std::string(verbName(p.command.verb)) + "#" + std::to_string(p.id));
  }
  return s;
}

}  // namespace director::creatures
