// SPDX-License-Identifier: MIT
/// @file
/// @brief Audio as the recogniser takes it: 16 kHz mono 16-bit samples,
///        from a WAV file's bytes (PCM 8/16/24/32-bit or float, any rate,
///        any channels: mixed down and resampled) or from raw 16 kHz s16le.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/bytes.hpp"
#include "core/status.hpp"

namespace director::speech {

struct AudioClip {
  int rateHz = 16000;
  std::vector<std::int16_t> samples;  ///< mono
  [[nodiscard]] double seconds() const {
    return static_cast<double>(samples.size()) / static_cast<double>(rateHz);
  }
};

/// The most an audio file (`director listen --audio`, `direct --speech`, a
/// scenario's speech: {audio}) may hold: 256 MiB, 2.3 hours at 16 kHz mono
/// 16-bit, 25 minutes of 44.1 kHz stereo; read whole, then converted, so a
/// clip costs about three times its file (docs/limits.md).
inline constexpr std::uint64_t kMaxAudioFileBytes = 256U << 20;

/// A WAV file's contents, or raw 16 kHz s16le mono when `raw` (files
/// named .raw or .pcm). Errors say what the file holds instead.
[[nodiscard]] AudioClip parseAudio(bytes::ByteSpan data, bool raw, Status& status);

/// Resampled to `rateHz` by a windowed-sinc (Blackman, 32 zero crossings)
/// low-pass at the lower Nyquist frequency; the identity at equal rates.
[[nodiscard]] AudioClip resample(const AudioClip& clip, int rateHz);

/// An audio file's bytes at `rateHz`: raw 16 kHz s16le when `fileName`
/// ends in .raw or .pcm, else WAV (parseAudio), then resampled. What every
/// command and scenario that takes an audio file does with it.
[[nodiscard]] AudioClip decodeAudioFile(bytes::ByteSpan data, std::string_view fileName,
                                        int rateHz, Status& status);

}  // namespace director::speech
