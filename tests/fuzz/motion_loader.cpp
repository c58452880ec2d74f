// SPDX-License-Identifier: MIT
/// @file
/// @brief Motion scripts (core/motion/script, docs/motion-scripts.md) as `--motion FILE` reads
///        them. Invariants: the loader returns a value or an error that says why, never throws and
///        never hangs (alias bombs and repeated keys included).
#include <cmath>
#include <string_view>

#include "core/motion/script.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::motion_loader_target {

DIRECTOR_FUZZ_TARGET(motion_loader) {
  motion::MotionScript m;
  const Status s =
      motion::MotionScript::parse(std::string_view(reinterpret_cast<const char*>(data), size), &m);
  DIRECTOR_FUZZ_CHECK(s || !s.reason().empty());
  if (!s) return 0;
  // What loads must evaluate, at any time, to numbers.
  for (const double t : {0.0, 0.5, 1.0, 7.25, 1e6}) {
    for (const double v : m.channelsAt(t)) DIRECTOR_FUZZ_CHECK(!std::isnan(v));
    (void)m.eyeOpen(t);
  }
  return 0;
}

}  // namespace director::fuzz::motion_loader_target
