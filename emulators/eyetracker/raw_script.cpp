// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements raw_script.hpp: Raw eye scripts.
#include "emulators/eyetracker/raw_script.hpp"

#include <cmath>

#include "core/text.hpp"

namespace director::eye {
namespace {

using text::parseNumber;
using text::trim;
using text::words;

EyeReading lerp(const EyeReading& a, const EyeReading& b, double f) {
  auto mix = [f](double x, double y) { return x + (y - x) * f; };
  return EyeReading{mix(a.pupilH, b.pupilH),
                    mix(a.pupilV, b.pupilV),
                    mix(a.crH, b.crH),
                    mix(a.crV, b.crV),
                    mix(a.pupilDiameter, b.pupilDiameter),
                    true};
}

/// The reading between key a (at ta) and key b (at tb > ta), at t in [ta, tb).
EyeReading between(const RawEyeScript::Key& a, double ta, const RawEyeScript::Key& b, double tb,
                   double t) {
  if (!a.reading.tracking) return a.reading;
  if (!b.reading.tracking || tb <= ta) return a.reading;
  return lerp(a.reading, b.reading, (t - ta) / (tb - ta));
}

}  // namespace

std::optional<RawEyeScript> RawEyeScript::parse(std::string_view text, Status* error) {
  RawEyeScript script;
  int lineNumber = 0;
  auto fail = [&](const std::string& why) -> std::optional<RawEyeScript> {
    if (error) {
      *error = Status(Errc::InvalidArgument,
                      "eye script line " + std::to_string(lineNumber) + ": " + why);
    }
    return std::nullopt;
  };
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++lineNumber;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string_view> w = words(line);
    if (script.loop_) return fail("nothing may follow the 'loop' line");
    if (w[0] == "loop") {
      if (w.size() != 2) return fail("expected 'loop PERIOD_SECONDS'");
      const auto period = parseNumber(w[1]);
      if (!period || *period <= 0.0) return fail("the loop period must be a positive number");
      if (script.keys_.empty()) return fail("'loop' needs at least one key before it");
      if (*period < script.keys_.back().timeS) {
        return fail("the loop period is shorter than the last key's time");
      }
      script.loop_ = *period;
      continue;
    }
    const auto t = parseNumber(w[0]);
    if (!t) return fail("expected a time in seconds, got '" + std::string(w[0]) + "'");
    if (*t < 0.0) return fail("times cannot be negative");
    if (!script.keys_.empty() && *t <= script.keys_.back().timeS) {
      return fail("times must increase (previous key at " +
                  std::to_string(script.keys_.back().timeS) + " s)");
    }
    Key key;
    key.timeS = *t;
    if (w.size() == 2 && w[1] == "lost") {
      key.reading.tracking = false;
    } else if (w.size() == 6) {
      double v[5];
      for (std::size_t i = 0; i < 5; ++i) {
        const auto x = parseNumber(w[i + 1]);
        if (!x) return fail("'" + std::string(w[i + 1]) + "' is not a number");
        v[i] = *x;
      }
      if (v[4] < 0.0) return fail("the pupil diameter cannot be negative");
      key.reading = EyeReading{v[0], v[1], v[2], v[3], v[4], true};
    } else {
      return fail("expected 'TIME PUPIL_H PUPIL_V CR_H CR_V DIAMETER' or 'TIME lost' (" +
                  std::to_string(w.size()) + " fields)");
    }
    script.keys_.push_back(key);
  }
  if (script.keys_.empty()) {
    if (error) *error = Status(Errc::InvalidArgument, "the eye script has no keys");
    return std::nullopt;
  }
  return script;
}

double RawEyeScript::durationS() const {
  return loop_ ? *loop_ : keys_.back().timeS;
}

EyeReading RawEyeScript::at(double seconds) const {
  const Key& first = keys_.front();
  const Key& last = keys_.back();
  double t = seconds;
  if (loop_) {
    t = std::fmod(seconds, *loop_);
    if (t < 0.0) t += *loop_;
    // The wrap span: from the last key to the first key one period later.
    if (t >= last.timeS) return between(last, last.timeS, first, first.timeS + *loop_, t);
    if (t < first.timeS) {
      return between(last, last.timeS - *loop_, first, first.timeS, t);
    }
  } else {
    if (t <= first.timeS) return first.reading;
    if (t >= last.timeS) return last.reading;
  }
  // The last key at or before t (binary search; keys are sorted).
  std::size_t lo = 0;
  std::size_t hi = keys_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (keys_[mid].timeS <= t ? lo : hi) = mid;
  }
  return between(keys_[lo], keys_[lo].timeS, keys_[hi], keys_[hi].timeS, t);
}

std::string_view defaultRawEyeScript() {
  return R"(# Nine-point tour (spec §5 target order 0..8, row 0 at the top), one
# second per target, 60 ms saccades, one 150 ms blink, looping every 10 s.
# TIME  PUPIL_H PUPIL_V  CR_H   CR_V   DIAMETER  (seconds; eye-image px)
 0.00   241.3  110.5   247.0  116.0  40.0   # target 0
 0.94   241.3  110.5   247.0  116.0  40.0
 1.00   256.3  110.5   250.0  116.0  40.0   # target 1
 1.94   256.3  110.5   250.0  116.0  40.0
 2.00   271.3  110.5   253.0  116.0  40.0   # target 2
 2.94   271.3  110.5   253.0  116.0  40.0
 3.00   241.3  120.5   247.0  118.0  40.0   # target 3
 3.94   241.3  120.5   247.0  118.0  40.0
 4.00   256.3  120.5   250.0  118.0  40.0   # target 4 (the §2.8 example values)
 4.40   lost                                # 150 ms blink
 4.55   256.3  120.5   250.0  118.0  40.0
 4.94   256.3  120.5   250.0  118.0  40.0
 5.00   271.3  120.5   253.0  118.0  40.0   # target 5
 5.94   271.3  120.5   253.0  118.0  40.0
 6.00   241.3  130.5   247.0  120.0  40.0   # target 6
 6.94   241.3  130.5   247.0  120.0  40.0
 7.00   256.3  130.5   250.0  120.0  40.0   # target 7
 7.94   256.3  130.5   250.0  120.0  40.0
 8.00   271.3  130.5   253.0  120.0  40.0   # target 8
 8.94   271.3  130.5   253.0  120.0  40.0
 9.00   256.3  120.5   250.0  118.0  40.0   # back to the centre
 9.94   256.3  120.5   250.0  118.0  40.0
loop 10
)";
}

}  // namespace director::eye
