// Test helper: a scenario document with the robot standing `distance_mm` in front
// of the valve, facing it (base on the valve's outward axis). Shared by the sim,
// tracking-window and render-benchmark programs.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "sim_scenario.h"
#include "vgrasp/io/value.h"

namespace vgrasp::sim {

inline Value WithRobotFacingValve(Value doc, double distance_mm) {
  const SimScenario s = ParseSimScenario(doc);
  const Transform& T_world_valve = s.world.valve.T_world_valve;
  const Eigen::Vector3d z = T_world_valve.linear().col(2);  // out of the valve's face
  const Eigen::Vector3d p = T_world_valve.translation() + distance_mm * z;
  Value robot = doc.At("robot");
  Value base = robot.At("base");
  Value pose = Value::Map();
  pose.Set("x", p.x());
  pose.Set("y", p.y());
  pose.Set("yaw", std::atan2(-z.y(), -z.x()));
  base.Set("initial_pose", pose);
  robot.Set("base", base);
  doc.Set("robot", robot);
  return doc;
}

}  // namespace vgrasp::sim
