// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements grammar.hpp: The command grammar.
#include "core/director/grammar.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace director::control {
namespace {

std::vector<std::string> splitChoices(std::string_view s) {
  std::vector<std::string> out;
  while (true) {
    const auto bar = s.find('|');
    out.emplace_back(s.substr(0, bar));
    if (bar == std::string_view::npos) break;
    s.remove_prefix(bar + 1);
  }
  return out;
}

}  // namespace

void Grammar::add(std::string rule, std::string_view pattern) {
  Rule r;
  r.name = std::move(rule);
  std::size_t i = 0;
  while (i < pattern.size()) {
    while (i < pattern.size() && pattern[i] == ' ') ++i;
    if (i >= pattern.size()) break;
    std::size_t j = i;
    while (j < pattern.size() && pattern[j] != ' ') ++j;
    std::string_view tok = pattern.substr(i, j - i);
    i = j;
    Element e;
    if (tok.size() >= 2 && tok.front() == '[' && tok.back() == ']') {
      e.optional = true;
      tok = tok.substr(1, tok.size() - 2);
    }
    if (tok.size() >= 2 && tok.front() == '(' && tok.back() == ')')
      tok = tok.substr(1, tok.size() - 2);
    if (tok.size() >= 2 && tok.front() == '{' && tok.back() == '}') {
      tok = tok.substr(1, tok.size() - 2);
      const auto eq = tok.find('=');
      e.slot = std::string(tok.substr(0, eq));
      if (eq != std::string_view::npos) e.choices = splitChoices(tok.substr(eq + 1));
    } else {
      e.choices = splitChoices(tok);
    }
    r.elements.push_back(std::move(e));
  }
  rules_.push_back(std::move(r));
}

void Grammar::matchFrom(const std::vector<Element>& el, std::size_t e,
                        std::span<const std::string> w, std::size_t i,
                        std::map<std::string, std::string>& slots, std::size_t start,
                        std::optional<std::size_t>& best,
                        std::map<std::string, std::string>& bestSlots) {
  if (e == el.size()) {
    if (i > start && (!best || i - start > *best)) {
      best = i - start;
      bestSlots = slots;
    }
    return;
  }
  const Element& x = el[e];
  if (x.optional) matchFrom(el, e + 1, w, i, slots, start, best, bestSlots);
  if (i >= w.size()) return;
  if (!x.choices.empty() && std::find(x.choices.begin(), x.choices.end(), w[i]) == x.choices.end())
    return;
  if (!x.slot.empty()) slots[x.slot] = w[i];
  matchFrom(el, e + 1, w, i + 1, slots, start, best, bestSlots);
  if (!x.slot.empty()) slots.erase(x.slot);
}

std::optional<std::size_t> Grammar::longestAt(const Rule& rule, std::span<const std::string> w,
                                              std::size_t i,
                                              std::map<std::string, std::string>& slots) {
  std::optional<std::size_t> best;
  std::map<std::string, std::string> scratch;
  matchFrom(rule.elements, 0, w, i, scratch, i, best, slots);
  return best;
}

std::optional<GrammarMatch> Grammar::match(std::span<const std::string> words) const {
  for (const auto& r : rules_) {
    GrammarMatch m;
    const auto n = longestAt(r, words, 0, m.slots);
    if (n && *n == words.size()) {
      m.rule = r.name;
      m.count = *n;
      return m;
    }
  }
  return std::nullopt;
}

std::vector<GrammarMatch> Grammar::spot(std::span<const std::string> words) const {
  std::vector<GrammarMatch> out;
  std::size_t i = 0;
  while (i < words.size()) {
    std::optional<GrammarMatch> best;
    for (const auto& r : rules_) {
      GrammarMatch m;
      const auto n = longestAt(r, words, i, m.slots);
      if (n && (!best || *n > best->count)) {
        m.rule = r.name;
        m.first = i;
        m.count = *n;
        best = std::move(m);
      }
    }
    if (!best) {
      ++i;
      continue;
    }
    i += best->count;
    out.push_back(std::move(*best));
  }
  return out;
}

std::vector<std::string> Grammar::vocabulary() const {
  std::set<std::string> words;
  for (const auto& r : rules_) {
    for (const auto& e : r.elements) words.insert(e.choices.begin(), e.choices.end());
  }
  return {words.begin(), words.end()};
}

NormalisedWords normalise(std::span<const std::string> words) {
  static const std::vector<std::string> fillers = {"please", "now", "ok", "okay", "uh", "um"};
  NormalisedWords out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string s;
    for (unsigned char c : words[i]) {
      if (std::isalnum(c) || c == '-') s += static_cast<char>(std::tolower(c));
    }
    if (s.empty() || std::find(fillers.begin(), fillers.end(), s) != fillers.end()) continue;
    out.words.push_back(std::move(s));
    out.source.push_back(i);
  }
  return out;
}

std::vector<std::string> normaliseWords(std::span<const std::string> words) {
  return normalise(words).words;
}

}  // namespace director::control
