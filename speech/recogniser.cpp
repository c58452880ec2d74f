// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recogniser.hpp: The speech recogniser.
#include "speech/recogniser.hpp"

#include <pocketsphinx.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "speech/vocabulary.hpp"

namespace director::speech {
namespace {

constexpr int kFramesPerSecond = 100;  // the model's -frate
constexpr std::uint64_t kSamplesPerFrame = kSampleRateHz / kFramesPerSecond;

std::size_t frames(Duration d) {
  return static_cast<std::size_t>(std::max<std::int64_t>(
      1, std::llround(toSeconds(d) * static_cast<double>(kFramesPerSecond))));
}

double energyDb(std::span<const std::int16_t> s) {
  double sum = 0.0;
  for (const auto v : s) sum += static_cast<double>(v) * v;
  return 10.0 * std::log10(sum / static_cast<double>(std::max<std::size_t>(1, s.size())) + 1.0);
}

}  // namespace

struct Recogniser::Decoder {
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  ~Decoder() {
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }
};

Recogniser::~Recogniser() = default;

std::unique_ptr<Recogniser> Recogniser::create(const RecogniserConfig& c,
                                               const control::Grammar& grammar, Status& status) {
  std::unique_ptr<Recogniser> r(new Recogniser);
  r->decoder_ = std::make_unique<Decoder>();
  // Every option as text, parsed by sphinxbase itself (its types).
  std::vector<std::string> args = {"director",
                                   "-hmm", c.acousticModel,
                                   "-dict", c.dictionary,
                                   "-samprate", std::to_string(kSampleRateHz),
                                   "-remove_silence", "no",
                                   // Digital silence (exact zeros: generated or gated audio)
                                   // upsets the live cepstral mean; a half-bit of dither
                                   // keeps it sane.
                                   "-dither", "yes",
                                   "-logfn", "/dev/null"};
  for (const auto& [name, value] : c.options) {
    args.push_back(name);
    args.push_back(value);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  r->decoder_->config =
      cmd_ln_parse_r(nullptr, ps_args(), static_cast<int>(argv.size()), argv.data(), FALSE);
  if (!r->decoder_->config) {
    status = {Errc::InvalidArgument, "speech: bad decoder options"};
    return nullptr;
  }
  r->decoder_->ps = ps_init(r->decoder_->config);
  if (!r->decoder_->ps) {
    status = {Errc::IoError, "speech: cannot load the acoustic model " + c.acousticModel +
                                  " or the dictionary " + c.dictionary +
                                  " (Debian: apt-get install pocketsphinx-en-us)"};
    return nullptr;
  }
  ps_decoder_t* ps = r->decoder_->ps;
  // Table words CMUdict lacks, in its phones.
  for (const auto& [word, phones] : extraPronunciations()) {
    char* known = ps_lookup_word(ps, word.c_str());
    if (!known) ps_add_word(ps, word.c_str(), phones.c_str(), FALSE);
    ckd_free(known);
  }
  // The garbage path's words: one per phone.
  const auto& phones = garbagePhones();
  for (std::size_t i = 0; i < phones.size(); ++i) {
    ps_add_word(ps, garbageWord(phones[i]).c_str(), phones[i].c_str(),
                i + 1 == phones.size() ? TRUE : FALSE);
  }
  const auto text = commandFsg(
      grammar,
      [ps](const std::string& w) {
        char* pron = ps_lookup_word(ps, w.c_str());
        const bool found = pron != nullptr;
        ckd_free(pron);
        return found;
      },
      c.garbageProbability, c.shortCommandBoost);
  if (text.words.empty()) {
    status = {Errc::InvalidArgument, "speech: the command grammar has no word in the dictionary"};
    return nullptr;
  }
  FILE* mem = fmemopen(const_cast<char*>(text.fsg.data()), text.fsg.size(), "r");
  const float lw = static_cast<float>(cmd_ln_float32_r(r->decoder_->config, "-lw"));
  fsg_model_t* fsg = mem ? fsg_model_read(mem, ps_get_logmath(ps), lw) : nullptr;
  if (mem) std::fclose(mem);
  if (!fsg || ps_set_fsg(ps, "commands", fsg) < 0 || ps_set_search(ps, "commands") < 0) {
    if (fsg) fsg_model_free(fsg);
    status = {Errc::InvalidArgument, "speech: the decoder rejected the command grammar"};
    return nullptr;
  }
  fsg_model_free(fsg);  // the search holds its own reference
  r->config_ = c;
  r->leadFrames_ = frames(c.leadSilence);
  r->startFrames_ = frames(c.startSpeech);
  r->endFrames_ = frames(c.endSilence);
  r->words_ = text.words;
  r->missing_ = text.missing;
  status = Status::ok();
  return r;
}

void Recogniser::start(Instant origin) {
  if (inUtterance_) ps_end_utt(decoder_->ps);
  inUtterance_ = false;
  origin_ = origin;
  stats_ = {};
  pending_.clear();
  lead_.clear();
  speechRun_ = silenceRun_ = 0;
  recentDb_.clear();
  recentNext_ = 0;
  lastDb_[0] = lastDb_[1] = 0.0;
}

Instant Recogniser::position() const {
  return origin_ + fromSeconds(static_cast<double>(stats_.samples) / kSampleRateHz);
}

void Recogniser::feed(std::span<const std::int16_t> samples) {
  // Whole 10 ms frames; a partial one waits for the next feed.
  while (!samples.empty()) {
    const std::size_t n = std::min(samples.size(), kSamplesPerFrame - pending_.size());
    pending_.insert(pending_.end(), samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(n));
    samples = samples.subspan(n);
    if (pending_.size() < kSamplesPerFrame) break;
    stats_.samples += kSamplesPerFrame;
    frame(pending_);
    pending_.clear();
  }
}

void Recogniser::frame(std::span<const std::int16_t> f) {
  ps_decoder_t* ps = decoder_->ps;
  // Energy smoothed over three frames; the floor is a low percentile of
  // the last 3 s, so it follows the noise and not the speech.
  const double raw = energyDb(f);
  const double e = (raw + lastDb_[0] + lastDb_[1]) / 3.0;
  lastDb_[1] = lastDb_[0];
  lastDb_[0] = raw;
  constexpr std::size_t kFloorFrames = 3 * kFramesPerSecond;
  if (recentDb_.size() < kFloorFrames) {
    recentDb_.push_back(e);
  } else {
    recentDb_[recentNext_] = e;
    recentNext_ = (recentNext_ + 1) % kFloorFrames;
  }
  scratchDb_.assign(recentDb_.begin(), recentDb_.end());
  const auto tenth = scratchDb_.begin() + static_cast<std::ptrdiff_t>(scratchDb_.size() / 10);
  std::nth_element(scratchDb_.begin(), tenth, scratchDb_.end());
  const double floorDb = *tenth;
  const bool speech = e > floorDb + config_.vadThresholdDb;
  const bool goesOn = e > floorDb + config_.vadThresholdDb / 2.0;
  speechRun_ = speech ? speechRun_ + 1 : 0;
  silenceRun_ = goesOn ? 0 : silenceRun_ + 1;
  if (inUtterance_) {
    ps_process_raw(ps, f.data(), f.size(), FALSE, FALSE);
    if (silenceRun_ >= endFrames_) endUtterance();
    return;
  }
  lead_.insert(lead_.end(), f.begin(), f.end());
  const std::size_t keep = (leadFrames_ + startFrames_) * kSamplesPerFrame;
  if (lead_.size() > keep) lead_.erase(lead_.begin(), lead_.end() - static_cast<std::ptrdiff_t>(keep));
  if (speechRun_ >= startFrames_) {
    // Speech: the decoder gets the lead and the start frames, then every
    // frame until the end silence.
    // Each utterance is a stream of its own for the decoder, so its
    // segments' frames count from the utterance's frame 0 (the stream's
    // frame offset in 0.8+5prealpha does not add up to the frames we fed).
    ps_start_stream(ps);
    ps_start_utt(ps);
    inUtterance_ = true;
    uttStartSample_ = stats_.samples - lead_.size();
    ps_process_raw(ps, lead_.data(), lead_.size(), FALSE, FALSE);
    lead_.clear();
  }
}

void Recogniser::finish() {
  if (!pending_.empty()) {
    pending_.resize(kSamplesPerFrame, 0);
    stats_.samples += kSamplesPerFrame;
    frame(pending_);
    pending_.clear();
  }
  if (inUtterance_) endUtterance();
}

void Recogniser::endUtterance() {
  ps_decoder_t* ps = decoder_->ps;
  ps_end_utt(ps);
  inUtterance_ = false;
  lead_.clear();
  const Instant uttOrigin =
      origin_ + fromSeconds(static_cast<double>(uttStartSample_) / kSampleRateHz);
  control::Utterance u;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    const char* w = ps_seg_word(seg);
    if (!w || w[0] == '<' || w[0] == '[' || w[0] == '(' || isGarbageWord(w)) continue;
    int sf = 0, ef = 0;
    ps_seg_frames(seg, &sf, &ef);
    ef = std::max(sf, ef);
    std::string word(w);
    // Alternative pronunciations are "word(2)".
    if (const auto paren = word.find('('); paren != std::string::npos) word.resize(paren);
    u.words.push_back({word, uttOrigin + fromSeconds(static_cast<double>(sf) / kFramesPerSecond),
                       uttOrigin + fromSeconds(static_cast<double>(ef + 1) / kFramesPerSecond)});
  }
  const Instant heard = position();
  if (u.words.empty()) {
    ++stats_.silentUtterances;
    return;
  }
  u.start = u.words.front().start;
  u.end = u.words.back().end;
  ++stats_.utterances;
  stats_.words += u.words.size();
  if (handler_) handler_(u, heard);
}

std::vector<Heard> decodeClip(Recogniser& recogniser, std::span<const std::int16_t> samples,
                              Instant origin) {
  std::vector<Heard> out;
  recogniser.setHandler(
      [&out](const control::Utterance& u, Instant at) { out.push_back({u, at}); });
  recogniser.start(origin);
  recogniser.feed(samples);
  recogniser.finish();
  recogniser.setHandler({});
  return out;
}

}  // namespace director::speech
