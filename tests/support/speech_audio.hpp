// SPDX-License-Identifier: MIT
/// @file
/// @brief Test audio made in the test: espeak-ng speaks, sox makes noise, and clips are laid out on
///        a timeline at known instants (16 kHz mono).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/status.hpp"
#include "io/file.hpp"
#include "speech/audio.hpp"
#include "speech/recogniser.hpp"

namespace director::speech::testing {

inline std::string scratch(const std::string& name) {
  return "/tmp/director-speech-" + std::to_string(::getpid()) + "-" + name;
}

/// `text` spoken by espeak-ng with `voice` at `wpm` words per minute,
/// read back through speech::parseAudio and resampled to 16 kHz.
inline std::vector<std::int16_t> speak(const std::string& text, const std::string& voice = "en-us+klatt",
                                       int wpm = 160) {
  const std::string wav = scratch("say.wav");
  const std::string cmd = "espeak-ng -v " + voice + " -s " + std::to_string(wpm) + " -w " + wav +
                          " \"" + text + "\"";
  if (std::system(cmd.c_str()) != 0) return {};
  Status status;
  const auto bytes = io::readFile(wav, status, kMaxAudioFileBytes);
  std::remove(wav.c_str());
  if (!status) return {};
  auto clip = parseAudio(bytes, false, status);
  if (!status) return {};
  return resample(clip, kSampleRateHz).samples;
}

/// `seconds` of noise from sox (`kind`: whitenoise, pinknoise, brownnoise).
inline std::vector<std::int16_t> soxNoise(double seconds, const std::string& kind = "pinknoise",
                                          int seed = 1) {
  const std::string raw = scratch("noise.raw");
  const std::string cmd = "sox -R -n -r 16000 -b 16 -c 1 -e signed-integer -t raw " + raw +
                          " synth " + std::to_string(seconds) + " " + kind + " vol 0.3" +
                          " 2>/dev/null; true";
  (void)seed;
  if (std::system(cmd.c_str()) != 0) return {};
  Status status;
  const auto bytes = io::readFile(raw, status, kMaxAudioFileBytes);
  std::remove(raw.c_str());
  if (!status) return {};
  return parseAudio(bytes, true, status).samples;
}

/// A command of the table in its fullest words: each element's first
/// choice, optional words included, optional slots (a modifier) left out
/// ("flap your wings", "puff up", "reset the view").
inline std::string commandWords(const control::Grammar::Rule& rule) {
  std::string out;
  for (const auto& e : rule.elements) {
    if (e.choices.empty() || (e.optional && !e.slot.empty())) continue;
    out += (out.empty() ? "" : " ") + e.choices.front();
  }
  return out;
}

/// A timeline of silence with clips placed at given seconds.
struct Timeline {
  std::vector<std::int16_t> samples;
  void place(const std::vector<std::int16_t>& clip, double atSeconds) {
    const auto at = static_cast<std::size_t>(std::llround(atSeconds * kSampleRateHz));
    if (samples.size() < at + clip.size()) samples.resize(at + clip.size(), 0);
    for (std::size_t i = 0; i < clip.size(); ++i) samples[at + i] = clip[i];
  }
  void pad(double seconds) {
    samples.resize(samples.size() + static_cast<std::size_t>(seconds * kSampleRateHz), 0);
  }
  [[nodiscard]] double seconds() const {
    return static_cast<double>(samples.size()) / kSampleRateHz;
  }
};

/// The power of the samples louder than a tenth of the peak (the speech).
inline double speechPower(const std::vector<std::int16_t>& s) {
  double peak = 0.0;
  for (auto v : s) peak = std::max(peak, std::abs(static_cast<double>(v)));
  double sum = 0.0;
  std::size_t n = 0;
  for (auto v : s) {
    if (std::abs(static_cast<double>(v)) > peak / 10.0) {
      sum += static_cast<double>(v) * v;
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

/// `speech` with `noise` (looped) added at `snrDb` below the speech power.
inline std::vector<std::int16_t> mix(const std::vector<std::int16_t>& speech,
                                     const std::vector<std::int16_t>& noise, double snrDb) {
  double np = 0.0;
  for (auto v : noise) np += static_cast<double>(v) * v;
  np /= static_cast<double>(std::max<std::size_t>(1, noise.size()));
  const double gain = std::sqrt(speechPower(speech) / std::pow(10.0, snrDb / 10.0) / np);
  std::vector<std::int16_t> out(speech.size());
  for (std::size_t i = 0; i < speech.size(); ++i) {
    const double v = speech[i] + gain * noise[i % noise.size()];
    out[i] = static_cast<std::int16_t>(std::lround(std::clamp(v, -32768.0, 32767.0)));
  }
  return out;
}

/// Where a clip's speech starts and ends (samples over a twentieth of
/// its peak), seconds from the clip's start.
inline std::pair<double, double> voicedSpan(const std::vector<std::int16_t>& s) {
  double peak = 0.0;
  for (auto v : s) peak = std::max(peak, std::abs(static_cast<double>(v)));
  std::size_t a = 0, b = s.size();
  while (a < s.size() && std::abs(static_cast<double>(s[a])) < peak / 20.0) ++a;
  while (b > a && std::abs(static_cast<double>(s[b - 1])) < peak / 20.0) --b;
  return {static_cast<double>(a) / kSampleRateHz, static_cast<double>(b) / kSampleRateHz};
}

}  // namespace director::speech::testing
