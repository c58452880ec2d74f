// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements grammar.hpp: The command grammar.
#include "core/director/grammar.hpp"

#include <algorithm>
#include <cctype>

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
      e.slot = std::string(tok.substr(1, tok.size() - 2));
    } else {
      e.choices = splitChoices(tok);
    }
    r.elements.push_back(std::move(e));
  }
  rules_.push_back(std::move(r));
}

bool Grammar::matchFrom(const std::vector<Element>& el, std::size_t e,
                        std::span<const std::string> w, std::size_t i,
                        std::map<std::string, std::string>& slots) {
  if (e == el.size()) return i == w.size();
  const Element& x = el[e];
  if (x.optional && matchFrom(el, e + 1, w, i, slots)) return true;
  if (i >= w.size()) return false;
  if (!x.slot.empty()) {
    slots[x.slot] = w[i];
    if (matchFrom(el, e + 1, w, i + 1, slots)) return true;
    slots.erase(x.slot);
    return false;
  }
  if (std::find(x.choices.begin(), x.choices.end(), w[i]) == x.choices.end()) return false;
  return matchFrom(el, e + 1, w, i + 1, slots);
}

std::optional<GrammarMatch> Grammar::match(std::span<const std::string> words) const {
  for (const auto& r : rules_) {
    GrammarMatch m;
    if (matchFrom(r.elements, 0, words, 0, m.slots)) {
      m.rule = r.name;
      return m;
    }
  }
  return std::nullopt;
}

std::vector<std::string> normaliseWords(std::span<const std::string> words) {
  static const std::vector<std::string> fillers = {"please", "now", "ok", "okay", "uh", "um"};
  std::vector<std::string> out;
  for (const auto& w : words) {
    std::string s;
    for (unsigned char c : w) {
      if (std::isalnum(c) || c == '-') s += static_cast<char>(std::tolower(c));
    }
    if (s.empty() || std::find(fillers.begin(), fillers.end(), s) != fillers.end()) continue;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace director::control
