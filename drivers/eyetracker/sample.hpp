// SPDX-License-Identifier: MIT
/// @file
/// @brief What the eye-tracker driver delivers: one typed sample per
///        record, whichever protocol carried it.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "core/link/link.hpp"
#include "core/timing.hpp"
#include "drivers/eyetracker/asl.hpp"
#include "drivers/eyetracker/iscan.hpp"

namespace director::eye {

enum class EyeProtocol : std::uint8_t {
  Iscan,  ///< ISCAN DQW Raw Binary (§2), the primary protocol (§4)
  Asl,    ///< ASL Serial Out 12-byte records (§3), the optional mode (§4)
};

[[nodiscard]] std::string_view eyeProtocolName(EyeProtocol protocol);  // "iscan" / "asl"
[[nodiscard]] std::optional<EyeProtocol> parseEyeProtocol(std::string_view name);

/// §2.1 / §4: ISCAN 115200 8N1 (every driver seen); §3.1: ASL 57600 8N1.
[[nodiscard]] link::LineSettings defaultLineSettings(EyeProtocol protocol);

/// A horizontal/vertical pair in the unit its field names.
struct EyeVector {
  double h = 0.0;
  double v = 0.0;
  friend bool operator==(const EyeVector&, const EyeVector&) = default;
};

struct EyeSample {
  EyeProtocol protocol = EyeProtocol::Iscan;
  std::uint64_t index = 0;  ///< 0, 1, 2, ... in the order the session delivered them
  /// ISCAN: every tracking channel is zero (§2.6). ASL: the pupil diameter
  /// is zero or less (our choice; the spec names no ASL status, §3.3, §8 q3).
  /// When set, the measurement fields below are empty (never zeros that
  /// look like a reading); `raw` still holds what was sent.
  bool lossOfTrack = false;

  std::optional<EyeVector> pupil;              ///< ISCAN pupil_h/v, eye-image px
  std::optional<EyeVector> cornealReflection;  ///< ISCAN cr_h/v, eye-image px
  /// ISCAN: the pcr_h/v channels if configured, else pupil - CR (§2.6, the
  /// signal pype derives); px.
  std::optional<EyeVector> pupilMinusCr;
  /// ISCAN pupil_diameter channel (px); ASL pupil item (ASL units).
  std::optional<double> pupilDiameter;
  /// ASL horz/vert: point of gaze in eyetrac units (§3.3, units UNCERTAIN).
  std::optional<EyeVector> pointOfGaze;
  std::optional<std::uint16_t> frameNumber;  ///< ASL frame counter (wraps at 65535)
  std::optional<std::uint8_t> aslItem5;      ///< ASL logical byte 5, meaning unknown
  std::optional<std::uint8_t> marker;        ///< ISCAN serin0 channel: last host marker

  std::variant<IscanPacket, AslRecord> raw;
  SampleTiming timing;  ///< firstByte = arrival of the first header byte (§2.7)

  /// The tracker's (h, v) gaze signal, the input of the nine-point
  /// calibration (§5 step 1): P-CR when the layout has it, else the pupil
  /// position (a pupil-only layout, as pype's two-channel one), else ASL's
  /// point of gaze. Empty on loss of track.
  [[nodiscard]] std::optional<EyeVector> gazeSignal() const;
};

/// Fills a sample's measurement fields from an ISCAN packet.
[[nodiscard]] EyeSample sampleFromIscan(const IscanLayout& layout, const IscanPacket& packet);
/// Fills a sample's measurement fields from an ASL record.
[[nodiscard]] EyeSample sampleFromAsl(const AslRecord& record);

}  // namespace director::eye
