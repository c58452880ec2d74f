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

double overlapSeconds(Instant a0, Instant a1, Instant b0, Instant b1) {
  return std::max(0.0, toSeconds(std::min(a1, b1) - std::max(a0, b0)));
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
      segmenter_(config_.segmenter),
      bcs_(config_.body),
      playbackBcs_(config_.body),
      body_(std::make_unique<creatures::GBody>("gbody")),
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
                                         std::optional<SegmentSummary> segment) {
  Decision d;
  d.index = decisions_.size() + 1;
  d.at = executor_.now();
  d.kind = kind;
  d.rule = std::move(rule);
  if (u) d.utterance = *u;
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

void MasterController::onUtterance(const Utterance& u) {
  std::vector<std::string> raw;
  for (const auto& w : u.words) raw.push_back(w.text);
  const auto words = normaliseWords(raw);
  const auto match = grammar_.match(words);
  if (!match) {
    decide(DecisionKind::Unknown, "", &u, "no rule matches; ignored");
    return;
  }
  const auto it = rules_.find(match->rule);
  if (it == rules_.end()) return;
  if (it->second.mode && *it->second.mode != mode_) {
    decide(DecisionKind::Ignored, match->rule, &u,
           mode_ == Mode::Body ? "a bee command in body mode: say 'direct a bee' first"
                               : "a body command in bee mode: say 'map the body' first");
    return;
  }
  it->second.handler(u, *match);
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

void MasterController::tryFuse(bool windowClosed) {
  if (!pending_) return;
  const Pending& p = *pending_;
  // A segment still open that began inside the window may be the gesture:
  // wait for it to close.
  if (const auto since = segmenter_.openSince(); since && *since <= p.windowEnd) return;
  Remembered* best = nullptr;
  double bestOverlap = 0.0;
  for (auto& m : memory_) {
    if (m.claimed) continue;
    const double o = overlapSeconds(m.segment.start, m.segment.end, p.windowStart, p.windowEnd);
    if (o > bestOverlap) {
      best = &m;
      bestOverlap = o;
    }
  }
  if (best) {
    fuse(*best);
    return;
  }
  if (windowClosed) {
    const Pending gone = std::move(*pending_);
    pending_.reset();
    pendingTimer_.cancel();
    decide(DecisionKind::NoGesture, gone.rule, &gone.utterance,
           "no gesture co-occurred with the utterance; nothing sent");
  }
}

void MasterController::fuse(Remembered& r) {
  const Pending p = std::move(*pending_);
  pending_.reset();
  pendingTimer_.cancel();
  r.claimed = true;
  const segment::Segment& s = r.segment;
  std::vector<std::string> lines;
  // The "seg file" (4.2.1): the pair's recorded data on both sides.
  for (const Side side : {Side::Left, Side::Right}) {
    const auto u = s.uniform(s.seriesDeg(s.pair, side));
    if (u.samples.empty()) continue;
    BeeCommand data;
    data.verb = BeeVerb::Data;
    data.target = std::string(segment::pairChannelName(s.pair, side));
    data.rateHz = u.rateHz;
    data.values = u.samples;
    lines.push_back(creatures::formatBeeCommand(data));
  }
  // §4.2.3: "sends a bounce ... and a control n wings wrist".
  const auto n =
      std::max<long long>(1, std::llround(config_.controlRepeatsPerSecond * toSeconds(s.length())));
  lines.push_back(config_.defaultBounce);
  lines.push_back("control " + std::to_string(n) + " wings " +
                  std::string(segment::jointPairName(s.pair)));
  char note[160];
  std::snprintf(note, sizeof note, "gesture: %s segment of %.2f s (overlap with the window %.2f s)",
                std::string(segment::jointPairName(s.pair)).c_str(), toSeconds(s.length()),
                overlapSeconds(s.start, s.end, p.windowStart, p.windowEnd));
  decide(DecisionKind::Fused, p.rule, &p.utterance, note, lines,
         SegmentSummary{s.id, s.pair, s.start, s.end, s.peakEnergy, s.size()});
}

void MasterController::modify(const Utterance& u, const std::string& rule, std::string_view param,
                              double delta) {
  // Chapter 5.3: a modifier re-sends the last motor command with one
  // parameter changed.
  for (auto h = history_.rbegin(); h != history_.rend(); ++h) {
    for (auto c = h->commands.rbegin(); c != h->commands.rend(); ++c) {
      if (c->verb != BeeVerb::Fly && c->verb != BeeVerb::Bounce) continue;
      std::string_view name = param;
      if (c->verb == BeeVerb::Bounce) name = param == "speed" ? "forward" : "height";
      const auto i = creatures::parameterIndex(c->verb, name);
      if (!i) continue;
      BeeCommand next = *c;
      const double before = next.values[*i];
      next.values[*i] = std::clamp(before + delta, 0.0, 1.0);
      const std::string line = creatures::formatBeeCommand(next);
      decide(DecisionKind::Command, rule, &u,
             std::string(creatures::verbName(c->verb)) + " " + std::string(name) + " " +
                 formatNumber(before) + " -> " + formatNumber(next.values[*i]) +
                 (before == next.values[*i] ? " (at its limit)" : ""),
             {line});
      return;
    }
  }
  decide(DecisionKind::Ignored, rule, &u, "no motor command to modify yet");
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
  decide(DecisionKind::NoGesture, old.rule, &old.utterance, "superseded by a newer command");
}

void MasterController::installRules() {
  using creatures::MapMode;
  const auto act = [this](std::string rule, std::function<std::string()> what) {
    return [this, rule, what](const Utterance& u, const GrammarMatch&) {
      decide(DecisionKind::Command, rule, &u, what());
    };
  };
  // --- Table 4.1: the DMMS -------------------------------------------------
  addRule("map the body", "map the body", std::nullopt, act("map the body", [this] {
            mode_ = Mode::Body;
            mapping_ = true;
            body_->setVisible(true);
            if (partner_) partner_->setVisible(true);
            return "real-time mapping on (" + std::string(creatures::mapModeName(bcs_.mode())) +
                   ")";
          }));
  addRule("stop mapping", "stop mapping", std::nullopt, act("stop mapping", [this] {
            mapping_ = false;
            return std::string("mapping stopped");
          }));
  for (const auto& [name, mode] :
       {std::pair{"direct map", MapMode::Direct}, std::pair{"mirror map", MapMode::Mirror},
        std::pair{"puppet map", MapMode::Puppet}}) {
    const MapMode m = mode;
    addRule(name, name, std::nullopt, act(name, [this, m] {
              bcs_.setMode(m);
              playbackBcs_.setMode(m);
              return "mapping is " + std::string(creatures::mapModeName(m));
            }));
  }
  addRule("color motion map", "(color|colour) motion map", std::nullopt,
          act("color motion map", [this] {
            colorMap_ = !colorMap_;
            if (!colorMap_) body_->clearColors();
            return std::string(colorMap_ ? "coloring segments by energy" : "color map off");
          }));
  addRule("animate the view", "animate the view", std::nullopt, act("animate the view", [this] {
            if (!animator_) return std::string("no animation engine attached");
            animator_->camera().orbiting = true;
            return std::string("camera orbiting the stage");
          }));
  addRule("reset view", "reset [the] view", std::nullopt, act("reset view", [this] {
            if (!animator_) return std::string("no animation engine attached");
            animator_->resetCamera();
            return std::string("camera reset");
          }));
  addRule("recenter body", "(recenter|re-center|recentre) [the] body", std::nullopt,
          act("recenter body", [this] {
            bcs_.recenter();
            return std::string("body recentred on the stage");
          }));
  addRule("record motion", "record [the] motion", std::nullopt, act("record motion", [this] {
            recording_ = Recording{};
            return std::string("recording");
          }));
  addRule("stop recording", "stop recording", std::nullopt,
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
  addRule("playback motion", "(playback|replay) [the] motion", std::nullopt, playback);
  addRule("playback motion", "play back [the] motion", std::nullopt, playback);
  addRule("create a partner", "create a partner", std::nullopt,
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
  addRule("interact with partner", "interact with [the] partner", std::nullopt,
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
  addRule("direct a bee", "direct (a|the) bee", std::nullopt, act("direct a bee", [this] {
            mode_ = Mode::Bee;
            body_->setVisible(false);
            if (partner_) partner_->setVisible(false);
            return std::string("directing the bee (interpretative mapping)");
          }));

  // --- The BeeSystem (4.2.3) and chapter 5's next steps ------------------
  addRule(
      "fly like this", "fly like (this|me)", Mode::Bee,
      [this](const Utterance& u, const GrammarMatch&) {
        supersedePending();
        pending_ =
            Pending{u, "fly like this", u.start - config_.gestureLead, u.end + config_.gestureLag};
        decide(DecisionKind::Waiting, "fly like this", &u, "waiting for the co-occurring gesture");
        pendingTimer_.armAt(std::max(executor_.now(), pending_->windowEnd),
                            [this] { tryFuse(true); });
        tryFuse(executor_.now() >= pending_->windowEnd);
      });
  addRule("fly", "fly", Mode::Bee, [this](const Utterance& u, const GrammarMatch&) {
    supersedePending();
    decide(DecisionKind::Command, "fly", &u, "default flight", {config_.defaultFly});
  });
  addRule("faster", "[fly] (faster|quicker|quickly)", Mode::Bee,
          [this](const Utterance& u, const GrammarMatch&) {
            modify(u, "faster", "speed", config_.modifierStep);
          });
  addRule("slower", "[fly] (slower|slowly)", Mode::Bee,
          [this](const Utterance& u, const GrammarMatch&) {
            modify(u, "slower", "speed", -config_.modifierStep);
          });
  addRule("higher", "[fly] higher", Mode::Bee, [this](const Utterance& u, const GrammarMatch&) {
    modify(u, "higher", "bounce_ht", config_.modifierStep);
  });
  addRule("lower", "[fly] lower", Mode::Bee, [this](const Utterance& u, const GrammarMatch&) {
    modify(u, "lower", "bounce_ht", -config_.modifierStep);
  });
  addRule("hold like this", "hold the {part} like this", Mode::Bee,
          [this](const Utterance& u, const GrammarMatch& m) {
            supersedePending();
            holdPosture(u, m);
          });
  addRule("stop", "stop", Mode::Bee, [this](const Utterance& u, const GrammarMatch&) {
    supersedePending();
    decide(DecisionKind::Command, "stop", &u, "the bee stops", {"stop"});
  });
}

}  // namespace director::control
