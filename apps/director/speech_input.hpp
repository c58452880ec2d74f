// SPDX-License-Identifier: MIT
/// @file
/// @brief Audio files and recogniser options for the commands that take speech (`director listen`,
///        `director direct --speech`, scenarios' speech:).
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "speech/audio.hpp"
#include "speech/recogniser.hpp"

namespace director::app {

/// A WAV (or .raw/.pcm: 16 kHz s16le mono) file as 16 kHz mono samples.
[[nodiscard]] speech::AudioClip loadSpeechAudio(const std::string& path, Status& status);

/// The recogniser's tuning options on a command line.
void addRecogniserOptions(CLI::App* app, speech::RecogniserConfig& config);

/// A recogniser for the controller's command table.
[[nodiscard]] std::unique_ptr<speech::Recogniser> makeCommandRecogniser(
    const speech::RecogniserConfig& config, Status& status);

}  // namespace director::app
