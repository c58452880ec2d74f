// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements utterance.hpp: Speech as events.
#include "core/director/utterance.hpp"

#include <charconv>
#include <cmath>

#include "core/text.hpp"

namespace director::control {
namespace {

bool seconds(std::string_view word, double& out) {
  const auto v = text::parseNumber(word);
  if (v) out = *v;
  return v.has_value();
}

}  // namespace

std::string Utterance::text() const {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ' ';
    out += w.text;
  }
  return out;
}

std::vector<Utterance> parseTranscript(std::string_view text, Status& status, Instant origin) {
  std::vector<Utterance> out;
  status = Status::ok();
  std::size_t lineNo = 0;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++lineNo;
    const auto tok = text::words(line);
    if (tok.empty() || tok[0].front() == '#') continue;
    const auto fail = [&](const std::string& why) {
      status = {Errc::InvalidArgument, "transcript line " + std::to_string(lineNo) + ": " + why};
      return std::vector<Utterance>{};
    };
    double start = 0.0, end = 0.0;
    if (tok.size() < 3) return fail("expected 'START END word...'");
    if (!seconds(tok[0], start) || !seconds(tok[1], end))
      return fail("START and END must be seconds");
    if (end < start) return fail("END is before START");
    Utterance u;
    u.start = origin + fromSeconds(start);
    u.end = origin + fromSeconds(end);
    const std::size_t n = tok.size() - 2;
    for (std::size_t i = 0; i < n; ++i) {
      std::string_view w = tok[2 + i];
      Word word;
      const auto at = w.find('@');
      if (at != std::string_view::npos) {
        double t = 0.0;
        if (!seconds(w.substr(at + 1), t) || t < start || t > end) {
          return fail("word '" + std::string(w) + "' needs @SECONDS within the utterance");
        }
        word.start = origin + fromSeconds(t);
        w = w.substr(0, at);
      } else {
        word.start = u.start + (u.end - u.start) * static_cast<std::int64_t>(i) /
                                   static_cast<std::int64_t>(n);
      }
      word.text = std::string(w);
      u.words.push_back(std::move(word));
    }
    for (std::size_t i = 0; i < n; ++i) {
      u.words[i].end = i + 1 < n ? u.words[i + 1].start : u.end;
      if (u.words[i].end < u.words[i].start) return fail("word times go backwards");
    }
    out.push_back(std::move(u));
  }
  return out;
}

TranscriptPlayer::TranscriptPlayer(Executor& executor, std::vector<Utterance> utterances,
                                   Duration latency)
    : executor_(executor) {
  for (auto& u : utterances) {
    const Instant at = u.end + latency;
    utterances_.push_back({std::move(u), at});
  }
}

TranscriptPlayer::TranscriptPlayer(Executor& executor, std::vector<TimedUtterance> utterances)
    : executor_(executor), utterances_(std::move(utterances)) {}

void TypedLines::line(std::string_view text, Instant at) {
  Utterance u;
  u.start = u.end = at;
  for (const auto w : text::words(text)) u.words.push_back({std::string(w), at, at});
  if (!u.words.empty() && handler_) handler_(u);
}

void TranscriptPlayer::start() {
  timers_.clear();
  for (std::size_t i = 0; i < utterances_.size(); ++i) {
    auto timer = std::make_unique<Timer>(executor_);
    timer->armAt(utterances_[i].deliverAt, [this, i] {
      ++delivered_;
      if (handler_) handler_(utterances_[i].utterance);
    });
    timers_.push_back(std::move(timer));
  }
}

}  // namespace director::control
