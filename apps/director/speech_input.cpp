// SPDX-License-Identifier: MIT
#include "apps/director/speech_input.hpp"

#include "core/director/commands.hpp"
#include "io/file.hpp"

namespace director::app {

speech::AudioClip loadSpeechAudio(const std::string& path, Status& status) {
  const auto bytes = io::readFile(path, status);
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
  app->add_option_function<int>(
         "--end-silence-ms", [&c](int ms) { c.endSilence = std::chrono::milliseconds(ms); },
         "Silence that ends an utterance (default 200)");
  app->add_option("--model", c.acousticModel, "PocketSphinx acoustic model directory")
      ->capture_default_str();
  app->add_option("--dict", c.dictionary, "Pronunciation dictionary")->capture_default_str();
}

std::unique_ptr<speech::Recogniser> makeCommandRecogniser(const speech::RecogniserConfig& config,
                                                          Status& status) {
  return speech::Recogniser::create(config, control::commandGrammar(), status);
}

}  // namespace director::app
