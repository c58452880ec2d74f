// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements speech_input.hpp: audio files, recogniser options and the wall-clock audio
///        feed of the commands that take speech.
#include "apps/director/speech_input.hpp"

#include <algorithm>
#include <span>

#include "core/director/commands.hpp"
#include "io/file.hpp"

namespace director::app {

speech::AudioClip loadSpeechAudio(const std::string& path, Status& status) {
  const auto bytes = io::readFile(path, status, speech::kMaxAudioFileBytes);
  if (!status) return {};
  auto clip = speech::decodeAudioFile(bytes, path, speech::kSampleRateHz, status);
  if (!status) status = {status.code(), path + ": " + std::string(status.reason())};
  return clip;
}

void addRecogniserOptions(CLI::App* app, speech::RecogniserConfig& c) {
  app->add_option("--garbage", c.garbageProbability,
                  "Spotting threshold: probability of one garbage phone against a command word "
                  "(higher: fewer false commands, more misses)")
      ->capture_default_str();
  app->add_option("--short-boost", c.shortCommandBoost,
                  "How much more readily one-word commands enter the grammar")
      ->capture_default_str();
  app->add_option_function<int>(
         "--end-silence-ms", [&c](int ms) { c.endSilence = std::chrono::milliseconds(ms); },
         "Silence that ends an utterance (default 200)");
  app->add_option_function<std::vector<std::string>>(
      "--decoder-option",
      [&c](const std::vector<std::string>& v) {
        for (const auto& o : v) {
          const auto eq = o.find('=');
          c.options.push_back({o.substr(0, eq), eq == std::string::npos ? "" : o.substr(eq + 1)});
        }
      },
      "A PocketSphinx option NAME=VALUE (e.g. -beam=1e-60); repeatable");
  app->add_option("--vad-threshold-db", c.vadThresholdDb,
                  "Speech starts this many dB over the noise floor (and goes on over half of it)")
      ->capture_default_str();
  app->add_option("--model", c.acousticModel, "PocketSphinx acoustic model directory")
      ->capture_default_str();
  app->add_option("--dict", c.dictionary, "Pronunciation dictionary")->capture_default_str();
}

std::unique_ptr<speech::Recogniser> makeCommandRecogniser(const speech::RecogniserConfig& config,
                                                          Status& status) {
  return speech::Recogniser::create(config, control::commandGrammar(), status);
}

LiveAudioFeed::LiveAudioFeed(io::RealtimeRunner& runner, speech::LiveSpeech& speech, Ended ended)
    : runner_(runner), speech_(speech), ended_(std::move(ended)) {}

LiveAudioFeed::~LiveAudioFeed() {
  stop();
}

std::unique_ptr<LiveAudioFeed> LiveAudioFeed::microphone(io::RealtimeRunner& runner,
                                                         speech::LiveSpeech& speech,
                                                         const std::string& device, double seconds,
                                                         Ended ended, Status& status) {
  std::unique_ptr<LiveAudioFeed> feed(new LiveAudioFeed(runner, speech, std::move(ended)));
  feed->capture_ = io::AudioCapture::open(device, status, speech::kSampleRateHz);
  if (!feed->capture_) return nullptr;
  if (seconds > 0.0)
    feed->capture_->limit(static_cast<std::uint64_t>(seconds * speech::kSampleRateHz));
  LiveAudioFeed* self = feed.get();
  // Chunks and the end arrive on the capture thread; LiveSpeech takes
  // samples from any thread, and the end goes to the runner's.
  feed->capture_->start([self](std::span<const std::int16_t> s, Instant) { self->speech_.push(s); },
                        [self](Status why) {
                          self->runner_.postFromAnyThread([self, why] { self->end(why); });
                        });
  return feed;
}

std::unique_ptr<LiveAudioFeed> LiveAudioFeed::file(io::RealtimeRunner& runner,
                                                   speech::LiveSpeech& speech,
                                                   const std::string& path, Instant origin,
                                                   Ended ended, Status& status) {
  std::unique_ptr<LiveAudioFeed> feed(new LiveAudioFeed(runner, speech, std::move(ended)));
  feed->clip_ = loadSpeechAudio(path, status);
  if (!status) return nullptr;
  LiveAudioFeed* self = feed.get();
  feed->feeder_ = std::make_unique<PeriodicTimer>(runner);
  // 20 ms of audio every 20 ms on absolute deadlines, as a sound card would.
  feed->feeder_->startHz(origin, 50.0, [self](std::int64_t, Instant) {
    const auto& samples = self->clip_.samples;
    const std::size_t n = std::min<std::size_t>(320, samples.size() - self->fed_);
    self->speech_.push(std::span(samples).subspan(self->fed_, n));
    self->fed_ += n;
    if (self->fed_ >= samples.size()) self->end(Status::ok());
  });
  return feed;
}

void LiveAudioFeed::end(Status why) {
  if (ending_) return;
  ending_ = true;
  if (feeder_) feeder_->stop();
  speech_.finish([this, why] {
    runner_.post([this, why] {
      if (ended_) ended_(why);
    });
  });
}

void LiveAudioFeed::stop() {
  if (feeder_) feeder_->stop();
  if (capture_) capture_->stop();
}

double LiveAudioFeed::seconds() const {
  const double samples = capture_ ? static_cast<double>(capture_->samples())
                                  : static_cast<double>(fed_);
  return samples / speech::kSampleRateHz;
}

}  // namespace director::app
