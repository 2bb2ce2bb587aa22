// The scenario with only the named cameras rendered by the simulator
// (`sim.cameras`; a backend other than the simulator ignores it): the
// subcommands that look at some cameras only do not pay for rendering the rest.
#pragma once

#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp::cli {

Value WithSimCameras(Value scenario, const std::vector<std::string>& cameras);

}  // namespace vgrasp::cli
