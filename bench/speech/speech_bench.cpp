// SPDX-License-Identifier: MIT
/// @file
/// @brief bench_speech: the recogniser on a corpus generated here (espeak-ng voices and
///        rates, sox's pink noise at several SNRs, commands alone and inside sentences, and
///        unrelated speech). Prints the figures of docs/performance.md § Speech (command
///        error rate per SNR, false commands per minute of unrelated speech, command timing
///        error against the known placement of the speech, real-time factor, latency) and
///        writes them as JSON (--json FILE).
///
///   bench_speech [--voices N] [--utterances-per-voice-speed N] [--unrelated-minutes M]
///                [--snr-db LIST] [--garbage P] [--short-boost B] [--vad-threshold-db D]
///                [--voice-list V1,V2,...] [--json FILE]
///
/// The timing is known because every sentence is put together from clips:
/// the words before the command, the command, the words after it, each
/// spoken alone by espeak-ng and cut to its voiced span, 60 ms apart. The
/// command clip's voiced span is where its first word starts and its last
/// word ends.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/director/commands.hpp"
#include "speech/recogniser.hpp"
#include "tests/support/speech_audio.hpp"

using namespace director;
using namespace director::speech;

namespace {

struct Placed {
  std::string expected;  ///< rule, or empty for unrelated speech
  double start = 0.0, end = 0.0;  ///< the whole sentence's voiced span
  double commandStart = 0.0, commandEnd = 0.0;  ///< the command clip's voiced span
  std::vector<std::string> got;
  std::vector<std::pair<double, double>> gotSpans;  ///< each spotted command's first/last word
};

struct Run {
  double audioSeconds = 0.0;
  double cpuSeconds = 0.0;
  std::vector<double> latencies;
};

double cpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

/// Decodes `samples` in 20 ms chunks as a microphone delivers them, gives
/// each heard utterance's spotted rules to the placed utterance it
/// overlaps, and measures CPU and latency (the stream time from the
/// utterance's voiced end to the decision, plus the CPU time of the chunk
/// that took it: what a real-time caller waits beyond the audio).
void decode(Recogniser& r, const std::vector<std::int16_t>& samples, std::vector<Placed>& placed,
            Run& run) {
  const auto grammar = control::commandGrammar();
  double chunkCpu = 0.0;
  r.setHandler([&](const control::Utterance& u, Instant heard) {
    std::vector<std::string> raw;
    for (const auto& w : u.words) raw.push_back(w.text);
    const auto norm = control::normalise(raw);
    const auto rules = grammar.spot(norm.words);
    if (std::getenv("BENCH_SPEECH_DEBUG"))
      std::fprintf(stderr, "heard %.2f-%.2f: %s\n", toSeconds(u.start), toSeconds(u.end),
                   u.text().c_str());
    if (rules.empty()) return;
    const double us = toSeconds(u.start), ue = toSeconds(u.end);
    Placed* best = nullptr;
    double bestOverlap = -1.0;
    for (auto& p : placed) {
      const double o = std::min(ue, p.end) - std::max(us, p.start);
      if (o > bestOverlap) {
        bestOverlap = o;
        best = &p;
      }
    }
    if (!best) return;
    for (const auto& m : rules) {
      best->got.push_back(m.rule);
      best->gotSpans.push_back({toSeconds(u.words[norm.source[m.first]].start),
                                toSeconds(u.words[norm.source[m.first + m.count - 1]].end)});
    }
    if (!best->expected.empty()) run.latencies.push_back(toSeconds(heard) - best->end + chunkCpu);
  });
  const double c0 = cpuNow();
  r.start(kTimeZero);
  constexpr std::size_t kChunk = 320;
  for (std::size_t i = 0; i < samples.size(); i += kChunk) {
    const double a = cpuNow();
    r.feed(std::span(samples).subspan(i, std::min(kChunk, samples.size() - i)));
    chunkCpu = cpuNow() - a;
  }
  r.finish();
  run.cpuSeconds += cpuNow() - c0;
  run.audioSeconds += static_cast<double>(samples.size()) / kSampleRateHz;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                     p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t voicesWanted = 4, perCombo = 20;
  double unrelatedMinutes = 10.0;
  std::string jsonPath, voiceList, snrList = "20,10,5";
  RecogniserConfig config;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--voices") voicesWanted = std::stoul(argv[i + 1]);
    if (a == "--utterances-per-voice-speed") perCombo = std::stoul(argv[i + 1]);
    if (a == "--unrelated-minutes") unrelatedMinutes = std::stod(argv[i + 1]);
    if (a == "--garbage") config.garbageProbability = std::stod(argv[i + 1]);
    if (a == "--short-boost") config.shortCommandBoost = std::stod(argv[i + 1]);
    if (a == "--vad-threshold-db") config.vadThresholdDb = std::stod(argv[i + 1]);
    if (a == "--json") jsonPath = argv[i + 1];
    if (a == "--snr-db") snrList = argv[i + 1];
    if (a == "--voice-list") {
      // comma-separated espeak-ng voices instead of the default list
      voiceList = argv[i + 1];
    }
  }
  // espeak-ng's Klatt voices (its closest to natural speech; the en-us
  // acoustic model hears its default formant voices much worse:
  // docs/performance.md § Speech), then an RP accent.
  std::vector<std::string> voices = {"en-us+klatt", "en-us+klatt2", "en-us+klatt3", "en-us+klatt4",
                                     "en-us+klatt5", "en-us+klatt6", "en-gb-x-rp+klatt2"};
  if (!voiceList.empty()) {
    voices.clear();
    for (std::size_t a = 0; a <= voiceList.size();) {
      const auto comma = std::min(voiceList.find(',', a), voiceList.size());
      voices.push_back(voiceList.substr(a, comma - a));
      a = comma + 1;
    }
  }
  const std::vector<int> speeds = {130, 165, 200};
  std::vector<double> snrs;  // noise levels, dB SNR
  for (std::size_t a = 0; a < snrList.size();) {
    const auto comma = std::min(snrList.find(',', a), snrList.size());
    snrs.push_back(std::stod(snrList.substr(a, comma - a)));
    a = comma + 1;
  }
  // Sentences a command is said inside ("{}" is the command).
  const std::vector<std::string> carriers = {
      "{}",
      "now {} please",
      "I want you to {}",
      "okay, {}",
      "and then {} for me",
      "could you {} now",
  };
  const std::vector<std::string> unrelated = {
      "the weather was nice and we went shopping in the morning",
      "my sister likes to read books about history",
      "we drove to the coast and watched the boats come in",
      "the meeting has been moved to thursday afternoon",
      "please remember to water the plants on the balcony",
      "he cooked a large dinner for all of his friends",
      "the train was late again because of the snow",
      "she studied music for many years in the city",
      "there is a small cafe near the old library",
      "the children played football in the park until dark",
      "this report describes the results of the experiment",
      "our neighbours have a black cat and two dogs",
  };
  const auto grammar = control::commandGrammar();
  std::vector<std::pair<std::string, std::string>> commands;  // rule, words
  for (const auto& r : grammar.rules()) {
    if (std::none_of(commands.begin(), commands.end(), [&](auto& c) { return c.first == r.name; }))
      commands.push_back({r.name, testing::commandWords(r)});
  }
  Status status;
  auto recogniser = Recogniser::create(config, grammar, status);
  if (!recogniser) {
    std::fprintf(stderr, "bench_speech: %s\n", std::string(status.reason()).c_str());
    return 1;
  }
  const auto noise = testing::soxNoise(20.0);
  // One condition: clean (no noise) or one SNR.
  struct Condition {
    std::string name;
    double snrDb = 0.0;
    bool noisy = false;
    Run run;
    std::size_t errors = 0;
    std::vector<double> startErrors, endErrors;  ///< |recognised - placed|, s
  };
  std::vector<Condition> conditions{{"clean", 0.0, false, {}, 0, {}, {}}};
  for (const double snr : snrs)
    conditions.push_back({std::to_string(static_cast<int>(snr)) + " dB", snr, true, {}, 0, {}, {}});
  Run other;  // the unrelated speech
  std::size_t total = 0, falseCommands = 0;
  std::size_t k = 0;
  std::vector<std::string> failures;
  // A clip cut to its voiced span.
  const auto voiced = [](const std::vector<std::int16_t>& clip) {
    const auto [a, b] = testing::voicedSpan(clip);
    const auto from = static_cast<std::size_t>(a * kSampleRateHz);
    const auto to = std::max(from, static_cast<std::size_t>(b * kSampleRateHz));
    return std::vector<std::int16_t>(clip.begin() + static_cast<std::ptrdiff_t>(from),
                                     clip.begin() + static_cast<std::ptrdiff_t>(to));
  };
  constexpr double kWordGap = 0.06;
  for (std::size_t v = 0; v < std::min(voicesWanted, voices.size()); ++v) {
    for (const int wpm : speeds) {
      testing::Timeline t;
      std::vector<Placed> placed;
      double at = 0.5;
      for (std::size_t i = 0; i < perCombo; ++i, ++k) {
        const auto& [rule, words] = commands[k % commands.size()];
        const std::string& carrier = carriers[(k / commands.size() + i) % carriers.size()];
        const auto slot = carrier.find("{}");
        const std::string before = carrier.substr(0, slot), after = carrier.substr(slot + 2);
        Placed p{rule, at, at, at, at, {}, {}};
        double cursor = at;
        const auto put = [&](const std::string& text) {
          const auto clip = voiced(testing::speak(text, voices[v], wpm));
          t.place(clip, cursor);
          const double end = cursor + static_cast<double>(clip.size()) / kSampleRateHz;
          cursor = end + kWordGap;
          return end;
        };
        const auto hasWords = [](const std::string& x) {
          return std::any_of(x.begin(), x.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); });
        };
        if (hasWords(before)) put(before);
        p.commandStart = cursor;
        p.commandEnd = put(words);
        p.end = hasWords(after) ? put(after) : p.commandEnd;
        placed.push_back(p);
        at = p.end + 1.0;
      }
      t.pad(1.0);
      if (const char* dump = std::getenv("BENCH_SPEECH_DUMP")) {
        std::ofstream(std::string(dump) + "-" + voices[v] + "-" + std::to_string(wpm) + ".raw",
                      std::ios::binary)
            .write(reinterpret_cast<const char*>(t.samples.data()),
                   static_cast<std::streamsize>(t.samples.size() * 2));
      }
      total += placed.size();
      for (auto& c : conditions) {
        auto got = placed;
        decode(*recogniser, c.noisy ? testing::mix(t.samples, noise, c.snrDb) : t.samples, got, c.run);
        for (std::size_t i = 0; i < got.size(); ++i) {
          const std::vector<std::string> want{got[i].expected};
          if (got[i].got != want) {
            ++c.errors;
            if (!c.noisy)
              failures.push_back(voices[v] + "@" + std::to_string(wpm) + " clean: " + want[0] +
                                 " -> " + (got[i].got.empty() ? "(nothing)" : got[i].got[0]));
            continue;
          }
          c.startErrors.push_back(std::abs(got[i].gotSpans[0].first - got[i].commandStart));
          c.endErrors.push_back(std::abs(got[i].gotSpans[0].second - got[i].commandEnd));
        }
      }
    }
  }
  // Unrelated speech, round the voices and speeds, until the minutes are
  // reached.
  double unrelatedSeconds = 0.0;
  for (std::size_t i = 0; unrelatedSeconds < unrelatedMinutes * 60.0; ++i) {
    testing::Timeline t;
    std::vector<Placed> placed;
    double at = 0.3;
    for (std::size_t j = 0; j < 10; ++j) {
      const auto clip = testing::speak(unrelated[(i * 10 + j) % unrelated.size()],
                                       voices[(i + j) % voices.size()], speeds[(i + j) % speeds.size()]);
      const auto [a, b] = testing::voicedSpan(clip);
      t.place(clip, at);
      placed.push_back({"", at + a, at + b, {}});
      unrelatedSeconds += b - a;
      at += static_cast<double>(clip.size()) / kSampleRateHz + 0.5;
    }
    t.pad(0.5);
    decode(*recogniser, t.samples, placed, other);
    for (const auto& p : placed) falseCommands += p.got.size();
  }
  Run all = other;
  std::vector<double> lat;
  for (const auto& c : conditions) {
    all.cpuSeconds += c.run.cpuSeconds;
    all.audioSeconds += c.run.audioSeconds;
    lat.insert(lat.end(), c.run.latencies.begin(), c.run.latencies.end());
  }
  const double fpm = static_cast<double>(falseCommands) / (unrelatedSeconds / 60.0);
  const double rtf = all.cpuSeconds / all.audioSeconds;
  std::printf("corpus: %zu utterances per condition (clean and %zu SNRs of pink noise), %zu voices x "
              "%zu speeds; %.1f min of unrelated speech\n",
              total, snrs.size(), std::min(voicesWanted, voices.size()), speeds.size(),
              unrelatedSeconds / 60.0);
  nlohmann::json byCondition = nlohmann::json::array();
  for (const auto& c : conditions) {
    const double cer = static_cast<double>(c.errors) / static_cast<double>(std::max<std::size_t>(1, total));
    std::printf("%-6s command error rate %5.1f %% (%zu of %zu); timing error of the correct ones: "
                "start median %.0f ms p95 %.0f ms, end median %.0f ms p95 %.0f ms\n",
                c.name.c_str(), 100.0 * cer, c.errors, total, 1000.0 * percentile(c.startErrors, 0.5),
                1000.0 * percentile(c.startErrors, 0.95), 1000.0 * percentile(c.endErrors, 0.5),
                1000.0 * percentile(c.endErrors, 0.95));
    byCondition.push_back({{"condition", c.name},
                           {"snr_db", c.noisy ? nlohmann::json(c.snrDb) : nlohmann::json(nullptr)},
                           {"errors", c.errors},
                           {"cer", cer},
                           {"start_error_p50_s", percentile(c.startErrors, 0.5)},
                           {"start_error_p95_s", percentile(c.startErrors, 0.95)},
                           {"end_error_p50_s", percentile(c.endErrors, 0.5)},
                           {"end_error_p95_s", percentile(c.endErrors, 0.95)}});
  }
  std::printf("false commands: %zu in %.1f min of unrelated speech = %.3f per minute\n",
              falseCommands, unrelatedSeconds / 60.0, fpm);
  std::printf("real-time factor (one core, CPU time / audio time): %.3f over %.0f s of audio\n", rtf,
              all.audioSeconds);
  std::printf("end of utterance -> command: median %.0f ms, p95 %.0f ms, max %.0f ms (%zu)\n",
              1000.0 * percentile(lat, 0.5), 1000.0 * percentile(lat, 0.95),
              1000.0 * percentile(lat, 1.0), lat.size());
  for (const auto& f : failures) std::printf("  miss: %s\n", f.c_str());
  if (!jsonPath.empty()) {
    std::ofstream(jsonPath) << nlohmann::json{
        {"utterances", total},          {"conditions", byCondition},
        {"false_commands", falseCommands},
        {"unrelated_minutes", unrelatedSeconds / 60.0},
        {"false_per_minute", fpm},      {"rtf", rtf},
        {"latency_p50_s", percentile(lat, 0.5)}, {"latency_p95_s", percentile(lat, 0.95)},
        {"garbage", config.garbageProbability}, {"short_boost", config.shortCommandBoost}}
                                   .dump(2)
                            << "\n";
  }
  return 0;
}
