// SPDX-License-Identifier: MIT
/// @file
/// @brief A device rig file: the body rig (core/body/rig.hpp: transmitter,
///        which bird sits where) plus which device sits on which link, at
///        what baud and rate, and which calibration file to load. What
///        `director serve --rig` and `director bench` read (docs/rig.md).
///
/// ```yaml
/// name: thesis
/// body:                      # docs/body-model.md § Rig files (no gloves/eye_tracker:
///   transmitter: {...}       #   the devices below say which are worn)
///   birds: [...]
/// flock: {links: [emulator], baud: 115200, birds: 4, rate_hz: 100}
/// gloves:
///   - {side: left, link: emulator, sensors: 18, rate_hz: 85}
/// eye: {link: emulator, protocol: iscan, rate_hz: 60}
/// calibration: subject.yaml  # optional, relative to the rig file
/// model_update: {mode: fixed, hz: 100}   # optional; default: on sample
/// ```
///
/// Sans-I/O: the text is handed in; opening files is the caller's job.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/body/body_model.hpp"
#include "core/body/rig.hpp"
#include "core/body/sides.hpp"
#include "core/status.hpp"
#include "drivers/eyetracker/sample.hpp"
#include "drivers/flock_of_birds/protocol.hpp"

namespace director::rig {

/// The link string that asks for a built-in emulator (on a pty, started by
/// `director serve`; on a SimWire in virtual time).
inline constexpr std::string_view kEmulatorLink = "emulator";
[[nodiscard]] inline bool isEmulator(std::string_view link) { return link == kEmulatorLink; }

struct FlockSpec {
  /// One link: every bird through the master on one RS-232 port (group
  /// mode, flock spec §2.4); N links: one port per unit, in address order.
  std::vector<std::string> links{std::string(kEmulatorLink)};
  int baud = 115200;  ///< the DIP-switch baud (§1.3)
  bool erc = false;   ///< an extended-range controller at FBB address 1, birds at 2..N+1
  int birds = 4;      ///< sensor birds (FBB addresses 1..N, or 2..N+1 with an ERC)
  double measurementRateHz = 100.0;  ///< CHANGE 7 at start; the thesis rig: 100 Hz
  int reportRate = 1;                ///< stream every Nth measurement (§3 REPORT RATE)
  /// Output format: one with position and orientation (position-angles,
  /// position-matrix, position-quaternion).
  fob::Format format = fob::Format::PositionAngles;
};

struct GloveSpec {
  body::Side side = body::Side::Left;
  std::string link{kEmulatorLink};
  int baud = 115200;
  int sensors = 18;  ///< 18 or 22
  double rateHz = 85.0;
};

struct EyeSpec {
  std::string link{kEmulatorLink};
  eye::EyeProtocol protocol = eye::EyeProtocol::Iscan;
  double rateHz = 60.0;  ///< the tracker's field rate (59.94, 60, 120, 240)
  /// 0: the protocol's default (ISCAN 115200, ASL 57600; eyetracker spec §2.1, §3.1).
  int baud = 0;
  [[nodiscard]] int effectiveBaud() const;
};

/// When the body model updates (docs/rig.md § The device layer).
enum class UpdateMode : std::uint8_t {
  /// Each device's sample set updates the parts it feeds as soon as it is
  /// decoded, and the frame is published at once: the default, and what a
  /// latency figure means.
  OnSample,
  /// The thesis's update cycle (3.2.2 f): a periodic timer at `hz` takes
  /// what arrived since the previous cycle.
  Fixed,
};
[[nodiscard]] std::string_view updateModeName(UpdateMode mode);  ///< "on_sample", "fixed"

struct ModelUpdate {
  UpdateMode mode = UpdateMode::OnSample;
  double hz = 100.0;  ///< the cycle's rate (Fixed only)
};

/// The filters when the rig file names none: on sample the newest sample
/// (`latest`), in the fixed cycle the thesis's average of the samples since
/// the previous cycle.
[[nodiscard]] body::BodyModelConfig defaultFilters(UpdateMode mode);

struct RigFile {
  std::string name = "rig";
  /// The body rig. `gloves` and `eyeTracker` follow the device sections.
  body::Rig body = body::defaultRig();
  std::optional<FlockSpec> flock;
  std::vector<GloveSpec> gloves;
  std::optional<EyeSpec> eye;
  /// A calibration file (core/body/calibration.hpp format) as written in
  /// the rig file: relative paths are relative to the rig file's folder.
  std::optional<std::string> calibrationFile;
  ModelUpdate modelUpdate;  ///< on sample, or the thesis's fixed cycle
  /// A device's parts go stale when it has delivered nothing for this
  /// long; nullopt: three of its record periods plus one update period,
  /// at least 100 ms (a loaded machine stalls a process for tens of ms).
  std::optional<Duration> staleAfter;
  /// Every driver's watchdog (no record for this long: reset the device);
  /// nullopt: each driver's default (Flock 250 ms, glove max(250 ms, 8
  /// periods), eye 500 ms).
  std::optional<Duration> watchdog;
  /// The device layer's filters (thesis 3.2.1). On sample, `average` and
  /// `median3+average` are refused: each update takes one new sample, so
  /// there is nothing between two updates to average.
  body::BodyModelConfig filters = defaultFilters(UpdateMode::OnSample);

  [[nodiscard]] const GloveSpec* glove(body::Side side) const;
  /// FBB address of the `i`th sensor bird (0-based), as the flock numbers them.
  [[nodiscard]] int birdAddress(int i) const;
  /// Every link string with the device it belongs to, for printing:
  /// ("flock", ...), ("glove-left", ...), ("eye", ...).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> links() const;
  /// Frames per second the model publishes, nominally: the cycle's rate,
  /// or on sample the sum of the devices' sample-set rates (a flock's bird
  /// set counts once). The stream scheduling rule's F (protocol § 7.1).
  [[nodiscard]] double frameRateHz() const;
  /// The rate a client asks for to get every frame (the bench's client,
  /// `director live`'s controller): the cycle's rate in the fixed cycle; on
  /// sample the protocol's highest rate (§ 9), as frames come at each
  /// device's own instants, sometimes close together.
  [[nodiscard]] double everyFrameClientHz() const;
  /// Every device on a built-in emulator.
  void forceEmulators();
};

/// Parses rig-file YAML. Errors read "<file>:<line>:<column>: <field>:
/// <reason>"; unknown keys are rejected (with the nearest known one).
[[nodiscard]] Status parseRigFile(std::string_view yamlText, std::string_view fileName,
                                  RigFile* out);

/// The thesis rig (scenarios/rig-thesis.yaml) without reading it: four
/// birds on one port, two 18-sensor gloves at 85 Hz, the ISCAN at 60 Hz, all
/// emulated.
[[nodiscard]] RigFile thesisRig();

}  // namespace director::rig
