// SPDX-License-Identifier: MIT
/// @file
/// @brief Raw eye scripts: timed raw pupil/CR values in a small text
///        format, interpolated linearly, as an EyeSensorSource.
///
/// Format (one key per line; docs/eyetracker.md "Raw motion scripts"):
///
///     # comment; blank lines are ignored
///     # TIME  PUPIL_H PUPIL_V CR_H  CR_V  DIAMETER   (seconds, eye-image px)
///     0.0     256.3   120.5   250.0 118.0 40.0
///     1.0     270.0   125.0   252.0 118.5 40.0
///     1.2     lost                  # no pupil lock from 1.2 s ...
///     1.35    270.0   125.0   252.0 118.5 40.0   # ... to 1.35 s
///     loop 2.0                      # optional, last: repeat every 2 s
///
/// Times are seconds from the script's origin, strictly increasing, >= 0.
/// Between two tracked keys every value is interpolated linearly; from a
/// `lost` key to the next key there is no track; from a tracked key to a
/// `lost` key the tracked values hold. Before the first key the first
/// holds; after the last the last holds, or with `loop P` time wraps
/// modulo P (P >= the last key's time) and the span from the last key to
/// P + the first key's time is interpolated too, so a loop is seamless.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "emulators/eyetracker/sensor_source.hpp"

namespace director::eye {

class RawEyeScript {
 public:
  struct Key {
    double timeS = 0.0;
    EyeReading reading;  ///< reading.tracking == false for a `lost` key
  };

  /// Parses the text. On failure `error` says which line and why.
  [[nodiscard]] static std::optional<RawEyeScript> parse(std::string_view text, Status* error);

  /// The reading `seconds` after the origin.
  [[nodiscard]] EyeReading at(double seconds) const;

  [[nodiscard]] const std::vector<Key>& keys() const { return keys_; }
  [[nodiscard]] std::optional<double> loopPeriodS() const { return loop_; }
  /// Seconds the script spans (its loop period, or its last key's time).
  [[nodiscard]] double durationS() const;

 private:
  RawEyeScript() = default;
  std::vector<Key> keys_;
  std::optional<double> loop_;
};

/// Built in when no script is given (`director emulate eye` without
/// `--motion`): a ten-second loop that fixates the nine calibration
/// targets of §5 in reading order (one second each, 60 ms saccades, the
/// corneal reflection moving a fifth as far as the pupil) with one 150 ms
/// blink, centred on the §2.8 example values.
[[nodiscard]] std::string_view defaultRawEyeScript();

/// A RawEyeScript as a sensor source; script time 0 is `origin`.
class ScriptedEyeSource final : public EyeSensorSource {
 public:
  explicit ScriptedEyeSource(RawEyeScript script, Instant origin = kTimeZero)
      : script_(std::move(script)), origin_(origin) {}
  EyeReading readingAt(Instant t) override { return script_.at(toSeconds(t - origin_)); }
  void setOrigin(Instant origin) { origin_ = origin; }
  [[nodiscard]] const RawEyeScript& script() const { return script_; }

 private:
  RawEyeScript script_;
  Instant origin_;
};

}  // namespace director::eye
