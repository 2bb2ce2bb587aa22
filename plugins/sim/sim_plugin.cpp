// The sim plugin: registers robot_backend `sim` (docs/formats.md, "Scenario file").
#include <memory>

#include "sim_backend.h"
#include "vgrasp/plugin/plugin.h"

VGRASP_PLUGIN("sim", "1.0.0",
              "Simulated humanoid with stereo head, two arms, wrist cameras, F/T sensors, and the "
              "valve world; CPU ray-cast rendering through the camera models") {
  plugin.Add<vgrasp::RobotBackend>(
      "sim", "simulated robot and world from a scenario (TRUE robot and calibration; noise; seeded)",
      vgrasp::sim::SimBackend::Schema(),
      [](const vgrasp::Value& p) { return std::make_unique<vgrasp::sim::SimBackend>(p); });
}
