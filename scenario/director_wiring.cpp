// SPDX-License-Identifier: MIT
/// @file
/// @brief The controller, bee and words of a scenario run (director_wiring.hpp).
#include "scenario/director_wiring.hpp"

#include <cstdio>

namespace director::scenario {
namespace {

control::ControllerConfig configOf(const LoadedScenario& l) {
  control::ControllerConfig c;
  c.startInBeeMode = l.scenario.beeMode;
  return c;
}

}  // namespace

DirectorWiring::DirectorWiring(Executor& executor, const LoadedScenario& l, Instant origin,
                               RunResult& r)
    : link(bee), mc(executor, link, configOf(l)) {
  animator.add(bee);
  mc.attach(animator);
  mc.setDecisionSink([&r, origin](const control::Decision& d) {
    DecisionRecord rec;
    rec.at = toSeconds(d.at - origin);
    rec.kind = std::string(control::decisionKindName(d.kind));
    rec.rule = d.rule;
    rec.sent = d.sent;
    rec.json = control::decisionToJson(d);
    for (const auto& line : d.sent) {
      char t[32];
      std::snprintf(t, sizeof t, "%.2f", rec.at);
      r.beeCommands.push_back(std::string(t) + " " + line);
    }
    r.decisions.push_back(std::move(rec));
  });
  mc.setSegmentSink([&r, origin](const segment::Segment& s) {
    r.segments.push_back({s.id, std::string(segment::jointPairName(s.pair)),
                          toSeconds(s.start - origin), toSeconds(s.end - origin), s.peakEnergy, true});
  });
  std::vector<control::Utterance> words = l.scenario.utterances;
  for (auto& u : words) {
    u.start = origin + (u.start - kTimeZero);
    u.end = origin + (u.end - kTimeZero);
    for (auto& w : u.words) {
      w.start = origin + (w.start - kTimeZero);
      w.end = origin + (w.end - kTimeZero);
    }
    r.utterances.push_back({toSeconds(u.start - origin), toSeconds(u.end - origin), u.text()});
  }
  if (l.scenario.heard.empty()) {
    speech = std::make_unique<control::TranscriptPlayer>(
        executor, std::move(words), fromSeconds(l.scenario.recognitionLatencySeconds));
  } else {
    // Recognised audio: the same words, each at the instant it was heard.
    std::vector<control::TimedUtterance> heard;
    for (std::size_t i = 0; i < words.size(); ++i)
      heard.push_back({words[i], origin + (l.scenario.heard[i].deliverAt - kTimeZero)});
    speech = std::make_unique<control::TranscriptPlayer>(executor, std::move(heard));
  }
  mc.listen(*speech);
  speech->start();
  animator.start(executor, executor.now());
}

DirectorWiring::~DirectorWiring() { animator.stop(); }

}  // namespace director::scenario
