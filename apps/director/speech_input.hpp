// SPDX-License-Identifier: MIT
/// @file
/// @brief Audio files and recogniser options for the commands that take speech (`director listen`,
///        `director direct --speech`, `director live --speech|--mic`, scenarios' speech:), and
///        audio delivered on the wall clock to a LiveSpeech (a microphone, or a file played as
///        one would capture it).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "core/executor.hpp"
#include "io/audio_capture.hpp"
#include "io/runner.hpp"
#include "speech/audio.hpp"
#include "speech/live_speech.hpp"
#include "speech/recogniser.hpp"

namespace director::app {

/// A WAV (or .raw/.pcm: 16 kHz s16le mono) file as 16 kHz mono samples.
[[nodiscard]] speech::AudioClip loadSpeechAudio(const std::string& path, Status& status);

/// The recogniser's tuning options on a command line.
void addRecogniserOptions(CLI::App* app, speech::RecogniserConfig& config);

/// A recogniser for the controller's command table.
[[nodiscard]] std::unique_ptr<speech::Recogniser> makeCommandRecogniser(
    const speech::RecogniserConfig& config, Status& status);

/// Audio on the wall clock into a LiveSpeech: an ALSA capture device, or a
/// file played as a sound card would deliver it (320 samples every 20 ms on
/// absolute deadlines from `origin`). `ended` runs once on the runner's
/// thread after the last utterance of the audio has been decided: at the
/// file's end, at the capture's limit, or on a capture error (its reason).
class LiveAudioFeed {
 public:
  using Ended = std::function<void(Status why)>;
  /// `seconds` > 0 ends the capture after that much audio.
  static std::unique_ptr<LiveAudioFeed> microphone(io::RealtimeRunner& runner,
                                                   speech::LiveSpeech& speech,
                                                   const std::string& device, double seconds,
                                                   Ended ended, Status& status);
  static std::unique_ptr<LiveAudioFeed> file(io::RealtimeRunner& runner, speech::LiveSpeech& speech,
                                             const std::string& path, Instant origin, Ended ended,
                                             Status& status);
  ~LiveAudioFeed();  ///< stops
  LiveAudioFeed(const LiveAudioFeed&) = delete;
  LiveAudioFeed& operator=(const LiveAudioFeed&) = delete;

  /// Stops delivering audio (what was delivered is still decided).
  void stop();
  /// Audio delivered so far, seconds.
  [[nodiscard]] double seconds() const;

 private:
  LiveAudioFeed(io::RealtimeRunner& runner, speech::LiveSpeech& speech, Ended ended);
  void end(Status why);

  io::RealtimeRunner& runner_;
  speech::LiveSpeech& speech_;
  Ended ended_;
  std::unique_ptr<io::AudioCapture> capture_;
  speech::AudioClip clip_;
  std::unique_ptr<PeriodicTimer> feeder_;
  std::size_t fed_ = 0;
  bool ending_ = false;
};

}  // namespace director::app
