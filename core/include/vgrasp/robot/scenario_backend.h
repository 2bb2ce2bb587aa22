// The robot backend a scenario names — one place for what `vgrasp run`
// (Engine::Setup::FromScenario), `simulate render` and `simulate head-eye`
// create: the registry's robot_backend `backend.name` with `backend.params`,
// plus the whole scenario as `scenario` unless the params give their own (a
// simulator reads its TRUE sections from it; nothing comes back to the pipeline
// but observations). Unknown or bad params are Error(kConfig) naming the key.
//
//   std::unique_ptr<RobotBackend> backend = CreateScenarioBackend(scenario);
#pragma once

#include <memory>
#include <string>

#include "vgrasp/io/value.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

// `default_name`: used when the scenario has no `backend` section (empty: the
// section is required, and its absence is Error(kConfig) naming the file).
std::unique_ptr<RobotBackend> CreateScenarioBackend(const Value& scenario, const std::string& default_name = "");

// The backend name CreateScenarioBackend uses, for messages.
std::string ScenarioBackendName(const Value& scenario, const std::string& default_name = "");

}  // namespace vgrasp
