// SPDX-License-Identifier: MIT
/// @file
/// @brief Speech as events: recognised words with their instants, the
///        interface a speech recogniser implements, and transcripts (timed
///        text) that stand in for one.
///
/// The master controller never asks for speech; utterances arrive on their
/// own, carrying the instants at which the words were spoken, and are
/// fused with gestures by those instants (chapter 5: "the two streams
/// should be handled asynchronously").
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/executor.hpp"
#include "core/status.hpp"
#include "core/time.hpp"

namespace director::control {

struct Word {
  std::string text;
  Instant start{};
  Instant end{};
};

struct Utterance {
  std::vector<Word> words;
  Instant start{};  ///< first word's start
  Instant end{};    ///< last word's end
  /// "fly like this": the words joined by single spaces.
  [[nodiscard]] std::string text() const;
};

/// A source of timed words (ARCHITECTURE.md: "Speech is a source of timed
/// words"): transcripts, typed lines and the recogniser on audio or a
/// microphone (speech/) all push each utterance, once recognised (at or
/// after its end), to the handler, on the thread of the executor the
/// consumer runs on. Push-based: no source is ever asked for words, so a
/// real-time event loop never blocks on one. Every word carries its start
/// and end instant in the rig's time base; the controller spots commands
/// inside the utterance and fuses by those instants, never by the time
/// the utterance arrived (docs/director.md § Speech sources).
class SpeechSource {
 public:
  using Handler = std::function<void(const Utterance&)>;
  virtual ~SpeechSource() = default;
  virtual void setHandler(Handler handler) = 0;
};

/// Lines typed by a person (a terminal, a web page's text box): each line
/// becomes an utterance the moment it is entered. Typing has no word
/// instants, so every word starts and ends at the line's instant `at`
/// (the utterance has no duration); a "like this" typed while or just
/// after gesturing fuses with the gesture through the fusion window.
class TypedLines final : public SpeechSource {
 public:
  void setHandler(Handler handler) override { handler_ = std::move(handler); }
  /// Delivers `line` (words split on blanks) as entered at `at`; blank
  /// lines are ignored. Call on the consumer's thread.
  void line(std::string_view text, Instant at);

 private:
  Handler handler_;
};

/// An utterance and the instant it is delivered at (a recogniser's
/// decision, or the utterance's end plus a latency).
struct TimedUtterance {
  Utterance utterance;
  Instant deliverAt{};
};

/// Parses a transcript: one utterance per line,
///   START END word word ...          (seconds; words spread evenly)
///   START END word@T word@T ...      (each word's start given; it lasts
///                                     until the next word or END)
/// Blank lines and '#' comments are skipped. Instants are seconds from
/// `origin`. Errors name the line.
[[nodiscard]] std::vector<Utterance> parseTranscript(std::string_view text, Status& status,
                                                     Instant origin = kTimeZero);

/// A SpeechSource that plays a transcript on an Executor: each utterance is
/// delivered at its end plus `latency` (what a recogniser would add).
class TranscriptPlayer final : public SpeechSource {
 public:
  TranscriptPlayer(Executor& executor, std::vector<Utterance> utterances,
                   Duration latency = std::chrono::milliseconds(300));
  /// Each utterance at its own delivery instant (a recogniser's output
  /// replayed in virtual time).
  TranscriptPlayer(Executor& executor, std::vector<TimedUtterance> utterances);
  void setHandler(Handler handler) override { handler_ = std::move(handler); }
  /// Schedules every delivery (call once, after setHandler).
  void start();
  [[nodiscard]] std::size_t delivered() const { return delivered_; }

 private:
  Executor& executor_;
  std::vector<TimedUtterance> utterances_;
  Handler handler_;
  std::vector<std::unique_ptr<Timer>> timers_;
  std::size_t delivered_ = 0;
};

}  // namespace director::control
