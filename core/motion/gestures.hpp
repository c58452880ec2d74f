// SPDX-License-Identifier: MIT
/// @file
/// @brief The built-in motions, as motion-script text: the gestures of the
///        thesis's interactions, the idle every emulator runs by default,
///        and the motions a subject performs during each calibration
///        procedure (generated from the procedure's plan, so performer and
///        calibrator cannot disagree about timing).
///
/// | name              | what the subject does                                             |
/// |-------------------|-------------------------------------------------------------------|
/// | idle              | stands relaxed and breathes; the eyes wander; occasional blinks   |
/// | flap-arms         | flaps both arms from the shoulders ("fly like this", 4.2.3)       |
/// | flap-wrists       | forearms forward, flaps both wrists (the 4.2.3 example)           |
/// | flap-fingers      | right hand in front, flaps the fingers (observer viewpoint, 1.2)  |
/// | swing-arms        | elbows bent, swings the arms forward and back, as in walking      |
/// | head-nod          | nods twice, then idles                                            |
/// | calibrate-body    | the body calibration: standing, then a T-pose                     |
/// | calibrate-gloves  | the ten glove calibration poses, both hands                       |
/// | calibrate-eye     | fixates the nine eye calibration targets in turn                  |
///
/// Run on their own, all but the calibrations import idle, so the rest of the
/// body breathes; imported into another script they bring only their own
/// movement (script.hpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/body/calibration_procedures.hpp"

namespace director::motion {

/// The text of a built-in script, or nullopt for an unknown name.
[[nodiscard]] std::optional<std::string> builtinScriptText(std::string_view name);
[[nodiscard]] std::vector<std::string_view> builtinScriptNames();
/// "idle, flap-arms, …" for messages.
[[nodiscard]] std::string builtinScriptList();

/// The script of a subject performing `plan`: each step's pose reached
/// smoothly within the first 70 % of its settle time (at most 0.8 s) and
/// held to the step's end; the torso upright at the standing position.
[[nodiscard]] std::string calibrationScriptText(const body::CalibrationPlan& plan);

}  // namespace director::motion
