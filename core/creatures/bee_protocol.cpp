// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bee_protocol.hpp: The bee's command language (Table 4.2, §4.2.2–4.2.3).
#include "core/creatures/bee_protocol.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/body/skeleton.hpp"
#include "core/segment/attention.hpp"
#include "core/text.hpp"

namespace director::creatures {
namespace {

using text::parseNumber;
using text::words;

struct ParamSpec {
  std::string_view name;
  double fallback;  ///< default when omitted (only for optional params)
};

struct VerbSpec {
  BeeVerb verb;
  std::string_view name;
  std::size_t required;  ///< normalised parameters that must be given
  std::vector<ParamSpec> params;
};

// Table 4.2, plus the reconciliation of §4.2.3's five-number lines (see
// bee_protocol.hpp and docs/bee-protocol.md).
const std::vector<VerbSpec>& specs() {
  static const std::vector<VerbSpec> table = {
      {BeeVerb::Bounce,
       "bounce",
       2,
       {{"speed", 0.5}, {"height", 0.5}, {"forward", 0.5}, {"flap_range", 0.0}}},
      {BeeVerb::Control, "control", 0, {}},
      {BeeVerb::Flap,
       "flap",
       4,
       {{"left_range", 0.5}, {"left_freq", 0.5}, {"right_range", 0.5}, {"right_freq", 0.5}}},
      {BeeVerb::Fly,
       "fly",
       3,
       {{"bounce_ht", 0.5}, {"freq", 0.5}, {"flap_range", 0.5}, {"speed", 0.5}}},
      {BeeVerb::Hold, "hold", 0, {}},
      {BeeVerb::Puff, "puff", 2, {{"vertical_scale", 0.5}, {"horiz_scale", 0.5}}},
      {BeeVerb::Turn, "turn", 0, {}},
      {BeeVerb::Shake, "shake", 1, {{"freq", 0.5}, {"up_down", 0.0}}},
      {BeeVerb::Stop, "stop", 0, {}},
      {BeeVerb::Quit, "quit", 0, {}},
      {BeeVerb::Data, "data", 0, {}},
      {BeeVerb::Frames, "frames", 0, {}},
  };
  return table;
}

const VerbSpec& spec(BeeVerb verb) {
  return specs()[static_cast<std::size_t>(verb)];
}

Status bad(std::string reason) {
  return {Errc::InvalidArgument, std::move(reason)};
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool isBodySource(std::string_view s) {
  return segment::parseJointPair(s) || body::parseDof(s) || segment::parsePairChannel(s);
}

constexpr std::uint32_t kMaxRepeat = 1'000'000;
constexpr double kMaxTurnDeg = 360.0;

}  // namespace

std::string_view verbName(BeeVerb verb) {
  return spec(verb).name;
}

std::span<const std::string_view> parameterNames(BeeVerb verb) {
  static const auto names = [] {
    std::array<std::vector<std::string_view>, 12> all;
    for (const auto& s : specs()) {
      for (const auto& p : s.params) all[static_cast<std::size_t>(s.verb)].push_back(p.name);
    }
    return all;
  }();
  return names[static_cast<std::size_t>(verb)];
}

std::optional<std::size_t> parameterIndex(BeeVerb verb, std::string_view name) {
  const auto names = parameterNames(verb);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return std::nullopt;
}

std::string formatNumber(double value) {
  char buf[32];
  if (value == std::trunc(value) && std::abs(value) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (parseNumber(buf) == value) break;
  }
  return buf;
}

ParsedBeeCommand parseBeeCommand(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const auto tok = words(line);
  if (tok.empty() || tok[0].front() == '#') return {};
  const std::string verbText = lower(tok[0]);
  const VerbSpec* vs = nullptr;
  for (const auto& s : specs()) {
    if (s.name == verbText) vs = &s;
  }
  if (!vs) {
    return {bad("unknown command '" + std::string(tok[0]) +
                "' (bounce control flap fly hold puff turn shake stop quit data frames)"),
            {}};
  }
  BeeCommand cmd;
  cmd.verb = vs->verb;
  const std::string name(vs->name);
  std::size_t next = 1;

  if (cmd.verb == BeeVerb::Frames) {
    if (tok.size() != 2 || (lower(tok[1]) != "on" && lower(tok[1]) != "off")) {
      return {bad("frames: expected 'frames on' or 'frames off'"), {}};
    }
    cmd.on = lower(tok[1]) == "on";
    return {Status::ok(), cmd};
  }
  if (cmd.verb == BeeVerb::Data) {
    // data CHANNEL RATE_HZ DEG...
    if (tok.size() < 4) return {bad("data: expected 'data CHANNEL RATE_HZ DEG...'"), {}};
    cmd.target = lower(tok[1]);
    if (!body::parseDof(cmd.target) && !segment::parsePairChannel(cmd.target)) {
      return {bad("data: unknown channel '" + std::string(tok[1]) +
                  "' (a DOF name such as left.wrist.pitch, or left.finger.flex)"),
              {}};
    }
    const auto rate = parseNumber(tok[2]);
    if (!rate || *rate <= 0.0 || *rate > 10000.0) {
      return {bad("data: rate '" + std::string(tok[2]) + "' must be a number of Hz in (0, 10000]"),
              {}};
    }
    cmd.rateHz = *rate;
    for (std::size_t i = 3; i < tok.size(); ++i) {
      const auto v = parseNumber(tok[i]);
      if (!v)
        return {bad("data: sample " + std::to_string(i - 2) + " '" + std::string(tok[i]) +
                    "' is not a number"),
                {}};
      cmd.values.push_back(*v);
    }
    return {Status::ok(), cmd};
  }

  // Every other command: the repeat count (optional for stop and quit).
  const bool repeatOptional = cmd.verb == BeeVerb::Stop || cmd.verb == BeeVerb::Quit;
  if (tok.size() > 1 || !repeatOptional) {
    if (tok.size() < 2) return {bad(name + ": missing repeat count"), {}};
    std::uint32_t n = 0;
    const auto* end = tok[1].data() + tok[1].size();
    const auto r = std::from_chars(tok[1].data(), end, n);
    if (r.ec != std::errc{} || r.ptr != end || n == 0 || n > kMaxRepeat) {
      return {bad(name + ": repeat count '" + std::string(tok[1]) +
                  "' must be a whole number from 1 to 1000000"),
              {}};
    }
    cmd.repeat = n;
    next = 2;
  }
  const auto rest = std::span(tok).subspan(std::min(next, tok.size()));

  const auto unitValue = [&](std::string_view text,
                             std::string_view what) -> std::optional<double> {
    const auto v = parseNumber(text);
    if (!v || *v < 0.0 || *v > 1.0) return std::nullopt;
    (void)what;
    return v;
  };
  const auto unitError = [&](std::string_view what, std::string_view text) {
    return bad(name + ": " + std::string(what) + " '" + std::string(text) +
               "' must be a normalised value from 0 to 1");
  };

  switch (cmd.verb) {
    case BeeVerb::Stop:
    case BeeVerb::Quit:
      if (!rest.empty()) return {bad(name + ": takes at most a repeat count"), {}};
      return {Status::ok(), cmd};
    case BeeVerb::Control: {
      // control REPEAT BEE_DOF BODY_DOF
      if (rest.size() != 2) return {bad("control: expected 'control REPEAT BEE_DOF BODY_DOF'"), {}};
      cmd.target = lower(rest[0]);
      cmd.source = lower(rest[1]);
      if (std::find(std::begin(kBeeDofs), std::end(kBeeDofs), cmd.target) == std::end(kBeeDofs)) {
        return {bad("control: unknown bee DOF '" + std::string(rest[0]) +
                    "' (wings left-wing right-wing head bounce)"),
                {}};
      }
      if (!isBodySource(cmd.source)) {
        return {bad("control: unknown body DOF '" + std::string(rest[1]) +
                    "' (shoulder elbow wrist finger, or a DOF name such as left.wrist.pitch)"),
                {}};
      }
      return {Status::ok(), cmd};
    }
    case BeeVerb::Hold: {
      // hold REPEAT PART VALUE...: head takes pitch and yaw, wings one angle.
      if (rest.empty()) return {bad("hold: expected 'hold REPEAT PART VALUE...'"), {}};
      cmd.target = lower(rest[0]);
      std::size_t count = 0;
      if (cmd.target == "head") count = 2;
      if (cmd.target == "wings" || cmd.target == "left-wing" || cmd.target == "right-wing")
        count = 1;
      if (count == 0) {
        return {bad("hold: unknown part '" + std::string(rest[0]) +
                    "' (head wings left-wing right-wing)"),
                {}};
      }
      if (rest.size() != 1 + count) {
        return {bad("hold: " + cmd.target + " takes " + std::to_string(count) +
                    " normalised value" + (count > 1 ? "s" : "")),
                {}};
      }
      for (std::size_t i = 1; i < rest.size(); ++i) {
        const auto v = unitValue(rest[i], "joint angle");
        if (!v) return {unitError("joint angle", rest[i]), {}};
        cmd.values.push_back(*v);
      }
      return {Status::ok(), cmd};
    }
    case BeeVerb::Turn: {
      // turn REPEAT AXIS DEGREES
      if (rest.size() != 2) return {bad("turn: expected 'turn REPEAT AXIS DEGREES'"), {}};
      const std::string axis = lower(rest[0]);
      static const std::vector<std::pair<std::string_view, std::string_view>> axes = {
          {"x", "roll"},      {"roll", "roll"}, {"y", "pitch"},
          {"pitch", "pitch"}, {"z", "yaw"},     {"yaw", "yaw"}};
      const auto it =
          std::find_if(axes.begin(), axes.end(), [&](auto& a) { return a.first == axis; });
      if (it == axes.end())
        return {bad("turn: unknown axis '" + std::string(rest[0]) + "' (roll pitch yaw, or x y z)"),
                {}};
      cmd.target = std::string(it->second);
      // Table 4.2: "turn | axis, degrees". Degrees, signed (positive turns
      // counter-clockwise about the axis), per repeat (one second each).
      const auto v = parseNumber(rest[1]);
      if (!v || *v < -kMaxTurnDeg || *v > kMaxTurnDeg) {
        return {bad("turn: degrees '" + std::string(rest[1]) +
                    "' must be a number of degrees from -360 to 360 (e.g. turn 1 z 90)"),
                {}};
      }
      cmd.values.push_back(*v);
      return {Status::ok(), cmd};
    }
    default:
      break;
  }

  // Motor programs with normalised parameters: fly, bounce, flap, puff, shake.
  const auto& params = vs->params;
  if (rest.size() < vs->required || rest.size() > params.size()) {
    std::string usage = name + " REPEAT";
    for (std::size_t i = 0; i < params.size(); ++i) {
      usage += i < vs->required ? " " + std::string(params[i].name)
                                : " [" + std::string(params[i].name) + "]";
    }
    return {bad(name + ": expected '" + usage + "' (" + std::to_string(rest.size()) + " parameter" +
                (rest.size() == 1 ? "" : "s") + " given)"),
            {}};
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (i < rest.size()) {
      const auto v = unitValue(rest[i], params[i].name);
      if (!v) return {unitError(params[i].name, rest[i]), {}};
      cmd.values.push_back(*v);
    } else {
      cmd.values.push_back(params[i].fallback);
    }
  }
  return {Status::ok(), cmd};
}

std::string formatBeeCommand(const BeeCommand& c) {
  std::string out(verbName(c.verb));
  switch (c.verb) {
    case BeeVerb::Frames:
      return out + (c.on ? " on" : " off");
    case BeeVerb::Data:
      out += " " + c.target + " " + formatNumber(c.rateHz);
      for (double v : c.values) out += " " + formatNumber(v);
      return out;
    case BeeVerb::Control:
      return out + " " + std::to_string(c.repeat) + " " + c.target + " " + c.source;
    case BeeVerb::Hold:
    case BeeVerb::Turn:
      out += " " + std::to_string(c.repeat) + " " + c.target;
      break;
    default:
      out += " " + std::to_string(c.repeat);
      break;
  }
  for (double v : c.values) out += " " + formatNumber(v);
  return out;
}

}  // namespace director::creatures
