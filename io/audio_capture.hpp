// SPDX-License-Identifier: MIT
/// @file
/// @brief Audio capture from an ALSA PCM (a microphone, "default", a
///        PulseAudio or PipeWire device through ALSA's pulse plugin, or a
///        PCM defined in an ALSA configuration) as 16 kHz mono 16-bit
///        samples, on a capture thread of its own.
///
/// Time: chunk k's first sample is at `first + samples before it / rate`,
/// where `first` is the monotonic instant (the runner's clock) at which
/// the first chunk was complete minus its length: sample instants advance
/// with the audio clock and never drift from one another; the offset to
/// the monotonic clock is fixed at the first chunk.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <thread>

#include "core/status.hpp"
#include "core/time.hpp"

namespace director::io {

class AudioCapture {
 public:
  using Chunk = std::function<void(std::span<const std::int16_t> samples, Instant first)>;
  using Ended = std::function<void(Status why)>;

  /// Opens `device` ("default", "hw:1,0", "plughw:1", a PCM name from the
  /// ALSA configuration) for 16-bit mono capture at `rateHz` (the plug
  /// layer converts where the card cannot). Errors name the device and
  /// ALSA's reason.
  static std::unique_ptr<AudioCapture> open(const std::string& device, Status& status,
                                            int rateHz = 16000,
                                            Duration chunk = std::chrono::milliseconds(50));
  ~AudioCapture();  ///< stops
  AudioCapture(const AudioCapture&) = delete;
  AudioCapture& operator=(const AudioCapture&) = delete;

  /// Starts the capture thread; `onChunk` and then, once, `onEnd` run on it.
  void start(Chunk onChunk, Ended onEnd);
  /// Stops capturing and joins the thread (onEnd gets ok).
  void stop();
  /// Ends the capture after `samples` samples (0: never): what a test or
  /// a bounded recording reads.
  void limit(std::uint64_t samples) { limit_ = samples; }
  [[nodiscard]] std::uint64_t samples() const { return samples_; }
  [[nodiscard]] int rateHz() const { return rateHz_; }

 private:
  AudioCapture() = default;
  void run(Chunk onChunk, Ended onEnd);

  void* pcm_ = nullptr;  ///< snd_pcm_t
  int rateHz_ = 16000;
  std::size_t chunkFrames_ = 800;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> samples_{0};
  std::uint64_t limit_ = 0;
  std::thread thread_;
};

}  // namespace director::io
