// SPDX-License-Identifier: MIT
/// @file
/// @brief Scenario files (scenario/scenario_file, docs/scenarios.md) as `director bench` reads
///        them. Invariants: the loader returns a value or an error that says why, never throws and
///        never hangs (alias bombs and repeated keys included).
#include <string_view>

#include "scenario/scenario_file.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::scenario_loader_target {

DIRECTOR_FUZZ_TARGET(scenario_loader) {
  scenario::Scenario sc;
  const Status s = scenario::parseScenario(
      std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.yaml", &sc);
  DIRECTOR_FUZZ_CHECK(s || !s.reason().empty());
  return 0;
}

}  // namespace director::fuzz::scenario_loader_target
