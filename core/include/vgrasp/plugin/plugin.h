// Writing a plugin: one shared library exporting one C-linkage entry point,
// `vgrasp_plugin_entry`, that returns a descriptor (ABI version, name, version,
// description, components). Use the macro; see docs/plugin-guide.md.
//
//   #include "vgrasp/plugin/plugin.h"
//   class MyCamera : public vgrasp::CameraModel { ... };
//   VGRASP_PLUGIN("my_cameras", "1.0.0", "A camera model for my lab") {
//     plugin.Add<vgrasp::CameraModel>("mycam", "my lens model", MyCamera::Schema(),
//         [](const vgrasp::Value& p) { return std::make_unique<MyCamera>(p); });
//   }
//
// Build it with vgrasp_add_plugin(my_cameras SOURCES my_cameras.cpp) after
// find_package(vgrasp).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/plugin/component.h"
#include "vgrasp/plugin/param_schema.h"

// Bumped whenever a public interface or the descriptor layout changes.
#define VGRASP_PLUGIN_ABI_VERSION 2u  // 2: ParamSpec range/list_size; calibrators Calibrate → DoCalibrate

namespace vgrasp {

using ComponentFactory = std::function<std::unique_ptr<Component>(const Value& params)>;

struct ComponentDescriptor {
  std::string kind;
  std::string name;
  std::string description;
  ParamSchema schema;
  ComponentFactory factory;
};

class PluginBuilder;

}  // namespace vgrasp

// The descriptor's first member is a plain integer so a loader can check the
// ABI before touching anything else.
struct VgraspPluginDescriptor {
  uint32_t abi_version;
  const char* name;
  const char* version;
  const char* description;
  const std::vector<vgrasp::ComponentDescriptor>* components;
};

namespace vgrasp {

class PluginBuilder {
 public:
  // Inline on purpose: the ABI version recorded is the one the PLUGIN was compiled with.
  PluginBuilder(const char* name, const char* version, const char* description)
      : descriptor_{VGRASP_PLUGIN_ABI_VERSION, name, version, description, nullptr} {}

  // Register a component of interface `Interface` (CameraModel, PoseEstimator, ...).
  template <typename Interface, typename Factory>
  PluginBuilder& Add(const std::string& name, const std::string& description,
                     ParamSchema schema, Factory make) {
    return AddRaw(Interface::kKind, name, description, std::move(schema),
                  [make](const Value& p) -> std::unique_ptr<Component> { return make(p); });
  }
  PluginBuilder& AddRaw(const std::string& kind, const std::string& name,
                        const std::string& description, ParamSchema schema,
                        ComponentFactory factory);

  const VgraspPluginDescriptor* descriptor() {
    descriptor_.components = &components_;  // re-point: the builder may have been moved
    return &descriptor_;
  }

 private:
  std::vector<ComponentDescriptor> components_;
  VgraspPluginDescriptor descriptor_;
};

}  // namespace vgrasp

#define VGRASP_PLUGIN_ENTRY_SYMBOL "vgrasp_plugin_entry"

#define VGRASP_PLUGIN(NAME, VERSION, DESCRIPTION)                                    \
  static void VgraspPluginRegister(::vgrasp::PluginBuilder& plugin);                 \
  extern "C" __attribute__((visibility("default"))) const VgraspPluginDescriptor*    \
  vgrasp_plugin_entry() {                                                            \
    static ::vgrasp::PluginBuilder builder = [] {                                    \
      ::vgrasp::PluginBuilder b(NAME, VERSION, DESCRIPTION);                         \
      VgraspPluginRegister(b);                                                       \
      return b;                                                                      \
    }();                                                                             \
    return builder.descriptor();                                                     \
  }                                                                                  \
  static void VgraspPluginRegister(::vgrasp::PluginBuilder& plugin)
