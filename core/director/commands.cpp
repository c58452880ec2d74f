// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements commands.hpp: The controller's one command table.
#include "core/director/commands.hpp"

#include <vector>

namespace director::control {
namespace {

// Chapter 5.3's modifiers and the words that say them.
const std::string kModifier = "{modifier=faster|quicker|quickly|slower|slowly|higher|lower}";
const std::string kLikeThis = "like (this|me)";

std::vector<CommandSpec> makeTable() {
  const auto bee = std::optional<Mode>(Mode::Bee);
  const auto any = std::optional<Mode>();
  return {
      // --- Table 4.1: the DMMS -------------------------------------------
      {"map the body", "map the body", any, "real-time mapping of the body onto the GBody"},
      {"stop mapping", "stop mapping", any, "stops the mapping"},
      {"direct map", "direct map", any, "map left = left"},
      {"mirror map", "mirror map", any, "map left = right"},
      {"puppet map", "puppet map", any, "map the left hand onto the GBody"},
      {"color motion map", "(color|colour) motion map", any, "color segments by their energy"},
      {"animate the view", "animate the view", any, "the camera orbits the stage"},
      {"reset view", "reset [the] view", any, "the camera back to its start"},
      {"recenter body", "(recenter|recentre) [the] body", any, "re-place the GBody"},
      {"record motion", "record [the] motion", any, "start recording a motion"},
      {"stop recording", "stop recording", any, "end the recording"},
      {"playback motion", "(playback|replay) [the] motion", any, "play the saved motion"},
      {"playback motion", "play back [the] motion", any, "play the saved motion"},
      {"create a partner", "create a partner", any, "a second GBody"},
      {"interact with partner", "interact with [the] partner", any,
       "the partner plays the saved motion, the GBody is live"},
      {"direct a bee", "direct (a|the) bee", any, "switch to the BeeSystem (4.2)"},
      // --- The BeeSystem (4.2.3) and chapter 5 ----------------------------
      {"fly like this", "fly " + kLikeThis, bee,
       "bounce in step with the example + control of the wings by it (4.2.3, 5.4)"},
      {"fly", "fly [" + kModifier + "]", bee, "fly (default flight; a modifier changes the last)"},
      {"bounce like this", "bounce " + kLikeThis, bee,
       "bounce with the height and rate of a vertical example (5.1, 5.4)"},
      {"bounce", "bounce [" + kModifier + "]", bee, "bounce"},
      {"flap like this", "flap [(your|the)] [wings] " + kLikeThis, bee,
       "flap each wing with the range and rate of the example's sides (5.4)"},
      {"flap", "flap [(your|the)] [wings] [" + kModifier + "]", bee, "flap the wings"},
      {"shake like this", "shake " + kLikeThis, bee, "shake at the example's rate (5.4)"},
      {"shake up and down", "shake up and down", bee, "shake up and down"},
      {"shake", "shake [" + kModifier + "]", bee, "shake side to side"},
      {"puff", "puff [up]", bee, "puff the body up and back"},
      {"turn", "turn [{direction=left|right|around}]", bee,
       "turn about the vertical: left 90°, right −90°, around 180°"},
      {"hold like this", "hold the {part=head|wings|wing|arms} like this", bee,
       "hold the posture shown during the words (5.2)"},
      {"faster", "(faster|quicker|quickly)", bee, "the last motor command faster (5.3)"},
      {"slower", "(slower|slowly)", bee, "the last motor command slower"},
      {"higher", "higher", bee, "the last motor command higher"},
      {"lower", "lower", bee, "the last motor command lower"},
      {"stop", "stop", bee, "the bee stops"},
  };
}

}  // namespace

std::span<const CommandSpec> commandTable() {
  static const std::vector<CommandSpec> table = makeTable();
  return table;
}

Grammar commandGrammar() {
  Grammar g;
  for (const auto& c : commandTable()) g.add(std::string(c.rule), c.pattern);
  return g;
}

std::optional<Modifier> parseModifier(std::string_view w) {
  if (w == "faster" || w == "quicker" || w == "quickly") return Modifier::Faster;
  if (w == "slower" || w == "slowly") return Modifier::Slower;
  if (w == "higher") return Modifier::Higher;
  if (w == "lower") return Modifier::Lower;
  return std::nullopt;
}

std::string_view modifierName(Modifier m) {
  switch (m) {
    case Modifier::Faster:
      return "faster";
    case Modifier::Slower:
      return "slower";
    case Modifier::Higher:
      return "higher";
    case Modifier::Lower:
      return "lower";
  }
  return "faster";
}

}  // namespace director::control
