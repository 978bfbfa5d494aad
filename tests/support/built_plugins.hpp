#pragma once
// The registry over the plugins this build produced (PEGNAV_PLUGIN_DIR, set by CMake), loaded
// once per test binary.
#include "pegnav/plugin/registry.hpp"

namespace pegnav::testing {

inline const Registry& built_plugins() {
  // Never destroyed, so its plugins are not closed while the process exits: closing a plugin
  // that a backend with LibTorch was loaded through, before LeakSanitizer's check at exit,
  // made its tracer crash at every exit of a test binary that had created both learned
  // policies (google/sanitizers#1353). The registry stays reachable from this pointer, so it
  // is no leak to the checker.
  static const Registry* reg = [] {
    auto* r = new Registry;
    r->scan({PEGNAV_PLUGIN_DIR});
    return r;
  }();
  return *reg;
}

}  // namespace pegnav::testing
