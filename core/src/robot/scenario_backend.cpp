// See vgrasp/robot/scenario_backend.h.
#include "vgrasp/robot/scenario_backend.h"

#include "vgrasp/plugin/registry.h"

namespace vgrasp {

std::string ScenarioBackendName(const Value& scenario, const std::string& default_name) {
  const Value* backend = scenario.Find("backend");
  if (!default_name.empty() && (!backend || !backend->Find("name"))) return default_name;
  return scenario.At("backend").At("name").AsString();
}

std::unique_ptr<RobotBackend> CreateScenarioBackend(const Value& scenario, const std::string& default_name) {
  const std::string name = ScenarioBackendName(scenario, default_name);
  Value params = Value::Map();
  if (const Value* backend = scenario.Find("backend"))
    if (const Value* p = backend->Find("params")) params = *p;
  if (!params.Has("scenario")) params.Set("scenario", scenario);
  return Registry::Default().Create<RobotBackend>(name, params);
}

}  // namespace vgrasp
