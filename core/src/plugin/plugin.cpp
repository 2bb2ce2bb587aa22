#include "vgrasp/plugin/plugin.h"

namespace vgrasp {

PluginBuilder& PluginBuilder::AddRaw(const std::string& kind, const std::string& name,
                                     const std::string& description, ParamSchema schema,
                                     ComponentFactory factory) {
  components_.push_back({kind, name, description, std::move(schema), std::move(factory)});
  descriptor_.components = &components_;
  return *this;
}

}  // namespace vgrasp
