// SPDX-License-Identifier: MIT
/// @file
/// @brief The recogniser's language, generated from the controller's one
///        command table: a finite-state grammar whose paths are the
///        commands' word patterns, in any order and number, with a garbage
///        path (a loop over the acoustic model's phones) for everything
///        else, so commands are spotted inside longer speech as Hark did.
///
/// The grammar is written in Sphinx's FSG text format (a hub state; each
/// rule a chain of states from the hub back to it, one arc per choice of
/// word and a null arc past an optional element; a self-loop on the hub
/// per garbage phone). `garbageProbability` is the price of one garbage
/// phone against a command's word: it is the spotting threshold (higher:
/// fewer false commands, more misses; docs/performance.md § Speech).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/director/grammar.hpp"

namespace director::speech {

/// The CMU phone set of the en-us model, as garbage words "+g_aa" ....
[[nodiscard]] const std::vector<std::string>& garbagePhones();
/// The garbage word of a phone ("AA" → "g_aa"), and whether a word is one.
[[nodiscard]] std::string garbageWord(std::string_view phone);
[[nodiscard]] bool isGarbageWord(std::string_view word);

/// Pronunciations (CMUdict phones) of command-table words the CMU
/// dictionary lacks: "recenter", "recentre".
[[nodiscard]] const std::vector<std::pair<std::string, std::string>>& extraPronunciations();

struct GrammarText {
  std::string fsg;                    ///< FSG text for fsg_model_read
  std::vector<std::string> words;     ///< the command words it uses
  std::vector<std::string> missing;   ///< pattern words the dictionary lacks (left out)
};

/// The FSG of `grammar` (every rule, every choice of every element; open
/// slots are left out), keeping only words `inDictionary` accepts.
[[nodiscard]] GrammarText commandFsg(const control::Grammar& grammar,
                                     const std::function<bool(const std::string&)>& inDictionary,
                                     double garbageProbability, double shortBoost = 1.0);

}  // namespace director::speech
