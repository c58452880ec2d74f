// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements audio.hpp: Audio as the recogniser takes it.
#include "speech/audio.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

namespace director::speech {
namespace {

std::uint32_t le32(bytes::ByteSpan d, std::size_t at) {
  return static_cast<std::uint32_t>(d[at]) | static_cast<std::uint32_t>(d[at + 1]) << 8 |
         static_cast<std::uint32_t>(d[at + 2]) << 16 | static_cast<std::uint32_t>(d[at + 3]) << 24;
}
std::uint16_t le16(bytes::ByteSpan d, std::size_t at) {
  return static_cast<std::uint16_t>(d[at] | d[at + 1] << 8);
}

}  // namespace

AudioClip parseAudio(bytes::ByteSpan d, bool raw, Status& status) {
  AudioClip clip;
  status = Status::ok();
  if (raw) {
    clip.samples.resize(d.size() / 2);
    for (std::size_t i = 0; i < clip.samples.size(); ++i)
      clip.samples[i] = static_cast<std::int16_t>(le16(d, 2 * i));
    return clip;
  }
  const auto bad = [&](const std::string& why) {
    status = {Errc::InvalidArgument, "audio: " + why};
    return AudioClip{};
  };
  if (d.size() < 12 || std::memcmp(d.data(), "RIFF", 4) != 0 || std::memcmp(d.data() + 8, "WAVE", 4) != 0)
    return bad("not a WAV file (RIFF/WAVE header missing; raw 16 kHz s16le needs a .raw name)");
  std::size_t at = 12;
  std::uint16_t format = 0, channels = 0, bits = 0;
  std::uint32_t rate = 0;
  bool haveFormat = false;
  while (at + 8 <= d.size()) {
    const std::uint32_t size = le32(d, at + 4);
    const std::size_t body = at + 8;
    const std::size_t end = std::min(d.size(), body + size);
    if (std::memcmp(d.data() + at, "fmt ", 4) == 0 && size >= 16 && body + 16 <= d.size()) {
      format = le16(d, body);
      channels = le16(d, body + 2);
      rate = le32(d, body + 4);
      bits = le16(d, body + 14);
      if (format == 0xFFFE && size >= 26 && body + 26 <= d.size()) format = le16(d, body + 24);
      haveFormat = true;
    } else if (std::memcmp(d.data() + at, "data", 4) == 0) {
      if (!haveFormat) return bad("data chunk before the fmt chunk");
      const bool pcm = format == 1, floating = format == 3;
      if ((!pcm && !floating) || channels == 0 || rate == 0 ||
          (pcm && bits != 8 && bits != 16 && bits != 24 && bits != 32) || (floating && bits != 32))
        return bad("unsupported WAV encoding (format " + std::to_string(format) + ", " +
                   std::to_string(bits) + " bits): PCM 8/16/24/32-bit or 32-bit float");
      const std::size_t width = bits / 8u, frame = width * channels;
      const std::size_t frames = (end - body) / frame;
      clip.rateHz = static_cast<int>(rate);
      clip.samples.resize(frames);
      for (std::size_t i = 0; i < frames; ++i) {
        double sum = 0.0;
        for (std::size_t ch = 0; ch < channels; ++ch) {
          const std::size_t p = body + i * frame + ch * width;
          double v = 0.0;
          if (floating) {
            float f = 0.0F;
            const std::uint32_t u = le32(d, p);
            std::memcpy(&f, &u, 4);
            v = f;
          } else if (bits == 8) {
            v = (static_cast<int>(d[p]) - 128) / 128.0;
          } else if (bits == 16) {
            v = static_cast<std::int16_t>(le16(d, p)) / 32768.0;
          } else if (bits == 24) {
            const std::int32_t x = static_cast<std::int32_t>(
                (static_cast<std::uint32_t>(d[p]) << 8) | (static_cast<std::uint32_t>(d[p + 1]) << 16) |
                (static_cast<std::uint32_t>(d[p + 2]) << 24));
            v = x / 2147483648.0;
          } else {
            v = static_cast<std::int32_t>(le32(d, p)) / 2147483648.0;
          }
          sum += v;
        }
        const double m = std::clamp(sum / channels * 32768.0, -32768.0, 32767.0);
        clip.samples[i] = static_cast<std::int16_t>(std::lround(m));
      }
      return clip;
    }
    at = body + size + (size & 1u);
  }
  return bad("no data chunk");
}

AudioClip resample(const AudioClip& in, int rateHz) {
  if (in.rateHz == rateHz || in.samples.empty()) {
    AudioClip same = in;
    same.rateHz = rateHz;
    return same;
  }
  AudioClip out;
  out.rateHz = rateHz;
  const double ratio = static_cast<double>(rateHz) / in.rateHz;
  const double cutoff = std::min(1.0, ratio);  // of the input's Nyquist
  constexpr int kZeros = 32;
  const double halfWidth = kZeros / cutoff;  // input samples each side
  const auto n = static_cast<std::size_t>(std::floor(static_cast<double>(in.samples.size()) * ratio));
  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double center = static_cast<double>(i) / ratio;
    const auto lo = static_cast<std::ptrdiff_t>(std::ceil(center - halfWidth));
    const auto hi = static_cast<std::ptrdiff_t>(std::floor(center + halfWidth));
    double acc = 0.0;
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(lo, 0);
         k <= std::min<std::ptrdiff_t>(hi, static_cast<std::ptrdiff_t>(in.samples.size()) - 1); ++k) {
      const double x = static_cast<double>(k) - center;
      const double arg = std::numbers::pi * x * cutoff;
      const double sinc = x == 0.0 ? 1.0 : std::sin(arg) / arg;
      const double w = 0.42 + 0.5 * std::cos(std::numbers::pi * x / halfWidth) +
                       0.08 * std::cos(2.0 * std::numbers::pi * x / halfWidth);
      acc += in.samples[static_cast<std::size_t>(k)] * cutoff * sinc * w;
    }
    out.samples[i] = static_cast<std::int16_t>(std::lround(std::clamp(acc, -32768.0, 32767.0)));
  }
  return out;
}

}  // namespace director::speech
