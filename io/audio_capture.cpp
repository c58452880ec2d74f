// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements audio_capture.hpp: Audio capture from an ALSA PCM (a microphone, "default", a
///        PulseAudio or PipeWire device through ALSA's pulse plugin, or a PCM defined in an ALSA
///        configuration) as 16 kHz mono 16-bit samples, on a capture thread of its own.
#include "io/audio_capture.hpp"

#include <alsa/asoundlib.h>

#include <optional>
#include <vector>

#include "io/runner.hpp"

namespace director::io {
namespace {

snd_pcm_t* handle(void* p) {
  return static_cast<snd_pcm_t*>(p);
}

}  // namespace

std::unique_ptr<AudioCapture> AudioCapture::open(const std::string& device, Status& status,
                                                 int rateHz, Duration chunk) {
  std::unique_ptr<AudioCapture> c(new AudioCapture);
  snd_pcm_t* pcm = nullptr;
  int err = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_CAPTURE, 0);
  if (err < 0) {
    status = {Errc::IoError, "audio: cannot open capture device '" + device + "': " +
                                 snd_strerror(err) +
                                 " (list devices with 'arecord -L'; the default is 'default')"};
    return nullptr;
  }
  c->pcm_ = pcm;
  c->rateHz_ = rateHz;
  const auto latencyUs = static_cast<unsigned>(
      std::chrono::duration_cast<std::chrono::microseconds>(chunk).count() * 4);
  err = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1,
                           static_cast<unsigned>(rateHz), 1 /* resample */, latencyUs);
  if (err < 0) {
    status = {Errc::IoError, "audio: device '" + device + "' cannot capture 16-bit mono at " +
                                 std::to_string(rateHz) + " Hz: " + snd_strerror(err)};
    return nullptr;
  }
  c->chunkFrames_ = static_cast<std::size_t>(std::max<std::int64_t>(
      1, std::llround(toSeconds(chunk) * static_cast<double>(rateHz))));
  status = Status::ok();
  return c;
}

AudioCapture::~AudioCapture() {
  stop();
  if (pcm_) snd_pcm_close(handle(pcm_));
}

void AudioCapture::start(Chunk onChunk, Ended onEnd) {
  stop_ = false;
  thread_ = std::thread([this, onChunk = std::move(onChunk), onEnd = std::move(onEnd)] {
    run(onChunk, onEnd);
  });
}

void AudioCapture::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void AudioCapture::run(Chunk onChunk, Ended onEnd) {
  snd_pcm_t* pcm = handle(pcm_);
  std::vector<std::int16_t> buf(chunkFrames_);
  std::optional<Instant> first;
  Status why = Status::ok();
  while (!stop_) {
    std::size_t want = chunkFrames_;
    if (limit_ != 0) {
      if (samples_ >= limit_) break;
      want = std::min<std::size_t>(want, static_cast<std::size_t>(limit_ - samples_));
    }
    const snd_pcm_sframes_t n = snd_pcm_readi(pcm, buf.data(), want);
    if (n == -EPIPE || n == -ESTRPIPE || n == -EINTR) {
      // An overrun (the reader fell behind): recover and go on; the
      // samples lost shift later instants, which the recovery cannot know.
      if (snd_pcm_recover(pcm, static_cast<int>(n), 1) < 0) {
        why = {Errc::IoError, std::string("audio: capture failed: ") + snd_strerror(static_cast<int>(n))};
        break;
      }
      continue;
    }
    if (n < 0) {
      why = {Errc::IoError, std::string("audio: capture failed: ") + snd_strerror(static_cast<int>(n))};
      break;
    }
    if (n == 0) continue;
    if (!first) {
      first = monotonicNow() - fromSeconds(static_cast<double>(n) / rateHz_);
    }
    const Instant at = *first + fromSeconds(static_cast<double>(samples_) / rateHz_);
    samples_ += static_cast<std::uint64_t>(n);
    onChunk(std::span<const std::int16_t>(buf.data(), static_cast<std::size_t>(n)), at);
  }
  if (onEnd) onEnd(why);
}

}  // namespace director::io
