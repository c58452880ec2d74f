// SPDX-License-Identifier: MIT
/// @file
/// @brief The bee's command language (Table 4.2, §4.2.3; docs/bee-protocol.md): the thesis's own
///        lines parse, Table 4.2's shorter forms parse, and malformed lines are rejected with a
///        reason that says what is wrong.
#include <gtest/gtest.h>

#include "core/creatures/bee_protocol.hpp"

namespace director::creatures {
namespace {

BeeCommand parsed(std::string_view line) {
  const auto p = parseBeeCommand(line);
  EXPECT_TRUE(p.status) << line << ": " << p.status.toString();
  EXPECT_TRUE(p.command) << line;
  return p.command.value_or(BeeCommand{});
}

std::string rejection(std::string_view line) {
  const auto p = parseBeeCommand(line);
  EXPECT_FALSE(p.status) << "accepted: " << line;
  EXPECT_EQ(p.status.code(), Errc::InvalidArgument) << line;
  EXPECT_FALSE(p.command);
  return p.status.reason();
}

TEST(BeeProtocol, TheThesisLinesParse) {
  const auto fly = parsed("fly 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ(fly.verb, BeeVerb::Fly);
  EXPECT_EQ(fly.repeat, 30u);
  EXPECT_EQ(fly.values, (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  const auto bounce = parsed("bounce 30 0.5 0.5 0.5 0.5");
  EXPECT_EQ(bounce.verb, BeeVerb::Bounce);
  EXPECT_EQ(bounce.repeat, 30u);
  EXPECT_EQ(bounce.values, (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  const auto control = parsed("control 7 wings wrist");
  EXPECT_EQ(control.verb, BeeVerb::Control);
  EXPECT_EQ(control.repeat, 7u);
  EXPECT_EQ(control.target, "wings");
  EXPECT_EQ(control.source, "wrist");
}

TEST(BeeProtocol, TableFourTwoFormsParseWithDefaults) {
  // fly: bounce_ht freq flap_range [speed = 0.5]
  EXPECT_EQ(parsed("fly 10 0.2 0.8 0.4").values, (std::vector<double>{0.2, 0.8, 0.4, 0.5}));
  // bounce: speed height [forward = 0.5 [flap_range = 0]]
  EXPECT_EQ(parsed("bounce 10 0.3 0.9").values, (std::vector<double>{0.3, 0.9, 0.5, 0.0}));
  EXPECT_EQ(parsed("flap 4 0.1 0.2 0.3 0.4").values, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(parsed("puff 2 1 0").values, (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(parsed("shake 5 0.5").values, (std::vector<double>{0.5, 0.0}));
  const auto hold = parsed("hold 3 head 0.5 1");
  EXPECT_EQ(hold.target, "head");
  EXPECT_EQ(hold.values, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(parsed("hold 1 wings 0.75").values, (std::vector<double>{0.75}));
  const auto turn = parsed("turn 2 z 90");  // Table 4.2: degrees
  EXPECT_EQ(turn.target, "yaw");
  EXPECT_EQ(turn.values, (std::vector<double>{90.0}));
  EXPECT_EQ(parsed("turn 1 yaw -45").values, (std::vector<double>{-45.0}));
  EXPECT_EQ(parsed("turn 1 roll 360").target, "roll");
  EXPECT_EQ(parsed("stop").verb, BeeVerb::Stop);
  EXPECT_EQ(parsed("stop 1").verb, BeeVerb::Stop);
  EXPECT_EQ(parsed("quit").verb, BeeVerb::Quit);
  EXPECT_EQ(parsed("control 1 left-wing left.elbow.flex").source, "left.elbow.flex");
  EXPECT_EQ(parsed("control 1 head right.finger.flex").source, "right.finger.flex");
  EXPECT_EQ(parsed("control 1 wings fingers").source, "fingers");
  const auto data = parsed("data left.wrist.pitch 60 1 2.5 -3");
  EXPECT_EQ(data.target, "left.wrist.pitch");
  EXPECT_EQ(data.rateHz, 60.0);
  EXPECT_EQ(data.values, (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_TRUE(parsed("frames on").on);
  EXPECT_FALSE(parsed("frames off").on);
  // Case, tabs, a trailing CR and extra spaces are tolerated.
  EXPECT_EQ(parsed("FLY\t30  0.5 0.5 0.5 0.5 \r").repeat, 30u);
}

TEST(BeeProtocol, BlankAndCommentLinesAreNotCommands) {
  for (const auto* line : {"", "   ", "# a comment", "\r"}) {
    const auto p = parseBeeCommand(line);
    EXPECT_TRUE(p.status) << line;
    EXPECT_FALSE(p.command) << line;
  }
}

TEST(BeeProtocol, MalformedLinesAreRejectedWithAReason) {
  EXPECT_NE(rejection("dance 3").find("unknown command 'dance'"), std::string::npos);
  EXPECT_NE(rejection("fly").find("missing repeat count"), std::string::npos);
  EXPECT_NE(rejection("fly 0 0.5 0.5 0.5").find("repeat count '0'"), std::string::npos);
  EXPECT_NE(rejection("fly -3 0.5 0.5 0.5").find("repeat count"), std::string::npos);
  EXPECT_NE(rejection("fly 2.5 0.5 0.5 0.5").find("whole number"), std::string::npos);
  EXPECT_NE(rejection("fly 30 1.5 0.5 0.5").find("bounce_ht '1.5' must be a normalised value"),
            std::string::npos);
  EXPECT_NE(
      rejection("fly 30 0.5 0.5").find("expected 'fly REPEAT bounce_ht freq flap_range [speed]'"),
      std::string::npos);
  EXPECT_NE(rejection("fly 30 0.5 0.5 0.5 0.5 0.5").find("5 parameters given"), std::string::npos);
  EXPECT_NE(rejection("fly 30 a b c").find("'a'"), std::string::npos);
  EXPECT_NE(rejection("bounce 30 0.5").find("bounce REPEAT speed height [forward] [flap_range]"),
            std::string::npos);
  EXPECT_NE(rejection("control 3 tail wrist").find("unknown bee DOF 'tail'"), std::string::npos);
  EXPECT_NE(rejection("control 3 wings knee").find("unknown body DOF 'knee'"), std::string::npos);
  EXPECT_NE(rejection("control 3 wings").find("expected 'control REPEAT BEE_DOF BODY_DOF'"),
            std::string::npos);
  EXPECT_NE(rejection("hold 1 head 0.5").find("head takes 2 normalised values"), std::string::npos);
  EXPECT_NE(rejection("hold 1 tail 0.5").find("unknown part 'tail'"), std::string::npos);
  EXPECT_NE(rejection("turn 1 z 400").find("from -360 to 360"), std::string::npos);
  EXPECT_NE(rejection("turn 1 w 0.5").find("unknown axis 'w'"), std::string::npos);
  EXPECT_NE(rejection("frames maybe").find("frames on"), std::string::npos);
  EXPECT_NE(rejection("stop 1 2").find("at most a repeat count"), std::string::npos);
  EXPECT_NE(rejection("data left.knee 60 1").find("unknown channel"), std::string::npos);
  EXPECT_NE(rejection("data left.wrist.pitch 0 1").find("rate"), std::string::npos);
  EXPECT_NE(rejection("data left.wrist.pitch 60 1 x").find("sample 2 'x'"), std::string::npos);
  EXPECT_NE(rejection("fly 30 nan 0.5 0.5").find("'nan'"), std::string::npos);
}

TEST(BeeProtocol, FormatIsCanonicalAndParsesBack) {
  for (const auto* line :
       {"fly 30 0.5 0.5 0.5 0.5", "bounce 30 0.5 0.5 0.5 0.5", "control 7 wings wrist",
        "flap 4 0.1 0.2 0.3 0.4", "hold 3 head 0.5 1", "turn 2 yaw 90", "puff 2 1 0",
        "shake 5 0.5 0", "stop 1", "quit 1", "data left.wrist.pitch 60 1 2.5 -3", "frames on"}) {
    const auto c = parsed(line);
    EXPECT_EQ(formatBeeCommand(c), line);
    EXPECT_EQ(parsed(formatBeeCommand(c)), c);
  }
  EXPECT_EQ(formatBeeCommand(parsed("fly 10 0.2 0.8 0.4")), "fly 10 0.2 0.8 0.4 0.5");
  EXPECT_EQ(formatNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(formatNumber(0.75), "0.75");
}

TEST(BeeProtocol, ParameterNamesFollowTheGrammar) {
  EXPECT_EQ(parameterIndex(BeeVerb::Fly, "speed"), 3u);
  EXPECT_EQ(parameterIndex(BeeVerb::Fly, "bounce_ht"), 0u);
  EXPECT_EQ(parameterIndex(BeeVerb::Bounce, "height"), 1u);
  EXPECT_EQ(parameterIndex(BeeVerb::Bounce, "forward"), 2u);
  EXPECT_FALSE(parameterIndex(BeeVerb::Stop, "speed"));
  EXPECT_EQ(verbName(BeeVerb::Shake), "shake");
}

}  // namespace
}  // namespace director::creatures
