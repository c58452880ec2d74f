// SPDX-License-Identifier: MIT
/// @file
/// @brief The controller's one command table: every spoken command (Table
///        4.1, the bee's 4.2.3 phrases, chapter 5's additions) as a rule
///        name, a word pattern (grammar.hpp) and the mode it is valid in.
///
/// Everything that needs the commands reads them from here: the master
/// controller binds its handlers to the rule names, `director listen`
/// spots them, and the speech recogniser builds its vocabulary and its
/// grammar from the same patterns (speech/vocabulary.hpp). There is no
/// second list of phrases.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/director/grammar.hpp"

namespace director::control {

enum class Mode : unsigned char { Body, Bee };

struct CommandSpec {
  std::string_view rule;    ///< the rule name handlers and decisions use
  std::string pattern;      ///< grammar.hpp syntax
  std::optional<Mode> mode; ///< nullopt: valid in either mode
  std::string_view does;    ///< one line for people (docs, `director listen --commands`)
};

/// The table, in priority order (earlier rules win ties).
[[nodiscard]] std::span<const CommandSpec> commandTable();
/// A grammar holding every rule of the table.
[[nodiscard]] Grammar commandGrammar();

/// The modifiers of chapter 5.3, the words of the `{modifier=...}` slot.
enum class Modifier : unsigned char { Faster, Slower, Higher, Lower };
[[nodiscard]] std::optional<Modifier> parseModifier(std::string_view word);
[[nodiscard]] std::string_view modifierName(Modifier m);  ///< "faster" ...

}  // namespace director::control
