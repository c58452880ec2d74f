// SPDX-License-Identifier: MIT
/// @file
/// @brief Rig files (rig/rig_file, docs/rig.md) as `director serve --rig` reads them. Invariants:
///        the loader returns a value or an error that says why, never throws and never hangs (alias
///        bombs and repeated keys included).
#include <string_view>

#include "rig/rig_file.hpp"
#include "tests/fuzz/fuzz_target.hpp"

// A namespace per target: the replay test builds them all in one unit.
namespace director::fuzz::rig_loader_target {

DIRECTOR_FUZZ_TARGET(rig_loader) {
  rig::RigFile rig;
  const Status s = rig::parseRigFile(std::string_view(reinterpret_cast<const char*>(data), size),
                                     "fuzz.yaml", &rig);
  DIRECTOR_FUZZ_CHECK(s || !s.reason().empty());
  return 0;
}

}  // namespace director::fuzz::rig_loader_target
