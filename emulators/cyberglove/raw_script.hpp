// SPDX-License-Identifier: MIT
/// @file
/// @brief Raw-value scripts: timed raw sensor readings with linear
///        interpolation, plus wrist-switch and plug events, as a small text
///        format. The emulator's `--motion` source until the body model's
///        forward model is wired in, and a fixture format for driver
///        regression tests.
///
/// Format (docs/cyberglove.md § "Raw-value scripts"), one statement a line,
/// `#` starts a comment:
///
///     sensors 18              # columns = §5.1 record order (22: §5.2)
///     columns wrist_pitch wrist_yaw   # or: any sensor ids, in this order
///     default 128             # value of sensors no column covers (default 128)
///     repeat                  # loop; the period is the last row's time
///     0.0   10 11 12 ...      # time in seconds, then one value per column (0..255)
///     0.5   40 41 42 ...
///     switch 1.25 down        # wrist switch held down / released (up)
///     plugged 3.0 no          # glove cable out / back in (yes)
///
/// Between rows each value moves linearly (rounded to the nearest integer);
/// before the first row the first row holds, after the last the last.
/// Rows must have strictly increasing times; events may come in any order.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "emulators/cyberglove/sensor_source.hpp"

namespace director::glove {

class RawScript {
 public:
  struct Row {
    double seconds = 0;
    std::vector<std::uint8_t> values;  ///< one per column
  };
  struct Event {
    double seconds = 0;
    enum class Kind : std::uint8_t { Switch, Plugged } kind = Kind::Switch;
    bool on = false;  ///< Switch: held down; Plugged: cable in
  };

  /// Parses a script. On failure returns nullopt and sets `error` to
  /// "line N: what is wrong".
  [[nodiscard]] static std::optional<RawScript> parse(std::string_view text, std::string* error);

  /// The frame at `seconds` from the script's start (looped if `repeat`).
  [[nodiscard]] SensorFrame at(double seconds) const;

  [[nodiscard]] const std::vector<Sensor>& columns() const { return columns_; }
  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  [[nodiscard]] const std::vector<Event>& events() const { return events_; }
  [[nodiscard]] bool repeats() const { return repeat_; }
  /// The last row's time (the loop period when repeating).
  [[nodiscard]] double durationSeconds() const { return rows_.empty() ? 0 : rows_.back().seconds; }

 private:
  std::vector<Sensor> columns_;
  std::uint8_t default_ = 128;
  bool repeat_ = false;
  std::vector<Row> rows_;
  std::vector<Event> events_;  ///< sorted by time
};

/// A `SensorSource` playing a script from `start` (instant of script time 0).
class RawScriptSource final : public SensorSource {
 public:
  RawScriptSource(RawScript script, Instant start) : script_(std::move(script)), start_(start) {}
  [[nodiscard]] SensorFrame read(Instant t) override { return script_.at(toSeconds(t - start_)); }
  void restartAt(Instant start) { start_ = start; }
  [[nodiscard]] const RawScript& script() const { return script_; }

 private:
  RawScript script_;
  Instant start_;
};

}  // namespace director::glove
