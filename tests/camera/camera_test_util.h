// Shared by the camera tests: load the in-tree plugins once, and build models.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/io/value.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::testing {

inline void LoadTestPlugins() {
  static bool loaded = [] {
    Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
    Registry::Default().Load();
    return true;
  }();
  (void)loaded;
}

inline std::unique_ptr<CameraModel> MakeCamera(const std::string& model, Value params, int w = 768,
                                               int h = 576) {
  LoadTestPlugins();
  params.Set("width", Value(static_cast<int64_t>(w)));
  params.Set("height", Value(static_cast<int64_t>(h)));
  return Registry::Default().Create<CameraModel>(model, params);
}

// The chapter's left camera (Table 1).
inline std::unique_ptr<CameraModel> ChapterLeft() {
  Value p = Value::Map();
  p.Set("kx", 1082.3);
  p.Set("ky", 1067.8);
  p.Set("u0", 324.6);
  p.Set("v0", 248.3);
  p.Set("ku", 4.2180e-7);
  p.Set("kv", 3.6959e-7);
  return MakeCamera("radial2", p);
}

}  // namespace vgrasp::testing
