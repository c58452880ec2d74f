// SPDX-License-Identifier: MIT
/// @file
/// @brief What the emulated eye tracker's camera sees at an instant: the
///        interface between a motion source and the device model.
///
/// The device model asks its source once per video field. Sources:
/// `ScriptedEyeSource` (raw_script.hpp: timed raw values from a text
/// script, for tests and `director emulate eye --raw-motion`), and
/// `rig::SubjectEyeSource` (rig/devices/eye.hpp: the body model's gaze,
/// turned into raw offsets by the inverse of the nine-point calibration,
/// spec §5; `director emulate eye --motion`).
#pragma once

#include <functional>
#include <utility>

#include "core/time.hpp"

namespace director::eye {

/// One camera field's raw measurement, in eye-image pixels (the tracker's
/// units before scaling to tenths, spec §2.3).
struct EyeReading {
  double pupilH = 0.0;  ///< pupil centre
  double pupilV = 0.0;
  double crH = 0.0;  ///< corneal reflection centre
  double crV = 0.0;
  double pupilDiameter = 0.0;
  /// False when the tracker has no pupil lock (blink, pupil lost): the
  /// device then sends its loss-of-track record (§2.6, §4) and the values
  /// above are ignored.
  bool tracking = true;
  friend bool operator==(const EyeReading&, const EyeReading&) = default;
};

class EyeSensorSource {
 public:
  virtual ~EyeSensorSource() = default;
  /// The reading at instant `t` (the field's sample instant). Called with
  /// non-decreasing `t`; must be cheap (once per field).
  [[nodiscard]] virtual EyeReading readingAt(Instant t) = 0;
};

/// A source from a function: for tests and for wiring a model quickly.
class FunctionEyeSource final : public EyeSensorSource {
 public:
  explicit FunctionEyeSource(std::function<EyeReading(Instant)> f) : f_(std::move(f)) {}
  EyeReading readingAt(Instant t) override { return f_(t); }

 private:
  std::function<EyeReading(Instant)> f_;
};

}  // namespace director::eye
