// SPDX-License-Identifier: MIT
/// @file
/// @brief The master controller's "like this" commands: waiting for the
///        gesture that co-occurs with the words (4.2.3), reading its
///        features (chapter 5.4) into motor-program parameters, and the
///        modifiers of chapter 5.3.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/director/controller.hpp"

namespace director::control {
namespace {

using creatures::BeeCommand;
using creatures::BeeVerb;
using creatures::formatNumber;
using segment::Side;

double overlapOf(Instant a0, Instant a1, Instant b0, Instant b1) {
  return std::max(0.0, toSeconds(std::min(a1, b1) - std::max(a0, b0)));
}

/// Clamped to 0..1 and rounded to three decimals for a readable line.
double tidyUnit(double u) {
  return std::round(std::clamp(u, 0.0, 1.0) * 1000.0) / 1000.0;
}

/// (value − lo)/(hi − lo), tidied: the inverse of the bee's linear
/// parameter maps (docs/bee-protocol.md § What the parameters do).
double unitOf(double value, double lo, double hi) {
  return tidyUnit((value - lo) / (hi - lo));
}

std::string numberList(std::initializer_list<double> values) {
  std::string out;
  for (double v : values) out += " " + formatNumber(v);
  return out;
}

/// Chapter 5.3: which normalised parameters a modifier changes, per verb.
std::vector<std::string_view> modifiedParams(BeeVerb verb, Modifier m) {
  const bool speed = m == Modifier::Faster || m == Modifier::Slower;
  switch (verb) {
    case BeeVerb::Fly:
      return {speed ? "speed" : "bounce_ht"};
    case BeeVerb::Bounce:
      return {speed ? "forward" : "height"};
    case BeeVerb::Flap:
      if (speed) return {"left_freq", "right_freq"};
      return {"left_range", "right_range"};
    case BeeVerb::Shake:
      if (speed) return {"freq"};
      return {};
    default:
      return {};
  }
}

}  // namespace

void MasterController::tryFuse(bool windowClosed) {
  if (!pending_) return;
  const Pending& p = *pending_;
  // A segment still open that began inside the window may be the gesture:
  // wait for it to close. Otherwise the unclaimed kept segment with the
  // largest overlap with the window is it.
  const auto pick = [&](auto& memory, std::optional<Instant> openSince) {
    using Entry = typename std::remove_reference_t<decltype(memory)>::value_type;
    Entry* best = nullptr;
    if (openSince && *openSince <= p.windowEnd) return std::pair<bool, Entry*>{true, nullptr};
    double bestOverlap = 0.0;
    for (auto& m : memory) {
      if (m.claimed) continue;
      const double o = overlapOf(m.segment.start, m.segment.end, p.windowStart, p.windowEnd);
      if (o > bestOverlap) {
        best = &m;
        bestOverlap = o;
      }
    }
    return std::pair<bool, Entry*>{false, best};
  };
  if (p.example == Example::Vertical) {
    const auto [wait, best] = pick(verticalMemory_, vertical_.openSince());
    if (wait) return;
    if (best) return fuseVertical(*best);
  } else {
    const auto [wait, best] = pick(memory_, segmenter_.openSince());
    if (wait) return;
    if (best) return fuse(*best);
  }
  if (windowClosed) {
    const Pending gone = std::move(*pending_);
    pending_.reset();
    pendingTimer_.cancel();
    decide(DecisionKind::NoGesture, gone.rule, &gone.utterance,
           "no gesture co-occurred with the words; nothing sent", {}, std::nullopt, &gone.spoken);
  }
}

void MasterController::waitForExample(const Utterance& u, const GrammarMatch& m, Example example) {
  supersedePending();
  const Utterance spoken = spokenWords(u, m);
  pending_ = Pending{u,
                     spoken,
                     m.rule,
                     example,
                     spoken.start - config_.gestureLead,
                     spoken.end + config_.gestureLag};
  decide(DecisionKind::Waiting, m.rule, &u,
         example == Example::Vertical ? "waiting for the co-occurring vertical gesture"
                                      : "waiting for the co-occurring gesture",
         {}, std::nullopt, &spoken);
  pendingTimer_.armAt(std::max(executor_.now(), pending_->windowEnd), [this] { tryFuse(true); });
  tryFuse(executor_.now() >= pending_->windowEnd);
}

void MasterController::fuse(Remembered& r) {
  const Pending p = std::move(*pending_);
  pending_.reset();
  pendingTimer_.cancel();
  r.claimed = true;
  const segment::Segment& s = r.segment;
  const auto& bee = config_.bee;
  std::array<segment::Segment::Uniform, 2> side;
  for (const Side sd : {Side::Left, Side::Right})
    side[static_cast<std::size_t>(sd)] = s.uniform(s.seriesDeg(s.pair, sd));
  const double rate = side[0].rateHz;
  // Chapter 5.4: the features of the example (both sides together; each
  // side for flap), its period by autocorrelation.
  std::vector<double> both(side[0].samples.size());
  for (std::size_t i = 0; i < both.size(); ++i)
    both[i] = (side[0].samples[i] + side[1].samples[i]) / 2.0;
  const auto f = segment::periodicFeatures(both, rate, config_.features);
  char buf[200];
  std::snprintf(buf, sizeof buf, "gesture: %s segment of %.2f s (overlap with the window %.2f s)",
                std::string(segment::jointPairName(s.pair)).c_str(), toSeconds(s.length()),
                overlapOf(s.start, s.end, p.windowStart, p.windowEnd));
  std::string note = buf;
  if (f.periodic) {
    std::snprintf(buf, sizeof buf, "; period %.3f s (%.2f Hz), amplitude %.1f deg",
                  f.periodSeconds, f.frequencyHz, f.amplitude);
    note += buf;
  } else {
    note += "; not periodic";
  }
  std::vector<std::string> lines;
  const SegmentSummary summary{s.id, s.pair, s.start, s.end, s.peakEnergy, s.size()};

  if (p.rule == "flap like this") {
    // Each wing from its own side: the range as control maps the swing
    // (2A over the joint's span is the fraction of the wings' ±max), the
    // rate as measured.
    const auto range =
        config_.body.ranges.channel(std::string(segment::pairChannelName(s.pair, Side::Left)));
    const double span = range ? range->span() : 90.0;
    std::string params;
    for (const auto& sd : side) {
      auto fi = segment::periodicFeatures(sd.samples, rate, config_.features);
      if (!fi.periodic) fi = f;
      const double freq = fi.periodic ? fi.frequencyHz : (bee.minFlapHz + bee.maxFlapHz) / 2.0;
      params += numberList(
          {tidyUnit(2.0 * fi.amplitude / span), unitOf(freq, bee.minFlapHz, bee.maxFlapHz)});
    }
    lines.push_back("flap " + std::to_string(config_.exampleRepeat) + params);
    decide(DecisionKind::Fused, p.rule, &p.utterance, note, lines, summary, &p.spoken);
    return;
  }
  if (p.rule == "shake like this") {
    const double freq = f.periodic ? f.frequencyHz : (bee.minShakeHz + bee.maxShakeHz) / 2.0;
    lines.push_back("shake " + std::to_string(config_.exampleRepeat) +
                    numberList({unitOf(freq, bee.minShakeHz, bee.maxShakeHz), 0.0}));
    decide(DecisionKind::Fused, p.rule, &p.utterance, note, lines, summary, &p.spoken);
    return;
  }

  // "fly like this" (§4.2.3): the pair's recorded data on both sides (the
  // "seg file", 4.2.1), a bounce and a control of the wings by the data.
  // Chapter 5.4: with a periodic example the data is cut to whole cycles
  // from the lowest point of the first one, and the bounce takes the
  // example's period: each pass through the data is `cycles` bounces, both
  // starting at the bottom on the same animation cycle, so the bounce and
  // the wings move in step for every pass.
  std::size_t from = 0, count = both.size(), cycles = 0;
  if (f.periodic && rate > 0.0) {
    const double periodSamples = f.periodSeconds * rate;
    const auto first = std::min(both.size(), static_cast<std::size_t>(std::ceil(periodSamples)));
    const auto low = std::min_element(both.begin(), both.begin() + static_cast<std::ptrdiff_t>(first));
    const auto start = static_cast<std::size_t>(low - both.begin());
    cycles = static_cast<std::size_t>(static_cast<double>(both.size() - start) / periodSamples);
    if (cycles >= 1) {
      from = start;
      count = std::min(
          both.size() - from,
          static_cast<std::size_t>(std::llround(static_cast<double>(cycles) * periodSamples)));
    }
  }
  for (std::size_t i = 0; i < side.size(); ++i) {
    if (side[i].samples.empty()) continue;
    BeeCommand data;
    data.verb = BeeVerb::Data;
    data.target = std::string(segment::pairChannelName(s.pair, static_cast<Side>(i)));
    data.rateHz = side[i].rateHz;
    data.values.assign(side[i].samples.begin() + static_cast<std::ptrdiff_t>(from),
                       side[i].samples.begin() + static_cast<std::ptrdiff_t>(from + count));
    lines.push_back(creatures::formatBeeCommand(data));
  }
  // §4.2.3: "repeated n times, proportional to the length of the captured
  // motion segment".
  const auto n =
      std::max<long long>(1, std::llround(config_.controlRepeatsPerSecond * toSeconds(s.length())));
  if (cycles >= 1) {
    auto bounce = creatures::parseBeeCommand(config_.defaultBounce).command.value();
    bounce.repeat = static_cast<std::uint32_t>(static_cast<std::size_t>(n) * cycles);
    bounce.values[0] = unitOf(f.frequencyHz, bee.minBounceHz, bee.maxBounceHz);
    lines.push_back(creatures::formatBeeCommand(bounce));
    std::snprintf(buf, sizeof buf, "; bounce in step: %zu cycles per pass", cycles);
    note += buf;
  } else {
    lines.push_back(config_.defaultBounce);
  }
  lines.push_back("control " + std::to_string(n) + " wings " +
                  std::string(segment::jointPairName(s.pair)));
  decide(DecisionKind::Fused, p.rule, &p.utterance, note, lines, summary, &p.spoken);
}

void MasterController::fuseVertical(RememberedVertical& r) {
  const Pending p = std::move(*pending_);
  pending_.reset();
  pendingTimer_.cancel();
  r.claimed = true;
  const auto& v = r.segment;
  const auto& bee = config_.bee;
  double rate = 0.0;
  const auto z = v.uniformHeight(v.point, rate);
  const auto f = segment::periodicFeatures(z, rate, config_.features);
  // Chapter 5.4: the up-and-down gesture's amplitude and frequency,
  // normalised into bounce's height and speed. Height: the bee bounces as
  // far as the director moved, peak to peak in cm, up to its maximum.
  auto bounce = creatures::parseBeeCommand(config_.defaultBounce).command.value();
  bounce.repeat = config_.exampleRepeat;
  bounce.values[0] = f.periodic ? unitOf(f.frequencyHz, bee.minBounceHz, bee.maxBounceHz) : 0.5;
  bounce.values[1] = tidyUnit(2.0 * f.amplitude / bee.maxBounceCm);
  char buf[200];
  std::snprintf(buf, sizeof buf, "vertical gesture of %.2f s at %s: %s %.3f s (%.2f Hz), %.1f cm up and down",
                toSeconds(v.length()), std::string(body::pointName(v.point)).c_str(),
                f.periodic ? "period" : "not periodic, period", f.periodSeconds, f.frequencyHz,
                2.0 * f.amplitude);
  decide(DecisionKind::Fused, p.rule, &p.utterance, buf, {creatures::formatBeeCommand(bounce)},
         std::nullopt, &p.spoken);
}

void MasterController::modify(const Utterance& u, const GrammarMatch& m, Modifier modifier,
                              std::optional<BeeVerb> verb) {
  // Chapter 5.3: a modifier re-sends a motor command from the history with
  // its parameters changed. Said alone ("slower") it changes the last fly,
  // bounce, flap or shake; after a verb ("fly faster") the last of that
  // verb (for fly: the last flight, fly or bounce), else the verb's default.
  const Utterance spoken = spokenWords(u, m);
  const auto wanted = [&](BeeVerb v) {
    if (!verb)
      return v == BeeVerb::Fly || v == BeeVerb::Bounce || v == BeeVerb::Flap ||
             v == BeeVerb::Shake;
    if (*verb == BeeVerb::Fly) return v == BeeVerb::Fly || v == BeeVerb::Bounce;
    return v == *verb;
  };
  std::optional<BeeCommand> base;
  for (auto h = history_.rbegin(); h != history_.rend() && !base; ++h) {
    for (auto c = h->commands.rbegin(); c != h->commands.rend(); ++c) {
      if (wanted(c->verb)) {
        base = *c;
        break;
      }
    }
  }
  if (!base && verb) {
    const std::string& line = *verb == BeeVerb::Fly      ? config_.defaultFly
                              : *verb == BeeVerb::Bounce ? config_.defaultBounce
                              : *verb == BeeVerb::Flap   ? config_.defaultFlap
                                                         : config_.defaultShake;
    base = creatures::parseBeeCommand(line).command;
  }
  if (!base) {
    decide(DecisionKind::Ignored, m.rule, &u, "no motor command to modify yet", {}, std::nullopt,
           &spoken);
    return;
  }
  const auto params = modifiedParams(base->verb, modifier);
  if (params.empty()) {
    decide(DecisionKind::Ignored, m.rule, &u,
           std::string(creatures::verbName(base->verb)) + " has nothing to make " +
               std::string(modifierName(modifier)),
           {}, std::nullopt, &spoken);
    return;
  }
  const double delta = modifier == Modifier::Faster || modifier == Modifier::Higher
                           ? config_.modifierStep
                           : -config_.modifierStep;
  BeeCommand next = *base;
  std::string note;
  bool limited = true;
  for (const auto name : params) {
    const auto i = creatures::parameterIndex(next.verb, name);
    if (!i) continue;
    const double before = next.values[*i];
    next.values[*i] = std::clamp(before + delta, 0.0, 1.0);
    if (next.values[*i] != before) limited = false;
    if (!note.empty()) note += ", ";
    note += std::string(name) + " " + formatNumber(before) + " -> " + formatNumber(next.values[*i]);
  }
  decide(DecisionKind::Command, m.rule, &u,
         std::string(creatures::verbName(next.verb)) + " " + note +
             (limited ? " (at its limit)" : ""),
         {creatures::formatBeeCommand(next)}, std::nullopt, &spoken);
}

void MasterController::sendMotor(const Utterance& u, const GrammarMatch& m, BeeVerb verb,
                                 const std::string& line, std::string note) {
  supersedePending();
  if (const auto mod = m.slots.find("modifier"); mod != m.slots.end()) {
    modify(u, m, *parseModifier(mod->second), verb);
    return;
  }
  const Utterance spoken = spokenWords(u, m);
  decide(DecisionKind::Command, m.rule, &u, std::move(note), {line}, std::nullopt, &spoken);
}

}  // namespace director::control
