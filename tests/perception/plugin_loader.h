// Loads the perception plugin (and, when built, camera_models) once per test binary.
#pragma once

#include <filesystem>

#include "vgrasp/plugin/registry.h"

namespace vgrasp::testing {

inline Registry& PerceptionRegistry() {
  static Registry* reg = [] {
    auto* r = new Registry();
    r->LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/perception.so");
    return r;
  }();
  return *reg;
}

}  // namespace vgrasp::testing
