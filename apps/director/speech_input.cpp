// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements speech_input.hpp: Audio files and recogniser options for the commands that
///        take speech (`director listen`, `director direct --speech`, scenarios' speech:).
#include "apps/director/speech_input.hpp"

#include "core/director/commands.hpp"
#include "io/file.hpp"

namespace director::app {

speech::AudioClip loadSpeechAudio(const std::string& path, Status& status) {
  const auto bytes = io::readFile(path, status, speech::kMaxAudioFileBytes);
  if (!status) return {};
  const bool raw = path.ends_with(".raw") || path.ends_with(".pcm");
  auto clip = speech::parseAudio(bytes, raw, status);
  if (!status) {
    status = {status.code(), path + ": " + std::string(status.reason())};
    return {};
  }
  return speech::resample(clip, speech::kSampleRateHz);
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

}  // namespace director::app
