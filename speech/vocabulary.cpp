// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements vocabulary.hpp: The recogniser's language, generated from the controller's one
///        command table.
#include "speech/vocabulary.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>

namespace director::speech {

const std::vector<std::string>& garbagePhones() {
  // The 39 phones of CMUdict, which the en-us acoustic model has (its
  // mdef adds SIL and the noise phones, which fillers cover).
  static const std::vector<std::string> phones = {
      "AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH", "EH", "ER", "EY",
      "F",  "G",  "HH", "IH", "IY", "JH", "K",  "L",  "M",  "N",  "NG", "OW", "OY",
      "P",  "R",  "S",  "SH", "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};
  return phones;
}

const std::vector<std::pair<std::string, std::string>>& extraPronunciations() {
  static const std::vector<std::pair<std::string, std::string>> words = {
      {"recenter", "R IY S EH N T ER"},
      {"recentre", "R IY S EH N T ER"},
  };
  return words;
}

std::string garbageWord(std::string_view phone) {
  std::string w = "+g_";
  for (const char c : phone) w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return w;
}

bool isGarbageWord(std::string_view word) {
  return word.rfind("+g_", 0) == 0;
}

GrammarText commandFsg(const control::Grammar& grammar,
                       const std::function<bool(const std::string&)>& inDictionary,
                       double garbageProbability, double shortBoost) {
  GrammarText out;
  std::set<std::string> used, missing;
  struct Arc {
    int from, to;
    double p;
    std::string word;  ///< empty: a null arc
  };
  std::vector<Arc> arcs;
  constexpr int kHub = 0, kFinal = 1;
  int states = 2;
  std::vector<const control::Grammar::Rule*> rules;
  for (const auto& r : grammar.rules()) {
    const bool closed = std::all_of(r.elements.begin(), r.elements.end(),
                                    [](const auto& e) { return !e.choices.empty(); });
    if (closed && !r.elements.empty()) rules.push_back(&r);
  }
  for (const auto* r : rules) {
    const auto& el = r->elements;
    int from = kHub;
    for (std::size_t e = 0; e < el.size(); ++e) {
      const int to = e + 1 == el.size() ? kHub : states++;
      std::vector<std::string> choices;
      for (const auto& w : el[e].choices) {
        if (inDictionary(w)) {
          choices.push_back(w);
          used.insert(w);
        } else {
          missing.insert(w);
        }
      }
      // Entering a rule from the hub shares the command mass among rules;
      // a one-word command has few phones to outscore the garbage loop
      // with, and gets `shortBoost` times the share.
      const double share = 1.0 / static_cast<double>(rules.size());
      const bool oneWord = std::count_if(el.begin(), el.end(),
                                         [](const auto& x) { return !x.optional; }) == 1;
      const double entry = from == kHub ? share * (oneWord ? shortBoost : 1.0) : 1.0;
      for (const auto& w : choices)
        arcs.push_back({from, to, entry / static_cast<double>(choices.size()), w});
      if (el[e].optional && !(from == kHub && to == kHub)) arcs.push_back({from, to, entry, ""});
      from = to;
    }
  }
  for (const auto& ph : garbagePhones()) arcs.push_back({kHub, kHub, garbageProbability, garbageWord(ph)});
  arcs.push_back({kHub, kFinal, 1.0, ""});
  std::string fsg = "FSG_BEGIN director\nNUM_STATES " + std::to_string(states) +
                    "\nSTART_STATE 0\nFINAL_STATE 1\n";
  char buf[64];
  for (const auto& a : arcs) {
    std::snprintf(buf, sizeof buf, "TRANSITION %d %d %.9g", a.from, a.to, a.p);
    fsg += buf;
    if (!a.word.empty()) fsg += " " + a.word;
    fsg += "\n";
  }
  fsg += "FSG_END\n";
  out.fsg = std::move(fsg);
  out.words.assign(used.begin(), used.end());
  out.missing.assign(missing.begin(), missing.end());
  return out;
}

}  // namespace director::speech
