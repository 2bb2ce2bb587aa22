// vgrasp::RunSnapshot — what a display shows of a run at one control cycle, made
// by a pure function of the engine's state, the cycle's telemetry, the
// simulator's truth and the believed model (no engine, no threads: the console's
// subscriber calls it on the engine's thread and hands the result to the UI).
// Units mm, rad, s; reprojected corners in pixels.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/engine/engine_state.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/engine/telemetry.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

struct RunSnapshot {
  EngineState state = EngineState::kIdle;
  int64_t cycle = 0;
  double time_s = 0;
  std::string stage;
  double time_in_stage_s = 0;
  double error_norm = 0;
  std::map<std::string, Transform> T_base;        // believed frames (pose in base)
  std::map<std::string, Transform> T_world_true;  // simulator truth (may be empty)
  std::map<std::string, double> truth_scalars;
  FeatureReport features;
  Value errors = Value::Map();
  Command command;
  uint32_t safety_flags = 0;
  // The mark's model (a mark_size_mm rectangle about the believed `valve` frame)
  // projected through each head camera's believed model: 4 corners, only for a
  // camera that sees all four, and only when the target gives the mark's size.
  std::map<std::string, std::vector<Eigen::Vector2d>> reprojected_mark;
};

RunSnapshot MakeRunSnapshot(EngineState state, const Telemetry& telemetry, const std::optional<GroundTruth>& truth,
                            const RobotModel& model, const std::optional<Eigen::Vector2d>& mark_size_mm);

}  // namespace vgrasp
