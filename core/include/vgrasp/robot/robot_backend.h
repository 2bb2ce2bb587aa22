// vgrasp::RobotBackend — the `robot_backend` component kind: the one interface
// both the simulator (`sim`) and a real robot bridge implement.
//
// Per control cycle the engine calls Observe(), computes a Command, then Apply()
// and Advance(dt). A simulated backend advances its own simulated clock; a real
// one waits on the wall clock. Ground truth is offered only for scoring and
// display (nothing in the pipeline may read it).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/clock.h"
#include "vgrasp/io/value.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

// True world state, simulator only: every frame's true pose in `world` plus
// named scalars (valve_angle_rad, ...).
struct GroundTruth {
  std::map<std::string, Transform> T_world;  // "base", "head", "head_left", "hand_left", "valve", ...
  std::map<std::string, double> scalars;
  std::map<std::string, bool> flags;         // "grasped_left", ...
};

class RobotBackend : public Component {
 public:
  static constexpr const char* kKind = kind::kRobotBackend;
  ~RobotBackend() override;

  // Back to the initial state (the scenario's), with a random seed.
  virtual void Reset(uint64_t seed) = 0;
  virtual Observation Observe() = 0;
  // Apply a (already safety-clamped) command for the coming cycle.
  virtual void Apply(const Command& command) = 0;
  // Let dt_s pass (simulate or wait).
  virtual void Advance(double dt_s) = 0;
  virtual Clock& clock() = 0;

  virtual std::optional<GroundTruth> Truth() const { return std::nullopt; }

  // Hint from the engine: only these cameras are needed from now on (empty = all),
  // so a simulator may skip rendering the others. Default: ignored.
  virtual void SetActiveCameras(const std::vector<std::string>& /*cameras*/) {}
};

}  // namespace vgrasp
