// SPDX-License-Identifier: MIT
/// @file
/// @brief The command grammar: rules of word patterns, spotted inside an
///        utterance as the thesis's recogniser did (3.1: "if the user says
///        'fly like this', word spotting reports the command 'fly'"). A
///        new command is a new rule and a handler, not new states
///        (chapter 5: "the finite state machine parsing design in the MC
///        does not scale up").
///
/// Pattern syntax: words separated by spaces; "(a|b)" one of the words;
/// "[word]" or "[(a|b)]" optional; "{name=a|b}" one of the words, captured
/// as slot `name`; "{name}" any one word, captured. Matching is on
/// normalised words (lower case, punctuation dropped, filler words
/// "please", "now", "ok", "okay", "uh", "um" removed).
///
/// Spotting (spot()) scans the words left to right; at each position the
/// rule with the longest match wins (ties: the rule added first), the scan
/// goes on after it, and words no rule covers are skipped. "no, I want you
/// to fly faster" spots "fly faster"; "direct a bee and fly" spots two.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace director::control {

struct GrammarMatch {
  std::string rule;
  std::map<std::string, std::string> slots;
  std::size_t first = 0;  ///< index of the first matched word (in the words given)
  std::size_t count = 0;  ///< number of words matched
};

class Grammar {
 public:
  /// One element of a pattern: a word out of `choices` (or any word when
  /// `choices` is empty, for an open slot), captured as `slot` if named.
  struct Element {
    std::vector<std::string> choices;
    std::string slot;
    bool optional = false;
  };
  struct Rule {
    std::string name;
    std::vector<Element> elements;
  };

  /// Adds a rule; earlier rules win when two match the same words.
  void add(std::string rule, std::string_view pattern);
  /// The rule that matches the whole of `words`, if any.
  [[nodiscard]] std::optional<GrammarMatch> match(std::span<const std::string> words) const;
  /// Every rule spotted in `words`, in order (see the file comment).
  [[nodiscard]] std::vector<GrammarMatch> spot(std::span<const std::string> words) const;
  [[nodiscard]] std::size_t size() const { return rules_.size(); }
  [[nodiscard]] const std::vector<Rule>& rules() const { return rules_; }
  /// Every word a pattern can match, sorted, once each (open slots add none).
  [[nodiscard]] std::vector<std::string> vocabulary() const;

 private:
  /// The longest match of `rule` starting at word `i` (its length), if any.
  static std::optional<std::size_t> longestAt(const Rule& rule, std::span<const std::string> w,
                                              std::size_t i,
                                              std::map<std::string, std::string>& slots);
  static void matchFrom(const std::vector<Element>& el, std::size_t e,
                        std::span<const std::string> w, std::size_t i,
                        std::map<std::string, std::string>& slots, std::size_t start,
                        std::optional<std::size_t>& best,
                        std::map<std::string, std::string>& bestSlots);
  std::vector<Rule> rules_;
};

/// Words after normalisation, each with the index of the word it came from.
struct NormalisedWords {
  std::vector<std::string> words;
  std::vector<std::size_t> source;
};
[[nodiscard]] NormalisedWords normalise(std::span<const std::string> words);
/// Lower case, punctuation dropped, fillers removed.
[[nodiscard]] std::vector<std::string> normaliseWords(std::span<const std::string> words);

}  // namespace director::control
