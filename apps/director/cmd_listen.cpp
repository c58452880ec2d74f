// SPDX-License-Identifier: MIT
/// @file
/// @brief `director listen --audio FILE | --mic [DEVICE]`: the speech recogniser on a file or a
///        microphone; prints every recognised word and every command spotted in it with their
///        instants (text or JSON lines) and a summary.
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/director/commands.hpp"
#include "apps/director/speech_input.hpp"
#include "core/director/commands.hpp"
#include "io/audio_capture.hpp"
#include "io/runner.hpp"
#include "io/signals.hpp"
#include "speech/live_speech.hpp"

namespace director::app {
namespace {

struct ListenOptions {
  std::string audio;
  std::string mic;
  bool micGiven = false;
  std::string format = "text";
  bool realtime = false;
  double seconds = 0.0;
  speech::RecogniserConfig recogniser;
};

double cpuSeconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

class Printer {
 public:
  Printer(bool json, Instant origin) : json_(json), origin_(origin), grammar_(control::commandGrammar()) {}

  void utterance(const control::Utterance& u, Instant heard, std::optional<Instant> delivered) {
    ++utterances_;
    words_ += u.words.size();
    // Seconds from the start of the audio, to the microsecond.
    const auto t = [&](Instant i) { return std::round(toSeconds(i - origin_) * 1e6) / 1e6; };
    for (const auto& w : u.words) {
      if (json_) {
        std::cout << nlohmann::json{{"type", "word"}, {"word", w.text}, {"start", t(w.start)},
                                    {"end", t(w.end)}}
                         .dump()
                  << "\n";
      } else {
        std::printf("word     %9.3f %9.3f  %s\n", t(w.start), t(w.end), w.text.c_str());
      }
    }
    std::vector<std::string> raw;
    for (const auto& w : u.words) raw.push_back(w.text);
    const auto norm = control::normalise(raw);
    for (const auto& m : grammar_.spot(norm.words)) {
      ++commands_;
      const auto& first = u.words[norm.source[m.first]];
      const auto& last = u.words[norm.source[m.first + m.count - 1]];
      std::string text;
      for (std::size_t i = m.first; i < m.first + m.count; ++i) text += (text.empty() ? "" : " ") + norm.words[i];
      if (json_) {
        nlohmann::json j{{"type", "command"}, {"rule", m.rule},       {"words", text},
                         {"start", t(first.start)}, {"end", t(last.end)}, {"heard", t(heard)}};
        if (delivered) j["delivered"] = t(*delivered);
        std::cout << j.dump() << "\n";
      } else {
        std::printf("command  %9.3f %9.3f  %-22s \"%s\"  (heard at %.3f)\n", t(first.start),
                    t(last.end), m.rule.c_str(), text.c_str(), t(heard));
      }
    }
    std::cout.flush();
  }

  void summary(double audioSeconds, double cpu, const speech::RecogniserStats& s) {
    const double rtf = audioSeconds > 0.0 ? cpu / audioSeconds : 0.0;
    if (json_) {
      std::cout << nlohmann::json{{"type", "summary"},      {"audio_s", audioSeconds},
                                  {"utterances", utterances_}, {"words", words_},
                                  {"commands", commands_},  {"silent_utterances", s.silentUtterances},
                                  {"cpu_s", cpu},           {"real_time_factor", rtf}}
                       .dump()
                << "\n";
    } else {
      std::printf("summary  %.2f s of audio: %zu utterances, %zu words, %zu commands "
                  "(%llu utterances without a command word); decoding %.2f s CPU, real-time "
                  "factor %.3f\n",
                  audioSeconds, utterances_, words_, commands_,
                  static_cast<unsigned long long>(s.silentUtterances), cpu, rtf);
    }
  }

 private:
  bool json_;
  Instant origin_;
  control::Grammar grammar_;
  std::size_t utterances_ = 0, words_ = 0, commands_ = 0;
};

int runListen(const ListenOptions& o) {
  if (o.audio.empty() == !o.micGiven) {
    std::cerr << "director listen: give --audio FILE or --mic [DEVICE]\n";
    return kExitUsage;
  }
  if (o.format != "text" && o.format != "json") {
    std::cerr << "director listen: --format is text or json\n";
    return kExitUsage;
  }
  Status status;
  auto recogniser = makeCommandRecogniser(o.recogniser, status);
  if (!recogniser) {
    std::cerr << "director listen: " << status.reason() << "\n";
    return kExitCheckFailed;
  }
  if (!recogniser->missingWords().empty()) {
    std::string m;
    for (const auto& w : recogniser->missingWords()) m += " " + w;
    std::cerr << "director listen: not in the dictionary, left out of the grammar:" << m << "\n";
  }
  const bool json = o.format == "json";

  if (!o.audio.empty() && !o.realtime) {
    // As fast as the CPU decodes, in the file's own time (0 = its start).
    const auto clip = loadSpeechAudio(o.audio, status);
    if (!status) {
      std::cerr << "director listen: " << status.reason() << "\n";
      return kExitUsage;
    }
    Printer printer(json, kTimeZero);
    recogniser->setHandler(
        [&](const control::Utterance& u, Instant heard) { printer.utterance(u, heard, std::nullopt); });
    const double cpu0 = cpuSeconds();
    recogniser->start(kTimeZero);
    recogniser->feed(clip.samples);
    recogniser->finish();
    printer.summary(clip.seconds(), cpuSeconds() - cpu0, recogniser->stats());
    return kExitOk;
  }

  // On the wall clock: a microphone, or the file played as if captured.
  io::RealtimeRunner runner;
  const Instant origin = runner.now();
  Printer printer(json, origin);
  const speech::Recogniser* stats = recogniser.get();
  speech::LiveSpeech live(std::move(recogniser),
                          [&runner](std::function<void()> f) { runner.postFromAnyThread(std::move(f)); },
                          origin);
  live.setHeardHandler([&](const control::Utterance& u, Instant heard) {
    printer.utterance(u, heard, runner.now());
  });
  const double cpu0 = cpuSeconds();
  std::unique_ptr<io::AudioCapture> capture;
  speech::AudioClip clip;
  std::unique_ptr<PeriodicTimer> feeder;
  std::size_t fed = 0;
  const auto done = [&runner] { runner.stop(); };
  if (o.micGiven) {
    capture = io::AudioCapture::open(o.mic.empty() ? "default" : o.mic, status, speech::kSampleRateHz);
    if (!capture) {
      std::cerr << "director listen: " << status.reason() << "\n";
      return kExitCheckFailed;
    }
    if (o.seconds > 0.0) capture->limit(static_cast<std::uint64_t>(o.seconds * speech::kSampleRateHz));
    capture->start([&live](std::span<const std::int16_t> s, Instant) { live.push(s); },
                   [&](Status why) {
                     if (!why) std::cerr << "director listen: " << why.reason() << "\n";
                     live.finish([&runner, done] { runner.post(done); });
                   });
    std::cerr << "listening on " << (o.mic.empty() ? "default" : o.mic) << " (Ctrl-C to stop)\n";
  } else {
    clip = loadSpeechAudio(o.audio, status);
    if (!status) {
      std::cerr << "director listen: " << status.reason() << "\n";
      return kExitUsage;
    }
    // 20 ms of audio every 20 ms on absolute deadlines, as a sound card would.
    feeder = std::make_unique<PeriodicTimer>(runner);
    feeder->startHz(origin, 50.0, [&](std::int64_t, Instant) {
      const std::size_t n = std::min<std::size_t>(320, clip.samples.size() - fed);
      live.push(std::span(clip.samples).subspan(fed, n));
      fed += n;
      if (fed >= clip.samples.size()) {
        feeder->stop();
        live.finish([&runner, done] { runner.post(done); });
      }
    });
  }
  const int rc = io::runUntilSignal(runner);
  if (capture) capture->stop();
  const double audio = capture ? static_cast<double>(capture->samples()) / speech::kSampleRateHz
                               : static_cast<double>(fed) / speech::kSampleRateHz;
  printer.summary(audio, cpuSeconds() - cpu0, stats->stats());
  return rc;
}

}  // namespace

void registerListenCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ListenOptions>();
  CLI::App* listen = root.add_subcommand(
      "listen",
      "Run the speech recogniser (PocketSphinx, the command grammar) on an audio file or a "
      "microphone; print each word and each spotted command with its instants, then a summary");
  listen->add_option("--audio", o->audio, "A WAV file (any rate, mixed to mono) or .raw 16 kHz s16le");
  listen->add_option_function<std::string>(
            "--mic", [o](const std::string& d) { o->mic = d; o->micGiven = true; },
            "Capture from an ALSA device (default: 'default'; PulseAudio/PipeWire through it)")
      ->expected(0, 1);
  listen->add_option("--format", o->format, "text or json (one JSON object per line)")
      ->capture_default_str();
  listen->add_flag("--realtime", o->realtime,
                   "With --audio: play the file on the wall clock, as a microphone would deliver it");
  listen->add_option("--seconds", o->seconds, "With --mic: stop after this much audio");
  addRecogniserOptions(listen, o->recogniser);
  onChosen(listen, action, [o] { return runListen(*o); });
}

}  // namespace director::app
