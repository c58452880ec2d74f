// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements raw_script.hpp: Raw-value scripts.
#include "emulators/cyberglove/raw_script.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/text.hpp"

namespace director::glove {
namespace {

using text::parseNumber;

std::optional<int> integer(std::string_view word) {
  return text::parseInteger<int>(word);
}

bool isNumberStart(std::string_view t) {
  return !t.empty() && ((t[0] >= '0' && t[0] <= '9') || t[0] == '.' || t[0] == '-' || t[0] == '+');
}

}  // namespace

std::optional<RawScript> RawScript::parse(std::string_view text, std::string* error) {
  RawScript s;
  int lineNo = 0;
  auto fail = [&](const std::string& why) -> std::optional<RawScript> {
    if (error) *error = "line " + std::to_string(lineNo) + ": " + why;
    return std::nullopt;
  };
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++lineNo;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    const auto t = text::words(line);
    if (t.empty()) continue;

    if (t[0] == "sensors") {
      if (t.size() != 2) return fail("expected 'sensors 18' or 'sensors 22'");
      const auto n = integer(t[1]);
      const auto mask = n ? hardwareMaskFor(static_cast<std::size_t>(*n)) : std::nullopt;
      if (!mask) return fail("a glove has 18 or 22 sensors, not '" + std::string(t[1]) + "'");
      if (!s.columns_.empty()) return fail("columns are already declared");
      std::array<Sensor, kMaskBits> order{};
      const std::size_t count = recordOrder(*mask, static_cast<std::size_t>(*n), order);
      s.columns_.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count));
    } else if (t[0] == "columns") {
      if (!s.columns_.empty()) return fail("columns are already declared");
      if (t.size() < 2) return fail("'columns' needs at least one sensor id");
      for (std::size_t i = 1; i < t.size(); ++i) {
        const auto sensor = sensorFromId(t[i]);
        if (!sensor || *sensor == Sensor::Unused) {
          return fail("unknown sensor id '" + std::string(t[i]) +
                      "' (ids: thumb_rotation, ..., wrist_yaw)");
        }
        if (std::find(s.columns_.begin(), s.columns_.end(), *sensor) != s.columns_.end()) {
          return fail("sensor '" + std::string(t[i]) + "' is listed twice");
        }
        s.columns_.push_back(*sensor);
      }
    } else if (t[0] == "default") {
      const auto v = t.size() == 2 ? integer(t[1]) : std::nullopt;
      if (!v || *v < 0 || *v > 255) return fail("expected 'default V' with V in 0..255");
      s.default_ = static_cast<std::uint8_t>(*v);
    } else if (t[0] == "repeat") {
      if (t.size() != 1) return fail("'repeat' takes no argument");
      s.repeat_ = true;
    } else if (t[0] == "switch" || t[0] == "plugged") {
      const bool isSwitch = t[0] == "switch";
      const auto when = t.size() == 3 ? parseNumber(t[1]) : std::nullopt;
      if (!when || *when < 0) {
        return fail(isSwitch ? "expected 'switch SECONDS down|up'"
                             : "expected 'plugged SECONDS yes|no'");
      }
      Event e;
      e.seconds = *when;
      e.kind = isSwitch ? Event::Kind::Switch : Event::Kind::Plugged;
      if (t[2] == (isSwitch ? "down" : "yes")) {
        e.on = true;
      } else if (t[2] == (isSwitch ? "up" : "no")) {
        e.on = false;
      } else {
        return fail(isSwitch ? "the switch is 'down' or 'up'" : "plugged is 'yes' or 'no'");
      }
      s.events_.push_back(e);
    } else if (isNumberStart(t[0])) {
      if (s.columns_.empty())
        return fail("declare 'sensors 18|22' or 'columns ...' before the first row");
      const auto when = parseNumber(t[0]);
      if (!when || *when < 0) return fail("a row starts with its time in seconds (>= 0)");
      if (!s.rows_.empty() && *when <= s.rows_.back().seconds) {
        return fail("row times must increase");
      }
      if (t.size() - 1 != s.columns_.size()) {
        return fail("expected " + std::to_string(s.columns_.size()) + " values, found " +
                    std::to_string(t.size() - 1));
      }
      Row row;
      row.seconds = *when;
      for (std::size_t i = 1; i < t.size(); ++i) {
        const auto v = integer(t[i]);
        if (!v || *v < 0 || *v > 255) {
          return fail("raw values are integers 0..255, not '" + std::string(t[i]) + "'");
        }
        row.values.push_back(static_cast<std::uint8_t>(*v));
      }
      s.rows_.push_back(std::move(row));
    } else {
      return fail("unknown statement '" + std::string(t[0]) + "'");
    }
  }
  lineNo = 0;
  if (s.rows_.empty()) {
    if (error) *error = "the script has no rows";
    return std::nullopt;
  }
  std::stable_sort(s.events_.begin(), s.events_.end(),
                   [](const Event& a, const Event& b) { return a.seconds < b.seconds; });
  return s;
}

SensorFrame RawScript::at(double seconds) const {
  double x = seconds < 0 ? 0 : seconds;
  const double period = durationSeconds();
  if (repeat_ && period > 0) x = std::fmod(x, period);
  SensorFrame f;
  f.raw.fill(default_);
  const auto next = std::upper_bound(rows_.begin(), rows_.end(), x,
                                     [](double v, const Row& r) { return v < r.seconds; });
  if (next == rows_.begin() || next == rows_.end()) {
    const Row& r = next == rows_.begin() ? rows_.front() : rows_.back();
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      f.raw[static_cast<std::size_t>(columns_[i])] = r.values[i];
    }
  } else {
    const Row& b = *next;
    const Row& a = *(next - 1);
    const double k = (x - a.seconds) / (b.seconds - a.seconds);
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      const double v = a.values[i] + (static_cast<double>(b.values[i]) - a.values[i]) * k;
      f.raw[static_cast<std::size_t>(columns_[i])] = static_cast<std::uint8_t>(std::lround(v));
    }
  }
  for (const Event& e : events_) {
    if (e.seconds > x) break;
    if (e.kind == Event::Kind::Switch) {
      f.switchPressed = e.on;
    } else {
      f.plugged = e.on;
    }
  }
  return f;
}

}  // namespace director::glove
