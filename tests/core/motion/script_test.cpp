// SPDX-License-Identifier: MIT
/// @file
/// @brief Motion scripts: parsing, evaluation, built-in gestures, and bad scripts rejected with
///        their line and field.
#include <gtest/gtest.h>

#include <cmath>

#include "core/body/calibration.hpp"
#include "core/motion/gestures.hpp"
#include "core/motion/script.hpp"
#include "core/random.hpp"

namespace director::motion {
namespace {

using body::Dof;

MotionScript parsed(const std::string& text) {
  MotionScript m;
  const Status s = MotionScript::parse(text, &m);
  EXPECT_TRUE(s.isOk()) << s.toString() << "\n" << text;
  return m;
}

std::string errorOf(const std::string& text) {
  MotionScript m;
  const Status s = MotionScript::parse(text, &m);
  EXPECT_FALSE(s.isOk()) << text;
  return s.reason();
}

TEST(MotionScript, RestKeyframesHoldsAndPeriodicCompose) {
  const MotionScript m = parsed(R"(
name: demo
rest:
  left.elbow.flex: 20
  torso.z: 1.5
keyframes:
  - channel: right.elbow.flex
    interpolation: linear
    points: [[1, 0], [2, 100]]
holds:
  - {start: 3, stop: 5, ramp_in: 1, ramp_out: 1, pose: {left.elbow.flex: 80}}
periodic:
  - {channel: neck.twist, frequency_hz: 0.5, amplitude: 10, start: 1}
)");
  EXPECT_EQ(m.name, "demo");
  EXPECT_DOUBLE_EQ(m.at(0).angle(Dof::LeftElbowFlex), 20.0);
  EXPECT_DOUBLE_EQ(m.at(0).torsoPositionCm.z(), 1.5);
  // Keyframes: held before the first key and after the last.
  EXPECT_DOUBLE_EQ(m.at(0.5).angle(Dof::RightElbowFlex), 0.0);
  EXPECT_DOUBLE_EQ(m.at(1.25).angle(Dof::RightElbowFlex), 25.0);
  EXPECT_DOUBLE_EQ(m.at(9).angle(Dof::RightElbowFlex), 100.0);
  // The hold blends in by a raised cosine: half way at the ramp's middle.
  EXPECT_NEAR(m.at(3.5).angle(Dof::LeftElbowFlex), 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.at(4.0).angle(Dof::LeftElbowFlex), 80.0);
  EXPECT_NEAR(m.at(4.5).angle(Dof::LeftElbowFlex), 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.at(5.5).angle(Dof::LeftElbowFlex), 20.0);
  // The periodic term: a sine from its start.
  EXPECT_NEAR(m.at(1.5).angle(Dof::NeckTwist), 10.0 * std::sin(body::kPi * 0.5), 1e-9);
  EXPECT_DOUBLE_EQ(m.at(0.9).angle(Dof::NeckTwist), 0.0);
  EXPECT_FALSE(m.duration().has_value());  // the periodic term never stops
}

TEST(MotionScript, Interpolations) {
  const MotionScript m = parsed(R"(
keyframes:
  - {channel: left.fore.mcp, interpolation: step, points: [[0, 10], [1, 50], [2, 20]]}
  - {channel: left.fore.pip, interpolation: smooth, points: [[0, 10], [1, 50], [2, 20]]}
  - {channel: left.middle.mcp, interpolation: cubic, points: [[0, 10], [1, 50], [2, 20], [4, 20]]}
  - {channel: left.middle.pip, interpolation: linear, repeat: true, points: [[0, 0], [1, 90], [2, 0]]}
)");
  EXPECT_DOUBLE_EQ(m.at(0.99).angle(Dof::LeftForeMcp), 10.0);
  EXPECT_DOUBLE_EQ(m.at(1.5).angle(Dof::LeftForeMcp), 50.0);
  EXPECT_DOUBLE_EQ(m.at(0.5).angle(Dof::LeftForePip), 30.0);  // ease in/out is symmetric
  EXPECT_LT(m.at(0.1).angle(Dof::LeftForePip),
            10.0 + 40.0 * 0.1 / 2);  // slower than linear near the key
  // Catmull-Rom passes through the keys with continuous velocity.
  EXPECT_DOUBLE_EQ(m.at(1.0).angle(Dof::LeftMiddleMcp), 50.0);
  const double h = 1e-6;
  const double left =
      (m.at(1.0).angle(Dof::LeftMiddleMcp) - m.at(1.0 - h).angle(Dof::LeftMiddleMcp)) / h;
  const double right =
      (m.at(1.0 + h).angle(Dof::LeftMiddleMcp) - m.at(1.0).angle(Dof::LeftMiddleMcp)) / h;
  EXPECT_NEAR(left, right, 1e-3);
  EXPECT_NEAR(left, (20.0 - 10.0) / 2.0, 1e-3);
  // A repeating track loops with its own period.
  EXPECT_DOUBLE_EQ(m.at(2.5).angle(Dof::LeftMiddlePip), 45.0);
  EXPECT_DOUBLE_EQ(m.at(7.0).angle(Dof::LeftMiddlePip), 90.0);
}

TEST(MotionScript, DurationAndLoop) {
  const MotionScript a = parsed(
      "keyframes:\n  - {channel: neck.twist, points: [[0, 0], [3, 30]]}\nblinks: [[4, 0.2]]\n");
  EXPECT_DOUBLE_EQ(*a.duration(), 4.2);
  EXPECT_FALSE(a.eyeOpen(4.1));
  EXPECT_TRUE(a.eyeOpen(4.3));
  const MotionScript b = parsed(
      "duration: 2\nloop: true\nkeyframes:\n  - {channel: neck.twist, interpolation: linear, "
      "points: [[0, 0], [2, 40]]}\n");
  EXPECT_DOUBLE_EQ(b.at(1.0).angle(Dof::NeckTwist), 20.0);
  EXPECT_DOUBLE_EQ(b.at(3.0).angle(Dof::NeckTwist), 20.0);
  EXPECT_FALSE(parsed("rest: {neck.twist: 5}\n").duration().has_value());
}

TEST(MotionScript, GesturesImportAtTheirTimeSpeedAndSize) {
  const MotionScript m = parsed(R"(
gestures:
  - {name: flap-arms, start: 2, duration: 4, speed: 1.5, amplitude: 0.5}
)");
  // Before and after the gesture: the rest pose. Flap-arms imports idle
  // when run on its own, but an import brings only the gesture's own terms.
  EXPECT_DOUBLE_EQ(m.at(1.0).angle(Dof::LeftShoulderAbduction), 0.0);
  EXPECT_NEAR(m.at(6.5).angle(Dof::LeftShoulderAbduction), 0.0, 1e-9);
  // During it: arms out to the sides, flapping at 3 Hz by ±15°.
  EXPECT_NEAR(m.at(4.0).angle(Dof::LeftShoulderAbduction), 90.0, 1e-9);
  double lo = 1e9, hi = -1e9;
  for (double t = 3.5; t < 4.5; t += 0.001) {
    lo = std::min(lo, m.at(t).angle(Dof::RightShoulderElevation));
    hi = std::max(hi, m.at(t).angle(Dof::RightShoulderElevation));
  }
  EXPECT_NEAR(hi - lo, 30.0, 0.2);
  EXPECT_NEAR((hi + lo) / 2.0, 75.0, 0.2);
  EXPECT_DOUBLE_EQ(m.at(4.0).angle(Dof::LeftElbowFlex), 10.0);  // no idle here: nothing else moves
  EXPECT_DOUBLE_EQ(m.at(4.0).torsoPositionCm.z(), 0.0);
  EXPECT_DOUBLE_EQ(*m.duration(), 6.0);
  EXPECT_TRUE(m.hasNoise);  // from the gesture (which has the idle's noise)
}

TEST(MotionScript, ImportedGesturesDoNotBringTheirOwnImports) {
  // Two gestures that both import idle, plus idle itself: it breathes once.
  const MotionScript once = parsed("gestures: [{name: idle}]\n");
  const MotionScript three =
      parsed("gestures: [{name: idle}, {name: head-nod}, {name: swing-arms, start: 5}]\n");
  for (double t : {0.3, 1.0, 7.0})
    EXPECT_DOUBLE_EQ(three.at(t).torsoPositionCm.z(), once.at(t).torsoPositionCm.z());
  const MotionScript standalone = parsed(*builtinScriptText("head-nod"));
  EXPECT_DOUBLE_EQ(standalone.at(1.0).torsoPositionCm.z(), once.at(1.0).torsoPositionCm.z());
}

TEST(MotionScript, EveryBuiltinParsesAndStaysInRange) {
  for (std::string_view name : builtinScriptNames()) {
    SCOPED_TRACE(std::string(name));
    const auto text = builtinScriptText(name);
    ASSERT_TRUE(text);
    const MotionScript m = parsed(*text);
    const double end = m.duration().value_or(10.0);
    for (double t = 0; t <= end; t += 0.01) {
      const body::Posture p = body::canonicalPosture(m.at(t));
      for (std::size_t d = 0; d < body::kDofCount; ++d) {
        const auto dof = static_cast<Dof>(d);
        EXPECT_TRUE(body::dofRange(dof).contains(p.angleDeg[d], 1e-9))
            << body::dofName(dof) << " = " << p.angleDeg[d] << " at " << t;
      }
    }
  }
  EXPECT_FALSE(builtinScriptText("fly").has_value());
}

TEST(MotionScript, TheGesturesDoWhatTheirNamesSay) {
  auto swing = [](const MotionScript& m, Dof d, double from, double to) {
    double lo = 1e9, hi = -1e9;
    for (double t = from; t < to; t += 0.005) {
      lo = std::min(lo, m.at(t).angle(d));
      hi = std::max(hi, m.at(t).angle(d));
    }
    return hi - lo;
  };
  const MotionScript idle = idleMotion();
  EXPECT_EQ(idle.name, "idle");
  EXPECT_GT(swing(idle, Dof::LeftShoulderElevation, 0, 8),
            1.5);  // breathing lifts the shoulders a little
  EXPECT_LT(swing(idle, Dof::LeftShoulderElevation, 0, 8), 3.0);
  EXPECT_GT(idle.at(1.0).torsoPositionCm.z() - idle.at(0.0).torsoPositionCm.z(),
            0.3);  // the chest rises
  const MotionScript arms = parsed(*builtinScriptText("flap-arms"));
  EXPECT_GT(swing(arms, Dof::LeftShoulderElevation, 2, 4), 50);
  const MotionScript wrists = parsed(*builtinScriptText("flap-wrists"));
  EXPECT_GT(swing(wrists, Dof::RightWristPitch, 2, 4), 60);
  EXPECT_LT(swing(wrists, Dof::RightShoulderElevation, 2, 4), 3);
  const MotionScript fingers = parsed(*builtinScriptText("flap-fingers"));
  EXPECT_GT(swing(fingers, Dof::RightForeMcp, 2, 3), 50);
  EXPECT_LT(swing(fingers, Dof::LeftForeMcp, 2, 3), 1);
  const MotionScript walk = parsed(*builtinScriptText("swing-arms"));
  EXPECT_GT(swing(walk, Dof::LeftShoulderElevation, 2, 4), 55);
  EXPECT_NEAR(walk.at(3.1).angle(Dof::LeftShoulderElevation),
              -walk.at(3.1).angle(Dof::RightShoulderElevation), 2.5);
  const MotionScript nod = parsed(*builtinScriptText("head-nod"));
  EXPECT_GT(swing(nod, Dof::NeckElevation, 0.5, 2.5), 20);
  EXPECT_LT(swing(nod, Dof::NeckElevation, 3, 5), 1.5);
}

TEST(MotionScript, CalibrationMotionsFollowTheirPlans) {
  const body::CalibrationPlan plan = body::gloveCalibrationPlan();
  const MotionScript m = parsed(calibrationScriptText(plan));
  EXPECT_DOUBLE_EQ(*m.duration(), toSeconds(plan.total()));
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    // Throughout each hold window the subject is exactly in the pose.
    const double holdStart = toSeconds(plan.stepStart(k) + plan.steps[k].settle);
    const double holdEnd = toSeconds(plan.stepStart(k + 1));
    const auto want = plan.stepAngles(k);
    for (double t = holdStart; t < holdEnd; t += 0.05) {
      const body::Posture p = m.at(t);
      for (std::size_t d = 0; d < body::kDofCount; ++d)
        EXPECT_DOUBLE_EQ(p.angleDeg[d], want[d]) << k << " " << d;
    }
  }
}

TEST(MotionScript, BadScriptsAreRejectedWithLineAndField) {
  EXPECT_NE(errorOf("keyframe: []\n")
                .find("line 1, column 1: unknown field 'keyframe' (did you mean 'keyframes'?)"),
            std::string::npos);
  std::string e = errorOf(
      "name: x\nperiodic:\n  - {channel: left.elbow.flex, frequency_hz: fast, amplitude: 3}\n");
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("periodic[0].frequency_hz: expected a number"), std::string::npos) << e;
  e = errorOf("rest:\n  left.elbow.flx: 3\n");
  EXPECT_NE(e.find("line 2, column 3: rest: unknown channel 'left.elbow.flx'"), std::string::npos)
      << e;
  e = errorOf("rest:\n  left.elbow.flex: 170\n");
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the range of left.elbow.flex, 0..138"), std::string::npos) << e;
  EXPECT_DOUBLE_EQ(parsed("check_ranges: false\nrest:\n  left.elbow.flex: 170\n")
                       .at(0)
                       .angle(Dof::LeftElbowFlex),
                   170.0);
  e = errorOf("keyframes:\n  - channel: neck.twist\n    points: [[0, 1], [2, 3], [1, 4]]\n");
  EXPECT_NE(e.find("keyframes[0].points[2][0]: times must increase"), std::string::npos) << e;
  e = errorOf("keyframes:\n  - {channel: neck.twist, interpolation: spline, points: [[0, 1]]}\n");
  EXPECT_NE(e.find("expected step, linear, smooth or cubic"), std::string::npos) << e;
  e = errorOf("gestures:\n  - {name: fly}\n");
  EXPECT_NE(e.find("no built-in gesture 'fly' (idle, flap-arms"), std::string::npos) << e;
  e = errorOf("holds:\n  - {start: 2, stop: 1, pose: {}}\n");
  EXPECT_NE(e.find("holds[0].stop: must be after start"), std::string::npos) << e;
  e = errorOf("periodic:\n  - {channel: neck.twist, frequency_hz: 1, amplitude: 5}\nloop: true\n");
  EXPECT_NE(e.find("cannot loop"), std::string::npos) << e;
  e = errorOf("rest: {neck.twist: [1, 2]\n");
  EXPECT_NE(e.find("line "), std::string::npos) << e;
  e = errorOf("noise: {bird: {spike_probability: 2}}\n");
  EXPECT_NE(e.find("noise.bird.spike_probability: 2 is outside 0..1"), std::string::npos) << e;
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
}

TEST(Channels, NamesRoundTrip) {
  for (std::size_t c = 0; c < kChannelCount; ++c) EXPECT_EQ(parseChannel(channelName(c)), c);
  EXPECT_EQ(parseChannel("torso.pitch"), kTorsoX + 4);
  EXPECT_FALSE(parseChannel("torso.w"));
}

}  // namespace
}  // namespace director::motion

namespace director::motion {
namespace {

// Seeded mutations of valid texts: every parser returns a Status (never
// throws, never crashes), whatever the damage.
std::string mutate(std::string text, Rng& rng) {
  static const char kAlphabet[] = " \n\t:-,[]{}#&*!|>'\"%@`0123456789.eE+abcxyz";
  const int edits = static_cast<int>(rng.uniformInt(1, 6));
  for (int k = 0; k < edits && !text.empty(); ++k) {
    const auto at =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(text.size()) - 1));
    const char c = kAlphabet[rng.uniformInt(0, sizeof kAlphabet - 2)];
    switch (rng.uniformInt(0, 2)) {
      case 0:
        text.erase(at, 1);
        break;
      case 1:
        text.insert(at, 1, c);
        break;
      default:
        text[at] = c;
        break;
    }
  }
  return text;
}

TEST(Parsers, SurviveMutatedInput) {
  Rng rng(2024);
  std::vector<std::string> scripts;
  for (std::string_view name : builtinScriptNames()) scripts.push_back(*builtinScriptText(name));
  const std::string rig = body::formatRig(body::defaultRig());
  const body::SubjectCalibration base = body::SubjectCalibration::nominal(body::defaultRig());
  const std::string calibration = body::formatCalibration(base);
  int rejected = 0;
  for (int i = 0; i < 400; ++i) {
    MotionScript m;
    rejected +=
        MotionScript::parse(mutate(scripts[static_cast<std::size_t>(i) % scripts.size()], rng), &m)
                .isOk()
            ? 0
            : 1;
    body::Rig r;
    rejected += body::parseRig(mutate(rig, rng), &r).isOk() ? 0 : 1;
    body::SubjectCalibration c;
    rejected += body::parseCalibration(mutate(calibration, rng), base, &c).isOk() ? 0 : 1;
  }
  EXPECT_GT(rejected, 100);  // the mutations do break things
}

}  // namespace
}  // namespace director::motion
