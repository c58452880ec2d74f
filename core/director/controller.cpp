// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements controller.hpp: The master controller (4.1, 4.2.3).
#include "core/director/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace director::control {
namespace {

using creatures::BeeCommand;
using creatures::BeeVerb;
using creatures::formatNumber;
using segment::JointPair;
using segment::Side;

std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string jsonSeconds(Instant t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6f", toSeconds(t));
  return buf;
}

/// Rounds a normalised value to three decimals for a readable command line.
double tidy(double u) {
  return std::round(std::clamp(u, 0.0, 1.0) * 1000.0) / 1000.0;
}

}  // namespace

std::string_view decisionKindName(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::Command:
      return "command";
    case DecisionKind::Waiting:
      return "waiting";
    case DecisionKind::Fused:
      return "fused";
    case DecisionKind::NoGesture:
      return "no-gesture";
    case DecisionKind::GestureIgnored:
      return "gesture-ignored";
    case DecisionKind::Unknown:
      return "unknown";
    case DecisionKind::Ignored:
      return "ignored";
  }
  return "command";
}

std::string decisionToJson(const Decision& d) {
  std::string out = "{\"index\":" + std::to_string(d.index) + ",\"t\":" + jsonSeconds(d.at) +
                    ",\"kind\":" + jsonString(decisionKindName(d.kind)) +
                    ",\"rule\":" + jsonString(d.rule);
  if (d.utterance) {
    out += ",\"utterance\":{\"text\":" + jsonString(d.utterance->text()) +
           ",\"start\":" + jsonSeconds(d.utterance->start) +
           ",\"end\":" + jsonSeconds(d.utterance->end) + "}";
  }
  if (d.spoken) {
    out += ",\"spoken\":{\"text\":" + jsonString(d.spoken->text()) +
           ",\"start\":" + jsonSeconds(d.spoken->start) + ",\"end\":" + jsonSeconds(d.spoken->end) +
           "}";
  }
  if (d.segment) {
    char peak[32];
    std::snprintf(peak, sizeof peak, "%.3f", d.segment->peakEnergy);
    out += ",\"segment\":{\"id\":" + std::to_string(d.segment->id) +
           ",\"pair\":" + jsonString(segment::jointPairName(d.segment->pair)) +
           ",\"start\":" + jsonSeconds(d.segment->start) +
           ",\"end\":" + jsonSeconds(d.segment->end) + ",\"peak\":" + peak +
           ",\"samples\":" + std::to_string(d.segment->samples) + "}";
  }
  out += ",\"sent\":[";
  for (std::size_t i = 0; i < d.sent.size(); ++i) out += (i ? "," : "") + jsonString(d.sent[i]);
  out += "],\"replies\":[";
  for (std::size_t i = 0; i < d.replies.size(); ++i)
    out += (i ? "," : "") + jsonString(d.replies[i]);
  out +=
      "],\"data_lines\":" + std::to_string(d.dataLines) + ",\"note\":" + jsonString(d.note) + "}";
  return out;
}

MasterController::MasterController(Executor& executor, BeeLink& bee, ControllerConfig config)
    : executor_(executor),
      bee_(bee),
      config_(std::move(config)),
      grammar_(commandGrammar()),
      segmenter_(config_.segmenter),
      bcs_(config_.body),
      playbackBcs_(config_.body),
      body_(std::make_unique<creatures::GBody>("gbody")),
      vertical_(config_.vertical),
      pendingTimer_(executor) {
  mode_ = config_.startInBeeMode ? Mode::Bee : Mode::Body;
  body_->setVisible(mode_ == Mode::Body);
  body_->hierarchy().rootPose.translation() = config_.body.placementCm;
  segmenter_.setListener({
      .opened = {},
      .kept = [this](const segment::Segment& s) { onSegmentKept(s); },
      // A short burst may be what a waiting rule was holding out for.
      .discarded =
          [this](const segment::Segment&) {
            executor_.post([this] {
              if (pending_) tryFuse(executor_.now() >= pending_->windowEnd);
            });
          },
  });
  vertical_.setListener({
      .kept =
          [this](const segment::VerticalSegment& v) {
            verticalMemory_.push_back({v, false});
            while (verticalMemory_.size() > 1 &&
                   v.end - verticalMemory_.front().segment.end > config_.segmentMemory) {
              verticalMemory_.pop_front();
            }
            if (pending_) tryFuse(executor_.now() >= pending_->windowEnd);
          },
      .discarded = {},
  });
  installRules();
}

MasterController::~MasterController() {
  if (animator_) {
    animator_->remove(*body_);
    if (partner_) animator_->remove(*partner_);
    animator_->setCycleHook({});
  }
}

void MasterController::addRule(std::string name, std::string_view pattern, std::optional<Mode> mode,
                               Handler handler) {
  grammar_.add(name, pattern);
  if (handler) rules_[name] = Rule{mode, std::move(handler)};
}

void MasterController::bind(std::string_view name, Handler handler) {
  for (const auto& c : commandTable()) {
    if (c.rule == name) {
      rules_[std::string(name)] = Rule{c.mode, std::move(handler)};
      return;
    }
  }
}

std::vector<std::string> MasterController::sendLines(const std::vector<std::string>& lines,
                                                     std::vector<std::string>& replies) {
  std::vector<std::string> sent;
  for (const auto& line : lines) {
    const Status s = bee_.send(line);
    if (line.rfind("data ", 0) == 0) {
      if (!s) replies.push_back(s.toString());
      continue;
    }
    sent.push_back(line);
    replies.push_back(s ? "ok" : s.toString());
  }
  return sent;
}

const Decision& MasterController::decide(DecisionKind kind, std::string rule, const Utterance* u,
                                         std::string note, const std::vector<std::string>& lines,
                                         std::optional<SegmentSummary> segment,
                                         const Utterance* spoken) {
  Decision d;
  d.index = decisions_.size() + 1;
  d.at = executor_.now();
  d.kind = kind;
  d.rule = std::move(rule);
  if (u) d.utterance = *u;
  if (spoken) d.spoken = *spoken;
  d.note = std::move(note);
  d.segment = segment;
  d.dataLines = static_cast<std::size_t>(std::count_if(
      lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("data ", 0) == 0; }));
  d.sent = sendLines(lines, d.replies);
  // The command history (chapter 5.3): the motor commands that went out.
  HistoryEntry h{d.at, d.rule, {}};
  for (std::size_t i = 0; i < d.sent.size(); ++i) {
    if (d.replies[i] != "ok") continue;
    if (auto p = creatures::parseBeeCommand(d.sent[i]); p.command) h.commands.push_back(*p.command);
  }
  if (!h.commands.empty()) history_.push_back(std::move(h));
  decisions_.push_back(std::move(d));
  if (decisionSink_) decisionSink_(decisions_.back());
  return decisions_.back();
}

void MasterController::listen(SpeechSource& source) {
  source.setHandler([this](const Utterance& u) { onUtterance(u); });
}

void MasterController::attach(creatures::Animator& animator) {
  animator_ = &animator;
  animator.add(*body_);
  if (partner_) animator.add(*partner_);
  animator.setCycleHook([this](std::int64_t k, Instant at) { cycle(k, at); });
}

void MasterController::onBodyFrame(const body::BodyFrame& frame) {
  const auto& energy = segmenter_.push(frame);
  vertical_.push(frame);
  recent_.push_back(frame);
  while (recent_.size() > 1 &&
         frame.updatedAt - recent_.front().updatedAt > std::chrono::seconds(10)) {
    recent_.pop_front();
  }
  if (recording_) {
    recording_->frames.push_back(frame);
    if (recording_->length() >= config_.maxRecording) finishRecording(nullptr);
  }
  if (mapping_ && !playback_) bcs_.map(frame, *body_);
  if (colorMap_) paintEnergy(energy);
}

void MasterController::paintEnergy(const segment::EnergySample& e) {
  // Color motion map (Table 4.1; DataView of 3.4.2): red intensity of each
  // segment = its side's filtered stream / threshold (1 = one side alone
  // carries the energy that triggers the segmenter).
  const double t = segmenter_.config().thresholdValue();
  for (int s = 0; s < 2; ++s) {
    const auto i = static_cast<std::size_t>(s);
    const auto at = [&](JointPair p) {
      return e.channelFiltered[static_cast<std::size_t>(p)][i] / t;
    };
    body_->setColor(body_->upperArm[i], at(JointPair::Shoulder));
    body_->setColor(body_->forearm[i], at(JointPair::Elbow));
    body_->setColor(body_->hand[i], at(JointPair::Wrist) + at(JointPair::Finger));
    body_->setColor(body_->thumb[i], at(JointPair::Finger));
    body_->setColor(body_->thumbTip[i], at(JointPair::Finger));
  }
}

void MasterController::cycle(std::int64_t, Instant at) {
  if (playback_ && saved_ && !saved_->frames.empty()) {
    const Duration off = at - *playback_;
    if (off > saved_->length()) {
      playback_.reset();
    } else {
      playbackBcs_.map(saved_->at(off), *body_);
    }
  }
  if (partnerStart_ && partner_ && saved_ && !saved_->frames.empty()) {
    const Duration len = saved_->length();
    Duration off = at - *partnerStart_;
    if (len > Duration::zero()) off = off % len;
    partnerBcs_->map(saved_->at(off), *partner_);
  }
  std::vector<std::string> activity;
  if (playback_)
    activity.push_back("playback");
  else if (mapping_)
    activity.push_back("map:" + std::string(creatures::mapModeName(bcs_.mode())));
  if (colorMap_) activity.push_back("color");
  if (recording_) activity.push_back("recording");
  body_->setActivity(std::move(activity));
  if (partner_)
    partner_->setActivity(partnerStart_ ? std::vector<std::string>{"playback:loop"}
                                        : std::vector<std::string>{});
}

Utterance MasterController::spokenWords(const Utterance& u, const GrammarMatch& m) {
  Utterance out;
  for (std::size_t i = m.first; i < m.first + m.count && i < u.words.size(); ++i)
    out.words.push_back(u.words[i]);
  if (out.words.empty()) return u;
  out.start = out.words.front().start;
  out.end = out.words.back().end;
  return out;
}

void MasterController::onUtterance(const Utterance& u) {
  std::vector<std::string> raw;
  for (const auto& w : u.words) raw.push_back(w.text);
  const auto norm = normalise(raw);
  auto matches = grammar_.spot(norm.words);
  if (matches.empty()) {
    decide(DecisionKind::Unknown, "", &u, "no command spotted; ignored");
    return;
  }
  for (auto& match : matches) {
    // Back to the utterance's own word indices (fillers were dropped).
    const std::size_t last = norm.source[match.first + match.count - 1];
    match.first = norm.source[match.first];
    match.count = last - match.first + 1;
    const auto it = rules_.find(match.rule);
    if (it == rules_.end()) continue;
    if (it->second.mode && *it->second.mode != mode_) {
      const Utterance spoken = spokenWords(u, match);
      decide(DecisionKind::Ignored, match.rule, &u,
             mode_ == Mode::Body ? "a bee command in body mode: say 'direct a bee' first"
                                 : "a body command in bee mode: say 'map the body' first",
             {}, std::nullopt, &spoken);
      continue;
    }
    it->second.handler(u, match);
  }
}

void MasterController::onSegmentKept(const segment::Segment& s) {
  if (segmentSink_) segmentSink_(s);
  Remembered r;
  r.segment = s;
  r.expiry = std::make_unique<Timer>(executor_);
  const std::uint64_t id = s.id;
  r.expiry->armAt(std::max(executor_.now(), s.end + config_.segmentMemory), [this, id] {
    const auto it = std::find_if(memory_.begin(), memory_.end(),
                                 [id](const Remembered& m) { return m.segment.id == id; });
    if (it == memory_.end()) return;
    if (!it->claimed) {
      const auto& g = it->segment;
      decide(DecisionKind::GestureIgnored, "", nullptr,
             "a gesture with no co-occurring speech does nothing", {},
             SegmentSummary{g.id, g.pair, g.start, g.end, g.peakEnergy, g.size()});
    }
    memory_.erase(it);
  });
  memory_.push_back(std::move(r));
  if (pending_) tryFuse(executor_.now() >= pending_->windowEnd);
}

void MasterController::holdPosture(const Utterance& u, const GrammarMatch& m) {
  // Chapter 5.2: a static posture held over the utterance becomes a hold.
  const std::string part = m.slots.count("part") ? m.slots.at("part") : "";
  std::vector<const body::BodyFrame*> frames;
  for (const auto& f : recent_) {
    if (f.updatedAt >= u.start && f.updatedAt <= u.end) frames.push_back(&f);
  }
  if (frames.empty() && !recent_.empty()) frames.push_back(&recent_.back());
  if (frames.empty()) {
    decide(DecisionKind::Ignored, "hold like this", &u, "no body data to read a posture from");
    return;
  }
  const auto mean = [&](body::Dof d) {
    double sum = 0.0;
    for (const auto* f : frames) sum += f->angle(d);
    return sum / static_cast<double>(frames.size());
  };
  const auto& ranges = config_.body.ranges;
  std::string line, note;
  char buf[96];
  if (part == "head") {
    const double elev = mean(body::Dof::NeckElevation), twist = mean(body::Dof::NeckTwist);
    // Bee head pitch up = neck elevation up; bee yaw left = neck twist left (−).
    const double p = tidy(ranges.range(body::Dof::NeckElevation).normalise(elev));
    const double y = tidy(1.0 - ranges.range(body::Dof::NeckTwist).normalise(twist));
    line = "hold " + std::to_string(config_.holdRepeat) + " head " + formatNumber(p) + " " +
           formatNumber(y);
    std::snprintf(buf, sizeof buf, "posture: neck elevation %.1f°, twist %.1f°", elev, twist);
    note = buf;
  } else if (part == "wings" || part == "wing" || part == "arms") {
    const double e =
        (mean(body::Dof::LeftShoulderElevation) + mean(body::Dof::RightShoulderElevation)) / 2.0;
    // Arms at the sides = wings down; arms level (90°) = wings level.
    const double w = tidy(ranges.range(body::Dof::LeftShoulderElevation).normalise(e));
    line = "hold " + std::to_string(config_.holdRepeat) + " wings " + formatNumber(w);
    std::snprintf(buf, sizeof buf, "posture: shoulder elevation %.1f°", e);
    note = buf;
  } else {
    decide(DecisionKind::Ignored, "hold like this", &u,
           "the bee has no part '" + part + "' to hold (head, wings)");
    return;
  }
  decide(DecisionKind::Command, "hold like this", &u, note, {line});
}

void MasterController::finishRecording(const Utterance* u) {
  if (!recording_) return;
  Recording done = std::move(*recording_);
  recording_.reset();
  char note[96];
  std::snprintf(note, sizeof note, "recorded %zu frames (%.2f s)", done.frames.size(),
                toSeconds(done.length()));
  if (!done.frames.empty()) {
    saved_ = done;
    if (recordingSink_) recordingSink_(*saved_);
  }
  decide(DecisionKind::Command, "stop recording", u, note);
}

void MasterController::supersedePending() {
  if (!pending_) return;
  const Pending old = std::move(*pending_);
  pending_.reset();
  pendingTimer_.cancel();
  decide(DecisionKind::NoGesture, old.rule, &old.utterance, "superseded by a newer command", {},
         std::nullopt, &old.spoken);
}

void MasterController::installRules() {
  using creatures::MapMode;
  const auto act = [this](std::string rule, std::function<std::string()> what) {
    return [this, rule, what](const Utterance& u, const GrammarMatch& m) {
      const Utterance spoken = spokenWords(u, m);
      decide(DecisionKind::Command, rule, &u, what(), {}, std::nullopt, &spoken);
    };
  };
  // --- Table 4.1: the DMMS -------------------------------------------------
  bind("map the body", act("map the body", [this] {
            mode_ = Mode::Body;
            mapping_ = true;
            body_->setVisible(true);
            if (partner_) partner_->setVisible(true);
            return "real-time mapping on (" + std::string(creatures::mapModeName(bcs_.mode())) +
                   ")";
          }));
  bind("stop mapping", act("stop mapping", [this] {
            mapping_ = false;
            return std::string("mapping stopped");
          }));
  for (const auto& [name, mode] :
       {std::pair{"direct map", MapMode::Direct}, std::pair{"mirror map", MapMode::Mirror},
        std::pair{"puppet map", MapMode::Puppet}}) {
    const MapMode m = mode;
    bind(name, act(name, [this, m] {
              bcs_.setMode(m);
              playbackBcs_.setMode(m);
              return "mapping is " + std::string(creatures::mapModeName(m));
            }));
  }
  bind("color motion map",
          act("color motion map", [this] {
            colorMap_ = !colorMap_;
            if (!colorMap_) body_->clearColors();
            return std::string(colorMap_ ? "coloring segments by energy" : "color map off");
          }));
  bind("animate the view", act("animate the view", [this] {
            if (!animator_) return std::string("no animation engine attached");
            animator_->camera().orbiting = true;
            return std::string("camera orbiting the stage");
          }));
  bind("reset view", act("reset view", [this] {
            if (!animator_) return std::string("no animation engine attached");
            animator_->resetCamera();
            return std::string("camera reset");
          }));
  bind("recenter body",
          act("recenter body", [this] {
            bcs_.recenter();
            return std::string("body recentred on the stage");
          }));
  bind("record motion", act("record motion", [this] {
            recording_ = Recording{};
            return std::string("recording");
          }));
  bind("stop recording",
          [this](const Utterance& u, const GrammarMatch&) {
            if (!recording_) {
              decide(DecisionKind::Ignored, "stop recording", &u, "not recording");
              return;
            }
            finishRecording(&u);
          });
  const Handler playback = [this](const Utterance& u, const GrammarMatch&) {
    if (recording_) finishRecording(&u);
    if (!saved_) {
      decide(DecisionKind::Ignored, "playback motion", &u,
             "no saved motion: say 'record motion' first");
      return;
    }
    playback_ = executor_.now();
    decide(
        DecisionKind::Command, "playback motion", &u,
        "playing back " + std::to_string(saved_->frames.size()) + " frames on the graphical body");
  };
  bind("playback motion", playback);
  bind("playback motion", playback);
  bind("create a partner",
          [this](const Utterance& u, const GrammarMatch&) {
            if (partner_) {
              decide(DecisionKind::Ignored, "create a partner", &u, "there is a partner already");
              return;
            }
            auto cfg = config_.body;
            cfg.placementCm = config_.partnerPlacementCm;
            partnerBcs_ = std::make_unique<creatures::BodyControl>(cfg);
            partnerBcs_->setMode(bcs_.mode());
            partner_ = std::make_unique<creatures::GBody>("partner");
            partner_->hierarchy().rootPose.translation() = config_.partnerPlacementCm;
            partner_->setVisible(mode_ == Mode::Body);
            if (animator_) animator_->add(*partner_);
            decide(DecisionKind::Command, "create a partner", &u,
                   "a second graphical body stands beside the first");
          });
  bind("interact with partner",
          [this](const Utterance& u, const GrammarMatch&) {
            if (recording_) finishRecording(&u);
            if (!partner_) {
              decide(DecisionKind::Ignored, "interact with partner", &u,
                     "no partner: say 'create a partner' first");
              return;
            }
            if (!saved_) {
              decide(DecisionKind::Ignored, "interact with partner", &u,
                     "no saved motion for the partner: say 'record motion' first");
              return;
            }
            partnerStart_ = executor_.now();
            mapping_ = true;
            decide(DecisionKind::Command, "interact with partner", &u,
                   "partner plays the saved motion in a loop; the graphical body is live");
          });
  bind("direct a bee", act("direct a bee", [this] {
            mode_ = Mode::Bee;
            body_->setVisible(false);
            if (partner_) partner_->setVisible(false);
            return std::string("directing the bee (interpretative mapping)");
          }));

  // --- The BeeSystem (4.2.3) and chapter 5's next steps ------------------
  using creatures::BeeVerb;
  bind("fly like this", [this](const Utterance& u, const GrammarMatch& m) {
    waitForExample(u, m, Example::Joint);
  });
  bind("flap like this", [this](const Utterance& u, const GrammarMatch& m) {
    waitForExample(u, m, Example::Joint);
  });
  bind("shake like this", [this](const Utterance& u, const GrammarMatch& m) {
    waitForExample(u, m, Example::Joint);
  });
  // Chapter 5.1: "bounce like this" waits for vertical activity.
  bind("bounce like this", [this](const Utterance& u, const GrammarMatch& m) {
    waitForExample(u, m, Example::Vertical);
  });
  bind("fly", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Fly, config_.defaultFly, "default flight");
  });
  bind("bounce", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Bounce, config_.defaultBounce, "default bounce");
  });
  bind("flap", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Flap, config_.defaultFlap, "default flapping");
  });
  bind("shake", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Shake, config_.defaultShake, "shake side to side");
  });
  bind("shake up and down", [this](const Utterance& u, const GrammarMatch& m) {
    auto c = creatures::parseBeeCommand(config_.defaultShake).command.value();
    c.values[1] = 1.0;
    sendMotor(u, m, BeeVerb::Shake, creatures::formatBeeCommand(c), "shake up and down");
  });
  bind("puff", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Puff, config_.defaultPuff, "puff up and back");
  });
  // Table 4.2: turn takes an axis and degrees; by voice, about the
  // vertical (yaw): left +90°, right −90°, around 180° (two 90° seconds).
  bind("turn", [this](const Utterance& u, const GrammarMatch& m) {
    const auto d = m.slots.find("direction");
    const std::string dir = d == m.slots.end() ? "left" : d->second;
    const std::string line = dir == "right"    ? "turn 1 yaw -90"
                             : dir == "around" ? "turn 2 yaw 90"
                                               : "turn 1 yaw 90";
    sendMotor(u, m, BeeVerb::Turn, line, "turn " + dir);
  });
  for (const auto& [name, modifier] :
       {std::pair{"faster", Modifier::Faster}, std::pair{"slower", Modifier::Slower},
        std::pair{"higher", Modifier::Higher}, std::pair{"lower", Modifier::Lower}}) {
    const Modifier mod = modifier;
    bind(name, [this, mod](const Utterance& u, const GrammarMatch& m) {
      modify(u, m, mod, std::nullopt);
    });
  }
  bind("hold like this", [this](const Utterance& u, const GrammarMatch& m) {
    supersedePending();
    holdPosture(u, m);
  });
  bind("stop", [this](const Utterance& u, const GrammarMatch& m) {
    sendMotor(u, m, BeeVerb::Stop, "stop", "the bee stops");
  });
}

}  // namespace director::control
