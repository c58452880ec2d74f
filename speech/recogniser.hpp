// SPDX-License-Identifier: MIT
/// @file
/// @brief The speech recogniser: PocketSphinx (Debian's 0.8+5prealpha,
///        the `ps_*` API with sphinxbase) with the en-us acoustic model,
///        decoding 16 kHz mono audio against the command grammar of
///        vocabulary.hpp, into utterances of timed words.
///
/// Time: the recogniser reads no clock. Sample k of the stream is at
/// `origin + k / 16 kHz`; a word's start and end are its first and last
/// 10 ms frame; every instant is therefore in the caller's time base (the
/// rig's, when the caller stamps the stream's first sample with it).
///
/// Utterances: an energy voice-activity detector of our own splits the
/// stream. A 10 ms frame's energy (dB, smoothed over 30 ms) is compared
/// with the noise floor, the 10th percentile of the last 3 s of frames:
/// speech starts after `startSpeech` of frames `vadThresholdDb` over the
/// floor, and ends after `endSilence` of frames under half that (the
/// hysteresis keeps an utterance whole in noise, where its quieter
/// phones dip towards the floor). Only an utterance's frames,
/// with `leadSilence` of audio before it, go to the decoder, so frame 0 of
/// every utterance is a known sample and the words' instants are exact to
/// a frame; silence costs no decoding. An utterance is handed to the
/// handler at once (during the feed() that completed it) with the instant
/// of that decision in stream time. Only command words are
/// reported: the garbage path and silences are dropped, so an utterance
/// with no command word in it is not reported at all.
///
/// Threads: one object is used from one thread at a time; feed() does the
/// decoding work (about 0.1–0.2 s of CPU per second of audio, see
/// docs/performance.md § Speech), so a real-time program runs it off its
/// event loop (LiveSpeech).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/director/grammar.hpp"
#include "core/director/utterance.hpp"
#include "core/status.hpp"
#include "core/time.hpp"

namespace director::speech {

inline constexpr int kSampleRateHz = 16000;

struct RecogniserConfig {
  /// Debian's pocketsphinx-en-us.
  std::string acousticModel = "/usr/share/pocketsphinx/model/en-us/en-us";
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
  /// The spotting threshold: probability of one garbage phone against a
  /// command word (vocabulary.hpp). Tuned on the benchmark corpus.
  double garbageProbability = 0.1;
  /// One-word commands ("puff", "bounce") enter the grammar this many
  /// times more readily than longer ones (vocabulary.hpp).
  double shortCommandBoost = 3.0;
  /// Silence that ends an utterance.
  Duration endSilence = std::chrono::milliseconds(200);
  /// Audio kept before the speech's start and given to the decoder.
  Duration leadSilence = std::chrono::milliseconds(200);
  /// Speech that must last this long to start an utterance (clicks do not).
  Duration startSpeech = std::chrono::milliseconds(50);
  /// Speech starts at this many dB over the noise floor, and goes on
  /// while frames stay over half of it.
  double vadThresholdDb = 7.0;
  /// Further decoder options, name then value ("-beam", "1e-48").
  std::vector<std::pair<std::string, std::string>> options;
};

struct RecogniserStats {
  std::uint64_t samples = 0;     ///< fed so far
  std::uint64_t utterances = 0;  ///< reported (with at least one command word)
  std::uint64_t silentUtterances = 0;  ///< speech with no command word in it
  std::uint64_t words = 0;
};

class Recogniser {
 public:
  using Handler = std::function<void(const control::Utterance&, Instant heardAt)>;

  /// Loads the model and builds the grammar from `grammar`; a missing
  /// model or a grammar with no usable word is an error with the reason.
  static std::unique_ptr<Recogniser> create(const RecogniserConfig& config,
                                            const control::Grammar& grammar, Status& status);
  ~Recogniser();
  Recogniser(const Recogniser&) = delete;
  Recogniser& operator=(const Recogniser&) = delete;

  void setHandler(Handler handler) { handler_ = std::move(handler); }
  /// Starts a stream whose first sample is at `origin`.
  void start(Instant origin);
  /// Decodes more of the stream (16 kHz mono, any chunk size).
  void feed(std::span<const std::int16_t> samples);
  /// Ends the stream: an utterance under way is finished and reported.
  void finish();

  [[nodiscard]] const RecogniserStats& stats() const { return stats_; }
  /// Stream time of the next sample.
  [[nodiscard]] Instant position() const;
  /// The command words the grammar holds, and those the dictionary lacks.
  [[nodiscard]] const std::vector<std::string>& words() const { return words_; }
  [[nodiscard]] const std::vector<std::string>& missingWords() const { return missing_; }

 private:
  struct Decoder;
  Recogniser() = default;
  void endUtterance();

  void frame(std::span<const std::int16_t> samples);

  std::unique_ptr<Decoder> decoder_;
  RecogniserConfig config_;
  Handler handler_;
  Instant origin_{};
  bool inUtterance_ = false;
  std::uint64_t uttStartSample_ = 0;  ///< the sample the utterance's frame 0 came from
  // The voice-activity detector.
  std::vector<std::int16_t> pending_;  ///< samples of an incomplete frame
  std::vector<std::int16_t> lead_;     ///< the last leadSilence of audio (ring, frames)
  std::size_t leadFrames_ = 20, startFrames_ = 5, endFrames_ = 20;
  std::size_t speechRun_ = 0, silenceRun_ = 0;
  std::vector<double> recentDb_;     ///< the last 3 s of smoothed frame energies (ring)
  std::size_t recentNext_ = 0;
  double lastDb_[2] = {0.0, 0.0};    ///< the two frames' raw energies before this one
  std::vector<double> scratchDb_;   ///< for the percentile
  RecogniserStats stats_;
  std::vector<std::string> words_;
  std::vector<std::string> missing_;
};

/// Decodes a whole clip (16 kHz mono) at once: every utterance with the
/// stream instant it was heard at. For virtual time and tests.
struct Heard {
  control::Utterance utterance;
  Instant heardAt{};
};
[[nodiscard]] std::vector<Heard> decodeClip(Recogniser& recogniser,
                                            std::span<const std::int16_t> samples, Instant origin);

}  // namespace director::speech
